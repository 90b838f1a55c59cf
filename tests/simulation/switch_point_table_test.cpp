// Tests of lib/src/simulation/switch_points.hpp: SwitchPointTable finds the switch points of a
// step as ContactKinematics::switchPoints does (its independent, per-wheel search), bit for bit.
#include <boost/test/unit_test.hpp>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/scene/scene.hpp"
#include "simulation/switch_points.hpp"

using namespace flextrack;

namespace {

std::string model(const std::string& name) { return std::string(FLEXTRACK_SOURCE_DIR) + "/reference_models/" + name; }

// The same values with the same bits (memcmp: +0 and -0 differ), in the same order.
bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// Every query of (lo, hi): the run's steps (both directions), intervals ending on a switch
// point or within its tolerance (1e-12 of the rail length) of it, and random spans.
void checkScene(const std::string& file) {
  const Scene scene = loadScene(model(file));
  const ReducedModel rm(scene.model);
  const ContactKinematics& ck = rm.contact();
  const detail::SwitchPointTable table(ck);
  std::vector<double> points;  // every wheel's station - offset
  double L = 0;
  for (int k = 0; k < ck.numWheels(); ++k) {
    const std::vector<double>& st = ck.stations(ck.wheels()[k].rail);
    L = std::max(L, st.back());
    for (double x : st) points.push_back(x - ck.offset(k));
  }
  const double s_min = *std::min_element(points.begin(), points.end()) - 1.0;
  const double s_max = *std::max_element(points.begin(), points.end()) + 1.0;
  std::vector<double> got;
  long checked = 0, nonempty = 0;
  auto check = [&](double a, double b) {
    table.find(a, b, got);
    const std::vector<double> want = ck.switchPoints(a, b);
    if (!sameBits(got, want)) BOOST_ERROR(file << ": (" << a << ", " << b << "]: " << got.size() << " points, expected " << want.size());
    ++checked;
    nonempty += want.empty() ? 0 : 1;
  };
  const double h = 0.04;  // 80 m/s x 0.5 ms: the steps of train_bridge.json
  for (double s = s_min; s < s_max; s += h) {
    check(s, s + h);
    check(s + h, s);
  }
  for (double v : points)
    for (double d : {0.0, 1e-13 * L, -1e-13 * L, 2e-12 * L, -2e-12 * L, 1e-9}) {
      check(v - 0.01, v + d);
      check(v + d, v + 0.01);
      check(v + d, v - 0.01);
    }
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(s_min, s_max);
  for (int i = 0; i < 2000; ++i) check(u(gen), u(gen));
  BOOST_TEST_MESSAGE(file << ": " << checked << " intervals, " << nonempty << " with switch points");
  BOOST_TEST(nonempty > 100);  // the queries do meet switch points
}

}  // namespace

// 50 axles of HSLM-A1 on one rail of 30 elements: many wheels share the stations' values.
BOOST_AUTO_TEST_CASE(table_equals_switch_points_train) { checkScene("studies/train_bridge.json"); }

// A frame vehicle on two rails (two tolerances, offsets of both signs).
BOOST_AUTO_TEST_CASE(table_equals_switch_points_two_rails) { checkScene("transporter3d.json"); }
