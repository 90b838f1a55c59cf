// The vehicle's "constrain" key: which translations each wheel's contact constrains
// (Wheel::constrained; docs/theory.md, "Wheels that roll along the rail"; docs/scene-format.md).

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "flextrack/reduction/mode_kinds.hpp"
#include "scene/scene_readers.hpp"

namespace flextrack::detail {
namespace {

// A direction component counts as 0 or 1 to 1e-12 (the rails' unit direction comes from node
// coordinates: exact along an axis, off by ~1e-16 otherwise; a real obliquity is far larger).
constexpr double kAxisTol = 1e-12;

std::string vec(const Eigen::Vector3d& v, int dim) {
  std::ostringstream os;
  os << "(" << v(0) << ", " << v(1);
  if (dim == 3) os << ", " << v(2);
  os << ")";
  return os.str();
}

// The global axis a named track-frame direction lies along, or -1.
int axisOf(const Eigen::Vector3d& d, int dim) {
  for (int c = 0; c < dim; ++c)
    if (std::abs(std::abs(d(c)) - 1) <= kAxisTol) return c;
  return -1;
}

}  // namespace

std::array<bool, 3> readWheelConstraint(const JsonValue& v, int dim, const TrackFrame& frame) {
  std::vector<std::string> names{"along", "normal", "Ux", "Uy"};
  if (dim == 3) names = {"along", "normal", "lateral", "Ux", "Uy", "Uz"};
  std::array<bool, 3> out{false, false, false};
  if (dim == 2) out[2] = true;  // no z in a planar model: keep the default bit
  for (const JsonValue& item : v.array(1)) {
    const std::string name = item.choice(names);
    int axis = -1;
    if (name[0] == 'U') {
      axis = name[1] - 'x';
    } else {
      const Eigen::Vector3d& d = name == "along" ? frame.along : name == "normal" ? frame.normal : frame.lateral;
      axis = axisOf(d, dim);
      if (axis < 0)
        item.fail(std::string("a component along a coordinate axis: the track's ") + name + " direction " +
                  vec(d, dim) + " is not one (name the translations Ux, Uy" + (dim == 3 ? ", Uz" : "") + " instead)");
    }
    if (out[axis]) item.fail("each translation once (the " + std::string(1, "xyz"[axis]) + " translation is listed twice)");
    out[axis] = true;
  }
  return out;
}

std::vector<std::array<bool, 3>> readWheelConstraints(const JsonValue& v, int count, int dim,
                                                      const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                                                      const Eigen::Vector3d& up) {
  const TrackFrame frame = trackFrame(dim, travel, gravity, up);
  std::vector<std::array<bool, 3>> out;
  const std::vector<JsonValue> items = v.array(1);
  if (items[0].json().is_string()) {  // one list for every wheel
    out.assign(count, readWheelConstraint(v, dim, frame));
  } else {
    if (static_cast<int>(items.size()) != count)
      v.fail(std::to_string(count) + " lists of components (one per wheel), or one list for all wheels");
    for (const JsonValue& w : items) out.push_back(w.json().is_null() ? std::array<bool, 3>{true, true, true}
                                                                      : readWheelConstraint(w, dim, frame));
  }
  checkWheelConstraints(v, out, dim, travel, [&](int k) { return items[0].json().is_string() ? v : items[k]; });
  return out;
}

void checkWheelConstraints(const JsonValue& where, const std::vector<std::array<bool, 3>>& constrained, int dim,
                           const Eigen::Vector3d& travel, const std::function<JsonValue(int)>& item) {
  bool driven = false;
  for (std::size_t k = 0; k < constrained.size(); ++k) {
    bool along = true;
    for (int c = 0; c < dim; ++c) {
      if (constrained[k][c]) continue;
      const double ec = std::abs(travel(c));
      if (ec > kAxisTol) along = false;
      if (ec > kAxisTol && std::abs(ec - 1) > kAxisTol)
        item(static_cast<int>(k)).fail("free translations along or across the track: the " + std::string(1, "xyz"[c]) +
                                       " translation is left free, but the travel direction " + vec(travel, dim) +
                                       " is neither along nor across that axis (constrain it, or align the track "
                                       "with an axis)");
    }
    driven = driven || along;
  }
  if (!driven)
    where.fail("at least one wheel (the driven one) constrained \"along\" the track (travel direction " +
               vec(travel, dim) + "): no wheel is constrained along the track, so the motion s(t) would not be "
               "prescribed");
}

std::vector<Wheel> readVehicleWheels(const JsonValue& wv, int vehicle_nodes, int rails, int dim,
                                     const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                                     const Eigen::Vector3d& up) {
  const std::vector<JsonValue> items = wv.array(1);
  const TrackFrame frame = trackFrame(dim, travel, gravity, up);
  std::vector<Wheel> wheels;
  for (const JsonValue& w : items) {
    w.requireKeys({"node", "rail", "constrain"});
    Wheel wh;
    wh.node = w.at("node").index(vehicle_nodes, "a vehicle node");
    wh.rail = w.has("rail") ? w.at("rail").index(rails, "a rail") : 0;
    if (auto cv = w.find("constrain")) wh.constrained = readWheelConstraint(*cv, dim, frame);
    wheels.push_back(wh);
  }
  std::vector<std::array<bool, 3>> cs;
  for (const Wheel& wh : wheels) cs.push_back(wh.constrained);
  checkWheelConstraints(wv, cs, dim, travel, [&](int k) {
    const std::optional<JsonValue> c = items[k].find("constrain");
    return c ? *c : items[k];
  });
  return wheels;
}

void linkFreeWheels(FeModel& wheel_set, const std::vector<Wheel>& wheels) {
  // A rigid vehicle's wheels move together: each wheel component left free is joined by a
  // spring to the same component of every wheel that constrains it. Its constraint mode
  // (Eq. 25) is then the mean of those wheels' motion along that axis, whatever the stiffness
  // (Eq. 25 is homogeneous in K), and Kcc = phi~2^T K2 phi~2 = 0 for a rigid translation; the
  // stiffness would enter only through fixed-interface modes, and a "wheels" vehicle keeps none.
  const int dim = wheel_set.dim;
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t k = 0; k < wheels.size(); ++k)
    for (int c = 0; c < dim; ++c) {
      if (wheels[k].constrained[c]) continue;
      const int a = wheel_set.dof(wheels[k].node, c);
      for (const Wheel& w : wheels) {
        if (!w.constrained[c]) continue;
        const int b = wheel_set.dof(w.node, c);
        t.emplace_back(a, a, 1.0);
        t.emplace_back(b, b, 1.0);
        t.emplace_back(a, b, -1.0);
        t.emplace_back(b, a, -1.0);
      }
    }
  Eigen::SparseMatrix<double> links(wheel_set.numDofs(), wheel_set.numDofs());
  links.setFromTriplets(t.begin(), t.end());
  wheel_set.K += links;
}

}  // namespace flextrack::detail
