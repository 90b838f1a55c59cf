#include "common/fixtures.hpp"

#include <initializer_list>

namespace flextrack {

BeamSection testBeamSection() {
  BeamSection s;
  s.E = 70e9;
  s.A = 0.01;
  s.Iz = 8.33e-6;
  s.Iy = 8.33e-6;
  s.J = 2 * 8.33e-6;
  s.G = 26e9;
  s.rho = 2700;
  return s;
}

FeModel testBeam2d(int elements) {
  return makeBeam(2, 10.0, elements, testBeamSection(), MassKind::Consistent, BeamEnds::PinnedPinned);
}

FeModel testTruss2d(int bays) {
  BeamSection chord;
  chord.E = 70e9;
  chord.A = 2e-3;
  chord.Iz = 1e-6;
  chord.rho = 2700;
  BeamSection web = chord;
  web.A = 1e-3;
  web.Iz = 0;  // bars: no bending
  return makePlanarTruss(bays, 1.0, 1.0, chord, web, MassKind::Consistent, false);
}

FeModel supportedBoxTruss(int bays) {
  BeamSection longeron = testBeamSection();
  BeamSection web = testBeamSection();
  web.A = 2e-3;
  FeModel t = makeBoxTruss(bays, 1.0, 1.0, longeron, web, MassKind::Consistent);
  auto fix = [](int node, std::initializer_list<int> comps) {
    Support s;
    s.node = node;
    for (int c : comps) s.fixed[c] = true;
    return s;
  };
  applySupports(t, {fix(0, {Ux, Uy, Uz}), fix(bays + 1, {Uy, Uz}), fix(bays, {Uy, Uz}), fix(2 * bays + 1, {Uz})});
  return t;
}

Rail wholeBeamRail(const FeModel& beam, double approach, double exit) {
  Rail r;
  for (int e = 0; e < static_cast<int>(beam.elements.size()); ++e) r.elements.push_back(e);
  r.approach_length = approach;
  r.exit_length = exit;
  return r;
}

}  // namespace flextrack
