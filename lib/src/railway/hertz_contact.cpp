// The linearised Hertz contact spring (hertz_contact.hpp).

#include "flextrack/railway/hertz_contact.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/text_detail.hpp"

namespace flextrack {

double linearisedHertzStiffness(double g, double p0) {
  if (!(std::isfinite(g) && g > 0))
    throw std::invalid_argument("rail vehicle: the Hertz coefficient must be > 0 [m/N^(2/3)], found " +
                                detail::num(g, 6));
  if (!(std::isfinite(p0) && p0 > 0))
    throw std::invalid_argument("rail vehicle: the static wheel load of a Hertz contact must be > 0, found " +
                                detail::num(p0, 6) + " N");
  return 3 / (2 * g) * std::cbrt(p0);
}

TrainSpec withHertzContact(TrainSpec train, double hertz_coefficient, const Eigen::Vector3d& g,
                           const std::function<RailVehicle(const TrainSpec&)>& build) {
  train.contact_stiffness = 0;
  train.wheel_contact_stiffness.clear();
  const std::vector<double> q0 = staticWheelLoads(build(train), g);
  for (std::size_t w = 0; w < q0.size(); ++w) {
    if (!(q0[w] > 0))
      throw std::invalid_argument("rail vehicle: wheel " + std::to_string(w) + " carries no static load (" +
                                  detail::num(q0[w], 6) + " N): no Hertz contact stiffness");
    train.wheel_contact_stiffness.push_back(linearisedHertzStiffness(hertz_coefficient, q0[w]));
  }
  return train;
}

}  // namespace flextrack
