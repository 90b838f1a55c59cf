// The spatial coach: car bodies and bogies that roll, wheelsets with a wheel on each of two
// rails, the suspension per side (coach.hpp, makeRailVehicle3d; docs/theory.md, "Rail
// vehicles", "In 3D").

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/text_detail.hpp"
#include "flextrack/railway/coach.hpp"
#include "railway/train_builder.hpp"

namespace flextrack {

namespace detail {

std::vector<std::pair<std::string, int>> TrainBuilder::addWheelset3d(double sigma, int bogie, double x,
                                                                     const CoachSpec& c, const std::string& name) {
  const double h = half_gauge;
  std::vector<std::pair<std::string, int>> named;
  SuspensionBody wheel;  // a wheel or a contact point: every translation
  for (int k = 0; k < 3; ++k) wheel.dofs[k] = true;
  if (nextContactStiffness() > 0) {
    // The wheelset rolls on its two contact springs; two point masses m_w / 2 at -+h have the
    // roll inertia m_w h^2 / 2, as the two wheels of the rigid contact below.
    SuspensionBody ws;
    ws.position = at(sigma);
    ws.dofs[vertical] = ws.dofs[roll] = true;
    ws.mass = c.wheelset_mass;
    ws.rotary_inertia(roll - 3) = c.wheelset_mass * h * h / 2;
    const int node = layout.addBody(ws);
    for (int side = 0; side < 2; ++side) {
      const double y = side == 0 ? -h : h;
      const double kc = nextContactStiffness();
      wheel.position = at(sigma) + y * l;
      const int contact = layout.addBody(wheel);  // massless: the rail carries it
      addSpring(contact, 0, 0, node, 0, y, kc, 0);
      addSpring(bogie, x, y, node, 0, y, c.primary_stiffness / 2, c.primary_damping / 2);
      out.contact_nodes.push_back(contact);
      out.contact_offsets.push_back(sigma);
      out.contact_sides.push_back(side);
    }
    named.push_back({name, node});
    return named;
  }
  for (int side = 0; side < 2; ++side) {
    const double y = side == 0 ? -h : h;
    wheel.position = at(sigma) + y * l;
    wheel.mass = c.wheelset_mass / 2;
    const int node = layout.addBody(wheel);
    addSpring(bogie, x, y, node, 0, 0, c.primary_stiffness / 2, c.primary_damping / 2);
    out.contact_nodes.push_back(node);
    out.contact_offsets.push_back(sigma);
    out.contact_sides.push_back(side);
    named.push_back({name + (side == 0 ? "_left" : "_right"), node});
  }
  return named;
}

}  // namespace detail

RailVehicle makeRailVehicle3d(const TrainSpec& train, const Eigen::Vector3d& left, const Eigen::Vector3d& right,
                              const Eigen::Vector3d& direction, const Eigen::Vector3d& up) {
  const auto require = [](bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument("rail vehicle: " + message);
  };
  detail::TrainBuilder t;
  t.layout.dim = 3;
  t.e = direction;
  t.n = up;
  t.l = direction.cross(up);
  const int v_axis = detail::axisOf(up), p_axis = detail::axisOf(t.l), r_axis = detail::axisOf(direction);
  require(v_axis >= 0 && p_axis >= 0 && r_axis >= 0 && std::abs(direction.dot(up)) < 1e-12,
          "the travel direction and the vertical must be perpendicular unit vectors along coordinate axes");
  t.vertical = v_axis;
  t.pitch = 3 + p_axis;
  t.roll = 3 + r_axis;
  // The rails side by side: their points at rail coordinate 0 differ along l only (to round-off
  // of their coordinates, 1e-9 of the gauge).
  const Eigen::Vector3d across = right - left;
  const double gauge = across.dot(t.l);
  require(std::isfinite(gauge) && gauge > 0,
          "the right rail must lie at +l = e x n from the left one (facing the travel, vertical up), found the "
          "lateral distance " + detail::num(gauge, 6) + " m");
  require(std::abs(across.dot(direction)) <= 1e-9 * gauge && std::abs(across.dot(up)) <= 1e-9 * gauge,
          "the two rails must start side by side (at rail coordinate 0 their running lines differ by " +
              detail::num(across.dot(direction), 6) + " m along the travel and " + detail::num(across.dot(up), 6) +
              " m vertically)");
  t.half_gauge = gauge / 2;
  t.origin = (left + right) / 2;
  detail::buildTrain(t, train);
  t.out.model = assembleSuspension(t.layout, "vehicle (rail_vehicle)");
  return std::move(t.out);
}

}  // namespace flextrack
