/// @file
/// The FE-code readers at size (docs/benchmarks.md, "FE-code readers"): the
/// space-frame deck of bench_large (Matrix Market + mesh, `bench_large generate`) written as a
/// NASTRAN DMIG punch with GRID* cards, as Abaqus MATRIX INPUT with a *NODE file, and as ANSYS
/// HBMAT (Harwell-Boeing RSA, (I14) (I14) (d25.15) as HBMAT writes them) with its mapping file
/// and N commands; then each reader timed in its own process against the Matrix Market reader
/// of the same deck.
///
///   bench_fe_readers write DIR            DIR/M.mtx, K.mtx, mesh.json -> DIR/deck.pch, deck.bdf,
///                                         deck_STIF1.mtx, deck_MASS1.mtx, deck.inp, deck_k.matrix,
///                                         deck_m.matrix, deck.mapping, deck.mac
///   bench_fe_readers time DIR FORMAT      FORMAT: mm, dmig, abaqus, hbmat; prints one line
///
/// `time` prints the format, the DOFs, the bytes of the files read, the CPU time of the reader
/// (parse, assembly and the checks every reader makes: symmetry, Cholesky of M and of K + sigma M),
/// the CPU time of those checks alone (checkFeMatrices run again on the model read), the parse rate
/// (bytes / (read - checks)), the process's peak RSS and the reader's wall time.
/// tools/bench/bench_fe_readers.sh runs the sizes and formats.

#include <flextrack/fe/fe_model.hpp>
#include <flextrack/io/matrix_market.hpp>
#include <flextrack/common/progress.hpp>

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/fe_labelled.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace flextrack;

double secondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The process's CPU time (user + system) [s]: on a shared machine the wall time carries the
// other processes' load, the CPU time much less.
double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct File {
  std::FILE* f;
  explicit File(const std::string& path) : f(std::fopen(path.c_str(), "w")) {
    if (!f) throw std::runtime_error("cannot write " + path);
    std::setvbuf(f, nullptr, _IOFBF, 1 << 20);
  }
  ~File() { std::fclose(f); }
};

// The DOF labels: node k -> k + 1, component c -> c + 1 (FE codes number from 1).
std::vector<std::pair<long long, int>> labels(const FeModel& m) {
  std::vector<std::pair<long long, int>> l(m.numDofs());
  for (int k = 0; k < m.numNodes(); ++k)
    for (int c = 0; c < 6; ++c)
      if (m.dof(k, c) >= 0) l[m.dof(k, c)] = {k + 1, c + 1};
  return l;
}

// "-1.866666647D+07": 10 significant digits in 16 columns, as the punch writes TIN 2.
void d16(std::FILE* f, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%16.9E", v);
  for (char* p = b; *p; ++p)
    if (*p == 'E') *p = 'D';
  std::fputs(b, f);
}

// D25.15, "    0.261306980057003D+11", as HBMAT writes the values.
void d25(std::FILE* f, double v) {
  if (v == 0) {
    std::fputs("    0.000000000000000D+00", f);
    return;
  }
  char b[48];
  std::snprintf(b, sizeof b, "%.14E", std::abs(v));
  const std::string s(b);
  const auto e = s.find('E');
  const int ex = std::stoi(s.substr(e + 1)) + 1;
  const std::string t = (v < 0 ? "-0." : "0.") + s.substr(0, 1) + s.substr(2, e - 2);
  std::fprintf(f, "%21sD%+03d", t.c_str(), ex);
}

void writeDmig(const FeModel& m, const std::string& dir) {
  const auto lab = labels(m);
  File p(dir + "/deck.pch");
  for (const auto& [name, A] : {std::pair<const char*, const Eigen::SparseMatrix<double>*>{"KAAX", &m.K},
                                {"MAAX", &m.M}}) {
    std::fprintf(p.f, "DMIG*   %-16s%16d%16d%16d\n*       %16d%32s%16d\n", name, 0, 6, 2, 0, "", m.numDofs());
    for (int j = 0; j < A->outerSize(); ++j) {
      std::fprintf(p.f, "DMIG*   %-16s%16lld%16d\n", name, lab[j].first, lab[j].second);
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, j); it; ++it)
        if (it.row() <= j && it.value() != 0) {
          std::fprintf(p.f, "*       %16lld%16d", lab[it.row()].first, lab[it.row()].second);
          d16(p.f, it.value());
          std::fputc('\n', p.f);
        }
    }
  }
  File b(dir + "/deck.bdf");
  std::fputs("BEGIN BULK\n", b.f);
  for (int k = 0; k < m.numNodes(); ++k)
    std::fprintf(b.f, "GRID*   %-16d%16s%16.9E%16.9E\n*       %16.9E\n", k + 1, "", m.nodes(k, 0), m.nodes(k, 1),
                 m.nodes(k, 2));
  std::fputs("ENDDATA\n", b.f);
}

void writeAbaqus(const FeModel& m, const std::string& dir) {
  const auto lab = labels(m);
  for (const auto& [name, A] : {std::pair<const char*, const Eigen::SparseMatrix<double>*>{"STIF1", &m.K},
                                {"MASS1", &m.M}}) {
    File o(dir + "/deck_" + name + ".mtx");
    for (int j = 0; j < A->outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, j); it; ++it)
        if (it.row() >= j && it.value() != 0)  // lower triangle, as Abaqus writes it
          std::fprintf(o.f, "%lld,%d,%lld,%d, %.16e\n", lab[it.row()].first, lab[it.row()].second, lab[j].first,
                       lab[j].second, it.value());
  }
  File n(dir + "/deck.inp");
  std::fputs("*HEADING\n bench_fe_readers deck\n*NODE, NSET=ALL\n", n.f);
  for (int k = 0; k < m.numNodes(); ++k)
    std::fprintf(n.f, "%d, %.17g, %.17g, %.17g\n", k + 1, m.nodes(k, 0), m.nodes(k, 1), m.nodes(k, 2));
}

void writeHbmat(const FeModel& m, const std::string& dir) {
  const auto lab = labels(m);
  for (const auto& [name, A] : {std::pair<const char*, const Eigen::SparseMatrix<double>*>{"k", &m.K},
                                {"m", &m.M}}) {
    std::vector<long long> ptr{1};
    long long nnz = 0;
    for (int j = 0; j < A->outerSize(); ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, j); it; ++it)
        if (it.row() >= j && it.value() != 0) ++nnz;
      ptr.push_back(nnz + 1);
    }
    File o(dir + "/deck_" + name + ".matrix");
    const long long np = static_cast<long long>(ptr.size());
    std::fprintf(o.f, "%-72s%-8s\n", name[0] == 'k' ? "Stiffness matrix from ANSYS FULL file dumped into Harwell-Boeing format"
                                                    : "Mass matrix from ANSYS FULL file dumped into Harwell-Boeing format",
                 "");
    std::fprintf(o.f, "%14lld%14lld%14lld%14lld%14d\n", np + 2 * nnz, np, nnz, nnz, 0);
    std::fprintf(o.f, "RSA%11s%14d%14d%14lld%14d\n", "", m.numDofs(), m.numDofs(), nnz, 0);
    std::fprintf(o.f, "%-16s%-16s%-20s%-20s\n", "(I14)", "(I14)", "(d25.15)", "(d25.15)");
    for (long long v : ptr) std::fprintf(o.f, "%14lld\n", v);
    for (int j = 0; j < A->outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, j); it; ++it)
        if (it.row() >= j && it.value() != 0) std::fprintf(o.f, "%14lld\n", static_cast<long long>(it.row()) + 1);
    for (int j = 0; j < A->outerSize(); ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(*A, j); it; ++it)
        if (it.row() >= j && it.value() != 0) {
          d25(o.f, it.value());
          std::fputc('\n', o.f);
        }
  }
  const char* names[6] = {"UX", "UY", "UZ", "ROTX", "ROTY", "ROTZ"};
  File map(dir + "/deck.mapping");
  std::fputs("    Matrix Eqn          Node    DOF     \n", map.f);
  for (int e = 0; e < m.numDofs(); ++e) std::fprintf(map.f, "%14d%14lld    %s\n", e + 1, lab[e].first, names[lab[e].second - 1]);
  File n(dir + "/deck.mac");
  for (int k = 0; k < m.numNodes(); ++k)
    std::fprintf(n.f, "N,%d,%.17g,%.17g,%.17g\n", k + 1, m.nodes(k, 0), m.nodes(k, 1), m.nodes(k, 2));
}

int write(const std::string& dir) {
  const FeModel m = readFeModel(dir + "/M.mtx", dir + "/K.mtx", dir + "/mesh.json");
  writeDmig(m, dir);
  writeAbaqus(m, dir);
  writeHbmat(m, dir);
  std::printf("wrote %s: %d DOFs as DMIG, Abaqus, HBMAT\n", dir.c_str(), m.numDofs());
  return 0;
}

double bytes(const std::vector<std::string>& files) {
  double b = 0;
  for (const std::string& f : files) b += static_cast<double>(std::filesystem::file_size(f));
  return b;
}

int time(const std::string& dir, const std::string& format) {
  std::vector<std::string> files;
  FeModel model;
  std::string mpath, kpath;
  const Clock::time_point t = Clock::now();
  const double cpu0 = cpuSeconds();
  if (format == "mm") {
    files = {dir + "/M.mtx", dir + "/K.mtx", dir + "/mesh.json"};
    model = readFeModel(files[0], files[1], files[2]);
  } else if (format == "dmig") {
    files = {dir + "/deck.pch", dir + "/deck.bdf"};
    model = detail::readNastranDmig(files[0], {files[1]}, "KAAX", "MAAX", "", 3).model;
  } else if (format == "abaqus") {
    files = {dir + "/deck_STIF1.mtx", dir + "/deck_MASS1.mtx", dir + "/deck.inp"};
    model = detail::readAbaqusMatrices(files[0], files[1], files[2], 3).model;
  } else if (format == "hbmat") {
    files = {dir + "/deck_k.matrix", dir + "/deck_m.matrix", dir + "/deck.mapping", dir + "/deck.mac"};
    model = detail::readAnsysHbmat(files[0], files[1], files[2], files[2], files[3], 3).model;
  } else {
    throw std::runtime_error("unknown format " + format + "; expected mm, dmig, abaqus or hbmat");
  }
  const double wall = secondsSince(t);
  const double total = cpuSeconds() - cpu0;
  const double rss = peakRssBytes();
  const double cpu1 = cpuSeconds();
  checkFeMatrices(model, "M", "K");
  const double checks = cpuSeconds() - cpu1;
  const double b = bytes(files);
  std::printf("%-7s %9d %9.1f %9.2f %9.2f %9.1f %10s %9.2f\n", format.c_str(), model.numDofs(), b / 1e6, total, checks,
              b / 1e6 / std::max(total - checks, 1e-9), formatBytes(rss).c_str(), wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::vector<std::string> a(argv + 1, argv + argc);
    if (a.size() == 2 && a[0] == "write") return write(a[1]);
    if (a.size() == 3 && a[0] == "time") return time(a[1], a[2]);
    if (a.size() == 1 && a[0] == "header") {
      std::printf("%-7s %9s %9s %9s %9s %9s %10s %9s\n", "format", "DOFs", "MB", "read cpu", "checks", "MB/s", "peak RSS",
                  "wall [s]");
      return 0;
    }
    std::fprintf(stderr, "usage: bench_fe_readers write DIR | time DIR mm|dmig|abaqus|hbmat | header\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fe_readers: %s\n", e.what());
    return 1;
  }
}
