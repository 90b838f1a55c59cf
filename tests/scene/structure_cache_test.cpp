// StructureCache (scene.hpp): a study's cases read and check each structure once, and a case
// read through the cache is the scene parseScene reads without one (the independent path),
// bit for bit: K, M, the first flexible frequency and the nondimensional speed it sets.

#include <boost/test/unit_test.hpp>

#include <cstring>
#include <string>
#include <thread>

#include "flextrack/study/study.hpp"
#include "flextrack/study/study_sweep.hpp"

using namespace flextrack;

namespace {

const std::string kModels = std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models";

bool sameSparse(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  const Eigen::MatrixXd da(a), db(b);
  return std::memcmp(da.data(), db.data(), sizeof(double) * da.size()) == 0;
}

/// The case through the study's cache equals the same text read without a cache.
void checkSameAsUncached(const Study& st, std::size_t i) {
  const Scene cached = caseScene(st, i);
  const Scene fresh = parseScene(caseSceneText(st, i), st.scene_path);
  BOOST_TEST(sameSparse(cached.model.structure.K, fresh.model.structure.K));
  BOOST_TEST(sameSparse(cached.model.structure.M, fresh.model.structure.M));
  BOOST_TEST(cached.model.structure.numDofs() == fresh.model.structure.numDofs());
  BOOST_TEST(cached.scales.omega1 == fresh.scales.omega1);  // exact: the same eigen-solve
  BOOST_TEST(cached.scales.speed == fresh.scales.speed);
  BOOST_TEST(cached.scales.structure_mass == fresh.scales.structure_mass);
  BOOST_TEST(cached.model.structure_modes == fresh.model.structure_modes);
}

}  // namespace

// Example 1's alpha x mu grid: one beam, read once for all six cases (planSweep reads every
// case, runCase reads it again: without the cache that was 12 reads and 24 eigen-solves).
BOOST_AUTO_TEST_CASE(a_grid_over_the_vehicle_and_speed_reads_its_structure_once) {
  const Study st = parseStudy(R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "nondimensional.alpha", "values": [0.1, 0.2, 0.3]},
             {"key": "nondimensional.mu", "values": [0.1, 0.5]}]})", "s.json");
  BOOST_REQUIRE(st.structures);
  const SweepPlan plan = planSweep(st, 2);
  BOOST_TEST(plan.groups.size() == 2u);
  for (std::size_t i = 0; i < caseCount(st); ++i) checkSameAsUncached(plan.study, i);
  // The plan's copy of the study shares the cache: planSweep read the structure, the six
  // caseScene calls found it.
  BOOST_TEST(st.structures->structuresRead() == 1);
  BOOST_TEST(st.structures->frequenciesComputed() == 1);
}

// Structure keys that change the FE model get their own entry; "damping" and "modes" are
// read per scene (they are not part of the cached model).
BOOST_AUTO_TEST_CASE(structures_that_differ_are_read_separately) {
  const Study mesh = parseStudy(R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "structure.elements", "values": [20, 40]}]})", "s.json");
  const Scene a = caseScene(mesh, 0), b = caseScene(mesh, 1);
  BOOST_TEST(a.model.structure.numDofs() != b.model.structure.numDofs());
  BOOST_TEST(a.scales.omega1 != b.scales.omega1);  // 20 and 40 elements: different first frequency
  checkSameAsUncached(mesh, 0);
  checkSameAsUncached(mesh, 1);
  BOOST_TEST(mesh.structures->structuresRead() == 2);

  const Study damping = parseStudy(R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "structure.damping", "values": [{"modal_ratio": 0.01}, {"modal_ratio": 0.05}]},
             {"key": "structure.modes", "values": [6, 12]}]})", "s.json");
  for (std::size_t i = 0; i < 4; ++i) checkSameAsUncached(damping, i);
  const Scene d0 = caseScene(damping, 0), d3 = caseScene(damping, 3);
  BOOST_TEST(d0.model.structure_modes == 6);
  BOOST_TEST(d3.model.structure_modes == 12);
  BOOST_TEST(damping.structures->structuresRead() == 1);
}

// A structure that fails its checks is not kept: every case that names it reports the error
// (a pinned beam declared with one rigid-body mode: the count check refuses it).
BOOST_AUTO_TEST_CASE(a_structure_that_fails_is_reported_by_every_case) {
  const Study st = parseStudy(R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "structure.rigid_body_modes", "values": [1]},
             {"key": "nondimensional.alpha", "values": [0.1, 0.2]}]})", "s.json");
  for (std::size_t i = 0; i < 2; ++i) {
    bool threw = false;
    try {
      caseScene(st, i);
    } catch (const InputError& e) {
      threw = std::string(e.what()).find("rigid-body") != std::string::npos;
    }
    BOOST_TEST(threw);
  }
  BOOST_TEST(st.structures->structuresRead() == 0);
}

// Two threads asking for one structure at once: one reads it, the other waits for it.
BOOST_AUTO_TEST_CASE(threads_share_one_read) {
  const Study st = parseStudy(R"({"scene": ")" + kModels + R"(/example1_alpha0.25_mu0.2_gamma0.json",
    "axes": [{"key": "nondimensional.alpha", "values": [0.1, 0.2, 0.3, 0.4]}]})", "s.json");
  std::vector<double> omega(4);
  std::vector<std::thread> pool;
  for (std::size_t i = 0; i < 4; ++i) pool.emplace_back([&, i] { omega[i] = caseScene(st, i).scales.omega1; });
  for (std::thread& t : pool) t.join();
  for (std::size_t i = 1; i < 4; ++i) BOOST_TEST(omega[i] == omega[0]);
  BOOST_TEST(st.structures->structuresRead() == 1);
  BOOST_TEST(st.structures->frequenciesComputed() == 1);
}
