// The momentum balance warning (momentum_notes.hpp).

#include "flextrack/report/momentum_notes.hpp"

#include "common/text_detail.hpp"

namespace flextrack {

// Why 1e-2. L_residual = L - L0 - integral of dL/dt - jumps (docs/theory.md, "Momentum"): for
// the model's own equations dL/dt is exact, so what is left is the integration's error. The
// torques are integrated by the trapezoidal rule on the integrator's steps h, whose error on a
// torque varying at omega is (omega h)^2 / 12 of its impulse, and the second-order integrators
// (generalized-alpha, Newmark) err on the state's momenta by the same order. The scale is the
// gross angular impulse (the integral of the torque terms' magnitudes, the jumps' and
// max |L - L0|), so at the 10 steps per period of the highest excited mode the step check asks
// for (kMinStepsPerPeriod), a torque wholly at that mode leaves (2 pi / 10)^2 / 12 = 3.3e-2; the
// drive's torques vary at the motion's own, far lower rates: a free box truss in orbit under a
// frame vehicle that travels and stops closes to 1.8e-5 of the scale at dt = 0.01 s, the orbit
// reference scene with a vehicle 1e4 times as stiff to 4.7e-6, and the steel one at steps of 1 s,
// near the period of the truss's first torsion mode, only to 3.6e-2
// (tests/report/momentum_warning_test.cpp). 1e-2, as
// kEnergyBalanceWarning for the energy, lies well above a consistent run and below the 3.3e-2 a
// torque at an unresolved mode leaves.
std::vector<std::string> momentumBalanceNotes(const RunResult& r) {
  if (!(r.momentum_scale > 0) || !(r.momentum_residual_max > kMomentumBalanceWarning * r.momentum_scale) ||
      !(r.momentum_residual_max > r.momentum_roundoff))
    return {};
  return {"the angular momentum balance closes only to " + detail::num(r.momentum_residual_max / r.momentum_scale, 3) +
          " of its scale (|L_residual| up to " + detail::num(r.momentum_residual_max, 4) +
          " N m s against a gross angular impulse of " + detail::num(r.momentum_scale, 4) +
          " N m s; L_*_residual in history.csv): the step does not resolve the modes the run excites, or the model "
          "misses a torque; on a free structure the attitude drifts by the residual over its moment of inertia per "
          "second. Halve integrator.dt: a consistent model's residual falls 4 times"};
}

}  // namespace flextrack
