// A scene without a track irregularity computes exactly what the library without the
// irregularity code computes: the histories of three reference models, hashed bit for bit
// (FNV-1a over the bytes of every double of every row and the column names), equal the hashes
// of the same runs with the library of commit f5558ba (the last without it), built here
// in Release with GCC 12 (the hashes depend on the compiler and its flags: a build with other
// flags or another compiler may differ by round-off and fail this test without any change in
// the method; then regenerate them with that commit's library and this program). Scenes:
// example 1 (2D, moving masses, static initial state), example 2 (free-free truss, velocity
// jumps at every station), the 3D transporter (flexible frame vehicle, trapezoidal motion:
// s'' terms, K~_beta, body-2 modes), run at the step of 0.002 s the hash was made with (the
// reference scene itself now takes 0.001 s, which the step check asks for its mode 9). The
// transporter's hash is that of the same runs with the vehicle's elastic energy taken from its
// deformation relative to the rigid travel (docs/theory.md, "Energy balance"): its E and
// E_residual columns differ from f5558ba's by the round-off that removes (at most 2.2e-5 J of
// 214 J), every other column is bit-identical.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/scene/scene.hpp"
#include "flextrack/simulation/simulation.hpp"

using namespace flextrack;

namespace {

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// The hash of the history of reference_models/`scene`, with integrator.dt set to `dt` when > 0.
std::string historyHash(const std::string& scene, double dt = 0) {
  const std::string path = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/" + scene;
  std::ifstream in(path);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
  if (dt > 0) j["integrator"]["dt"] = dt;
  const Scene s = parseScene(j.dump(), path);
  const ReducedModel model(s.model);
  const RunResult r = simulate(model, s.run);
  BOOST_REQUIRE_MESSAGE(r.ok, r.message);
  // The columns of f5558ba's history: the wheels' normal-force columns N_wK (added since, each
  // F_c . n of the F_wK columns hashed here, checked in run_output_test) are left out.
  std::vector<Eigen::Index> kept;
  for (std::size_t c = 0; c < r.columns.size(); ++c)
    if (r.columns[c].rfind("N_w", 0) != 0) kept.push_back(static_cast<Eigen::Index>(c));
  std::uint64_t h = 1469598103934665603ull;
  for (Eigen::Index c : kept) h = fnv1a(h, r.columns[c].data(), r.columns[c].size() + 1);
  for (const Eigen::VectorXd& row : r.rows)
    for (Eigen::Index c : kept) h = fnv1a(h, &row(c), sizeof(double));
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << h << " rows " << std::dec << r.rows.size();
  return os.str();
}

}  // namespace

// The hashes are those of GCC in an optimised build without sanitizers (the configuration
// they were made in); another compiler or a sanitizer build (clang -O1 in tools/dev/sanitize.sh)
// may round differently, so the comparison is made only in that configuration.
#if defined(__clang__) || !defined(__OPTIMIZE__) || defined(__SANITIZE_ADDRESS__)
#define FLEXTRACK_HASHES_APPLY 0
#else
#define FLEXTRACK_HASHES_APPLY 1
#endif

BOOST_AUTO_TEST_CASE(straight_rail_histories_are_bit_identical_to_before_the_irregularity) {
  if (!FLEXTRACK_HASHES_APPLY) {
    BOOST_TEST_MESSAGE("skipped: the golden hashes are those of an optimised GCC build without sanitizers");
    return;
  }
  struct Case {
    std::string scene;
    double dt;  ///< 0: the scene's own
    std::string golden;
  };
  const std::vector<Case> cases = {
      {"example1.json", 0, "aedd44c8b0f7cd22 rows 401"},
      {"example2_alpha0.2_mu0.5.json", 0, "e3fd51aeb92a16cf rows 401"},
      {"transporter3d.json", 0.002, "8c5f274a1453cda6 rows 2001"},
  };
  for (const auto& [scene, dt, golden] : cases) {
    const std::string h = historyHash(scene, dt);
    BOOST_TEST_MESSAGE(scene << ": " << h);
    BOOST_TEST(h == golden, scene);
  }
}
