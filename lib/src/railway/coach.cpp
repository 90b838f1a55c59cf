// Rail vehicles as FE vehicles: coaches and trains of rigid bodies on suspension springs
// (coach.hpp; docs/theory.md, "Rail vehicles").

#include "flextrack/railway/coach.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "flextrack/railway/suspension.hpp"

#include "common/text_detail.hpp"
#include "railway/train_builder.hpp"

namespace flextrack {

using detail::TrainBuilder;
using detail::axisOf;

namespace {

void requireCoach(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("rail vehicle: " + message);
}

/// A value in a message: 6 significant digits (the readers' shortest form, common/text_detail.hpp).
std::string num6(double v) { return detail::num(v, 6); }

void checkCoach(const CoachSpec& c, const std::string& who, bool articulated, bool needs_length, bool spatial) {
  const auto positive = [&](double v, const char* field) {
    requireCoach(std::isfinite(v) && v > 0, who + "." + field + " must be > 0, found " + num6(v));
  };
  const auto nonNegative = [&](double v, const char* field) {
    requireCoach(std::isfinite(v) && v >= 0, who + "." + field + " must be >= 0, found " + num6(v));
  };
  positive(c.car_body_mass, "car_body.mass");
  positive(c.car_body_pitch_inertia, "car_body.pitch_inertia");
  positive(c.bogie_mass, "bogie.mass");
  positive(c.bogie_pitch_inertia, "bogie.pitch_inertia");
  positive(c.wheelset_mass, "wheelset.mass");
  positive(c.primary_stiffness, "primary.stiffness");
  nonNegative(c.primary_damping, "primary.damping");
  positive(c.secondary_stiffness, "secondary.stiffness");
  nonNegative(c.secondary_damping, "secondary.damping");
  positive(c.bogie_distance, "bogie_distance");
  positive(c.axle_distance, "axle_distance");
  if (spatial) {
    positive(c.car_body_roll_inertia, "car_body.roll_inertia");
    positive(c.bogie_roll_inertia, "bogie.roll_inertia");
    nonNegative(c.secondary_half_spacing, "secondary.half_spacing");
  }
  // The wheelsets of a coach's two bogies must not overlap (a shared bogie of an articulated
  // train has one axle set: its neighbours' axles are a bogie distance away).
  requireCoach(c.axle_distance < c.bogie_distance,
          who + ".axle_distance (" + num6(c.axle_distance) + ") must be less than bogie_distance (" +
              num6(c.bogie_distance) + ")");
  if (needs_length && !articulated)
    requireCoach(std::isfinite(c.length) && c.length >= c.bogie_distance + c.axle_distance,
            who + ".length (" + num6(c.length) + ") must be at least bogie_distance + axle_distance (" +
                num6(c.bogie_distance + c.axle_distance) + "): the coupling sits at the car-body ends");
}

}  // namespace

namespace detail {

int axisOf(const Eigen::Vector3d& v) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(std::abs(v(c)) - 1) < 1e-12 && std::abs(v.norm() - 1) < 1e-12) return c;
  return -1;
}

double TrainBuilder::nextContactStiffness() const {
  const std::size_t w = out.contact_nodes.size();
  return w < wheel_contact_stiffness.size() ? wheel_contact_stiffness[w] : contact_stiffness;
}

int TrainBuilder::addRigid(double sigma, double mass, double pitch_inertia, double roll_inertia) {
  SuspensionBody b;
  b.position = at(sigma);
  b.dofs[vertical] = b.dofs[pitch] = true;
  if (spatial()) b.dofs[roll] = true;
  b.mass = mass;
  b.rotary_inertia(pitch - 3) = pitch_inertia;
  if (spatial()) b.rotary_inertia(roll - 3) = roll_inertia;
  return layout.addBody(b);
}

void TrainBuilder::addSpring(int a, double xa, double ya, int b, double xb, double yb, double k, double c) {
  layout.springs.push_back({a, b, xa * e + ya * l, xb * e + yb * l, n, k, c});
}

void TrainBuilder::addSuspension(int a, double xa, int b, double xb, double y, double k, double c) {
  if (!spatial()) return addSpring(a, xa, 0, b, xb, 0, k, c);
  for (double side : {-1.0, 1.0}) addSpring(a, xa, side * y, b, xb, side * y, k / 2, c / 2);
}

std::vector<std::pair<std::string, int>> TrainBuilder::addWheelset(double sigma, int bogie, double x,
                                                                   const CoachSpec& c, const std::string& name) {
  if (spatial()) return addWheelset3d(sigma, bogie, x, c, name);
  // The contact point, and with a contact spring the wheelset node above it.
  SuspensionBody wheel;
  wheel.position = at(sigma);
  for (int k = 0; k < layout.dim; ++k) wheel.dofs[k] = true;
  int mass_node = -1;
  const double kc = nextContactStiffness();
  if (kc > 0) {
    const int contact = layout.addBody(wheel);  // massless: the rail carries it
    SuspensionBody ws;
    ws.position = at(sigma);
    ws.dofs[vertical] = true;
    ws.mass = c.wheelset_mass;
    mass_node = layout.addBody(ws);
    addSpring(contact, 0, 0, mass_node, 0, 0, kc, 0);
    out.contact_nodes.push_back(contact);
  } else {
    wheel.mass = c.wheelset_mass;
    mass_node = layout.addBody(wheel);
    out.contact_nodes.push_back(mass_node);
  }
  out.contact_offsets.push_back(sigma);
  out.contact_sides.push_back(0);
  addSpring(bogie, x, 0, mass_node, 0, 0, c.primary_stiffness, c.primary_damping);
  return {{name, mass_node}};
}

int TrainBuilder::addBogie(double sigma, const CoachSpec& c) {
  const int bogie = addRigid(sigma, c.bogie_mass, c.bogie_pitch_inertia, c.bogie_roll_inertia);
  const int j = static_cast<int>(out.contact_nodes.size());
  const int w = spatial() ? j / 2 : j;  // wheelsets so far (a spatial one has two wheels)
  const double b = c.axle_distance / 2;
  out.parts.push_back({"bogie_" + std::to_string(w / 2 + 1), bogie});
  for (const auto& [name, node] : addWheelset(sigma + b, bogie, b, c, "wheelset_" + std::to_string(w + 1)))
    out.parts.push_back({name, node});
  for (const auto& [name, node] : addWheelset(sigma - b, bogie, -b, c, "wheelset_" + std::to_string(w + 2)))
    out.parts.push_back({name, node});
  return bogie;
}

void buildTrain(TrainBuilder& t, const TrainSpec& train) {
  requireCoach(!train.coaches.empty(), "a train needs at least one coach");
  requireCoach(std::isfinite(train.contact_stiffness) && train.contact_stiffness >= 0,
          "contact_stiffness must be >= 0 (0: rigid contact), found " + num6(train.contact_stiffness));
  for (double k : train.wheel_contact_stiffness)
    requireCoach(std::isfinite(k) && k > 0, "a wheel's contact stiffness must be > 0, found " + num6(k));
  requireCoach(std::isfinite(train.coupling_stiffness) && train.coupling_stiffness >= 0 &&
              std::isfinite(train.coupling_damping) && train.coupling_damping >= 0,
          "the coupling stiffness and damping must be >= 0");
  requireCoach(std::isfinite(train.offset), "offset must be finite");
  t.contact_stiffness = train.contact_stiffness;
  t.wheel_contact_stiffness = train.wheel_contact_stiffness;
  const int nc = static_cast<int>(train.coaches.size());
  const bool coupled = train.coupling_stiffness > 0 || train.coupling_damping > 0;
  for (int k = 0; k < nc; ++k)
    checkCoach(train.coaches[k], "coaches[" + std::to_string(k) + "]", train.articulated, coupled && nc > 1,
               t.spatial());
  // Car bodies: conventional coaches end to end, articulated ones pivot to pivot.
  double sigma = train.offset;
  int shared_bogie = -1;  // articulated: the bogie under the previous car body's rear pivot
  for (int k = 0; k < nc; ++k) {
    const CoachSpec& c = train.coaches[k];
    const double a = c.bogie_distance / 2;
    const double y2 = c.secondary_half_spacing > 0 ? c.secondary_half_spacing : t.half_gauge;
    if (k > 0) {
      const CoachSpec& p = train.coaches[k - 1];
      sigma -= train.articulated ? p.bogie_distance / 2 + a : (p.length + c.length) / 2;
    }
    const int body = t.addRigid(sigma, c.car_body_mass, c.car_body_pitch_inertia, c.car_body_roll_inertia);
    t.out.car_bodies.push_back({body, a, -a});
    t.out.parts.push_back({"car_body_" + std::to_string(k + 1), body});
    if (nc == 1) t.out.parts.push_back({"car_body", body});
    const int front = train.articulated && k > 0 ? shared_bogie : t.addBogie(sigma + a, c);
    const int rear = t.addBogie(sigma - a, c);
    t.addSuspension(front, 0, body, a, y2, c.secondary_stiffness, c.secondary_damping);
    t.addSuspension(rear, 0, body, -a, y2, c.secondary_stiffness, c.secondary_damping);
    if (coupled && k > 0) {  // on the centre line, at the touching ends or at the shared pivot
      const CarBody& prev = t.out.car_bodies[k - 1];
      const double lp = train.articulated ? prev.rear_pivot : -train.coaches[k - 1].length / 2;
      const double lc = train.articulated ? a : c.length / 2;
      t.addSpring(prev.node, lp, 0, body, lc, 0, train.coupling_stiffness, train.coupling_damping);
    }
    shared_bogie = rear;
  }
  requireCoach(train.wheel_contact_stiffness.empty() || train.wheel_contact_stiffness.size() == t.out.contact_nodes.size(),
          "wheel_contact_stiffness has " + std::to_string(train.wheel_contact_stiffness.size()) +
              " entries for " + std::to_string(t.out.contact_nodes.size()) + " wheels");
}

}  // namespace detail

RailVehicle makeRailVehicle(const TrainSpec& train, int dim, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& direction, const Eigen::Vector3d& up) {
  requireCoach(dim == 2, "the rail vehicle is planar (bounce and pitch): dim must be 2, found " + std::to_string(dim) +
                        " (makeRailVehicle3d builds the spatial one)");
  TrainBuilder t;
  t.layout.dim = dim;
  t.origin = origin;
  t.e = direction;
  t.n = up;
  t.l = direction.cross(up);
  const int v_axis = axisOf(up), p_axis = axisOf(t.l);
  requireCoach(v_axis >= 0 && p_axis >= 0 && std::abs(direction.dot(up)) < 1e-12,
          "the travel direction and the vertical must be perpendicular unit vectors along coordinate axes");
  t.vertical = v_axis;
  t.pitch = 3 + p_axis;
  buildTrain(t, train);
  t.out.model = assembleSuspension(t.layout, "vehicle (rail_vehicle)");
  return std::move(t.out);
}

std::vector<double> staticWheelLoads(const RailVehicle& v, const Eigen::Vector3d& g) {
  requireCoach(g.norm() > 0, "the static wheel loads need gravity");
  const FeModel& m = v.model;
  const int n = m.numDofs();
  Eigen::VectorXd F = Eigen::VectorXd::Zero(n);  // M g on every translation (M is diagonal)
  for (int k = 0; k < m.numNodes(); ++k)
    for (int c = 0; c < 3; ++c)
      if (m.dof(k, c) >= 0) F(m.dof(k, c)) = m.M.coeff(m.dof(k, c), m.dof(k, c)) * g(c);
  std::vector<bool> contact(n, false);
  for (int w : v.contact_nodes)
    for (int c = 0; c < 3; ++c)
      if (m.dof(w, c) >= 0) contact[m.dof(w, c)] = true;
  std::vector<int> in;
  for (int i = 0; i < n; ++i)
    if (!contact[i]) in.push_back(i);
  const Eigen::MatrixXd K = Eigen::MatrixXd(m.K);
  Eigen::MatrixXd Knn(in.size(), in.size());
  Eigen::VectorXd Fn(in.size());
  for (std::size_t p = 0; p < in.size(); ++p) {
    Fn(p) = F(in[p]);
    for (std::size_t q = 0; q < in.size(); ++q) Knn(p, q) = K(in[p], in[q]);
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(Knn);
  requireCoach(ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.vectorD().minCoeff() > 0,
          "the suspension does not hold the bodies when the wheels are held (K_nn singular)");
  const Eigen::VectorXd un = ldlt.solve(Fn);
  const Eigen::Vector3d gd = g.normalized();
  std::vector<double> Q;
  for (int w : v.contact_nodes) {
    double q = 0;
    for (int c = 0; c < 3; ++c) {
      const int i = m.dof(w, c);
      if (i < 0) continue;
      double f = F(i);  // the force of the vehicle on the rail: F_c - K_cn u_n
      for (std::size_t p = 0; p < in.size(); ++p) f -= K(i, in[p]) * un(p);
      q += f * gd(c);
    }
    Q.push_back(q);
  }
  return Q;
}

}  // namespace flextrack
