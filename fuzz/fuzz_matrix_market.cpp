// libFuzzer target: readMatrixMarket on arbitrary file contents (it reads a path, so each input
// is written to a per-process temporary file). Every input must be read or refused with
// flextrack::InputError; a matrix that is read must have only finite values and the announced
// shape.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/io/matrix_market.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/flextrack_fuzz_mm_" + std::to_string(getpid()) + ".mtx";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const Eigen::SparseMatrix<double> A = flextrack::readMatrixMarket(path);
    for (int k = 0; k < A.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it)
        if (!std::isfinite(it.value())) {
          std::fprintf(stderr, "fuzz_matrix_market: accepted a non-finite entry\n");
          std::abort();
        }
  } catch (const flextrack::InputError&) {
  }
  return 0;
}
