#include "flextrack/algorithm/acceleration_cutoff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace flextrack {

namespace {

std::string hzText(double f) {
  std::ostringstream os;
  os.precision(4);
  os << f << " Hz";
  return os.str();
}

}  // namespace

double en1990CutoffHz(const Eigen::VectorXd& f) {
  if (f.size() == 0) throw std::invalid_argument("en1990CutoffHz: no flexible frequency");
  // EN 1990 A2.4.4.2.1(4)P: "the greater of 30 Hz, 1.5 times the frequency of the fundamental
  // mode of vibration of the member being considered and the frequency of the third mode".
  double hz = std::max(30.0, 1.5 * f(0));
  if (f.size() >= 3) return std::max(hz, f(2));
  // f_3 is above every frequency given: when the other two terms do not reach the last one,
  // the rule takes f_3 > f(last) and so every given mode.
  return hz >= f(f.size() - 1) ? hz : std::numeric_limits<double>::infinity();
}

ResolvedCutoff resolveCutoff(const AccelerationCutoff& cutoff, const Modes& modes, const std::string& where) {
  ResolvedCutoff r;
  const int m1 = static_cast<int>(modes.lambda.size());
  const int first = std::min(modes.firstFlexible(), m1);
  r.mask = Eigen::VectorXd::Ones(m1);
  r.flexible_kept = m1 - first;
  r.flexible_below = r.flexible_kept;
  if (!cutoff.active()) return r;
  r.active = true;
  // f_j = omega_j / (2 pi) of the flexible modes, ascending as lambda is.
  Eigen::VectorXd f(r.flexible_kept);
  for (int j = 0; j < r.flexible_kept; ++j) f(j) = std::sqrt(std::max(0.0, modes.lambda(first + j))) / (2 * std::numbers::pi);
  if (cutoff.kind == AccelerationCutoff::Kind::Hz) {
    r.hz = cutoff.hz;
    r.rule = hzText(cutoff.hz);
  } else if (r.flexible_kept == 0) {
    r.hz = 30.0;
    r.rule = "en1990: no flexible mode kept, 30 Hz";
  } else {
    r.hz = en1990CutoffHz(f);
    std::ostringstream os;
    os << "en1990: max(30 Hz, 1.5 f1 = " << hzText(1.5 * f(0));
    if (r.flexible_kept >= 3) os << ", f3 = " << hzText(f(2));
    else os << ", f3 not kept";
    os << ") = " << (std::isfinite(r.hz) ? hzText(r.hz) : std::string("above every kept mode"));
    r.rule = os.str();
  }
  r.flexible_below = 0;
  for (int j = 0; j < r.flexible_kept; ++j) {
    const bool in = f(j) <= r.hz;
    r.mask(first + j) = in ? 1.0 : 0.0;
    r.flexible_below += in ? 1 : 0;
  }
  std::ostringstream w;
  if (r.flexible_below == 0)
    w << where << ".acceleration_cutoff: the model keeps no flexible mode up to the cutoff (" << r.rule
      << "; the lowest kept mode is " << (r.flexible_kept ? hzText(f(0)) : std::string("none"))
      << "): the acceleration holds only the rigid-body modes";
  else if (r.flexible_kept > 0 && r.hz > f(r.flexible_kept - 1))
    w << where << ".acceleration_cutoff: the cutoff (" << r.rule << ") lies above the highest kept mode ("
      << hzText(f(r.flexible_kept - 1)) << "): all " << r.flexible_below
      << " kept flexible modes are below it, and the modes between them and the cutoff are missing "
         "(keep more structure modes)";
  r.warning = w.str();
  return r;
}

}  // namespace flextrack
