// The round-off floor of the structure's modes (Modes::lambda_roundoff) and the note it raises
// (modeRoundoffNotes, plausibility.hpp), against the closed form of a pinned Euler-Bernoulli
// beam, omega_1 = (pi / L)^2 sqrt(EI / (rho A)). With the cubic Hermite elements the
// discretisation error of lambda_1 is of order (h / L)^4 (below 1e-12 from 1000 elements on),
// so what separates the computed lambda_1 from the closed form here is round-off: K in double
// precision cancels to about eps times the top of its spectrum, and the top grows as h^-4.

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/reduction/modal.hpp"
#include "flextrack/report/plausibility.hpp"

namespace {

using namespace flextrack;

struct Case {
  double length, I;
  int elements;
};

struct Outcome {
  double error;   // |lambda_1 - closed form| / closed form
  double floor;   // lambda_roundoff(0) / lambda_1
  double spread;  // lambda_spread(0) / lambda_1
  bool noted;     // modeRoundoffNotes names mode 1
};

Outcome solve(const Case& c) {
  BeamSection s;
  s.E = 2e11;
  s.A = 0.01;
  s.Iz = s.Iy = c.I;
  s.J = 2 * c.I;
  s.G = 8e10;
  s.rho = 7800;
  const FeModel beam = makeBeam(2, c.length, c.elements, s, MassKind::Consistent, BeamEnds::PinnedPinned,
                                Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  const Modes modes = lowestModes(beam, 4);
  BOOST_REQUIRE_EQUAL(modes.firstFlexible(), 0);
  BOOST_REQUIRE_EQUAL(modes.lambda_roundoff.size(), 4);
  BOOST_REQUIRE_EQUAL(modes.lambda_spread.size(), 4);  // 3 (elements + 1) - 2 DOFs > 600: the sparse solve
  const double exact = std::pow(std::numbers::pi / c.length, 4) * s.E * c.I / (s.rho * s.A);
  const double l1 = modes.lambda(0);
  const std::vector<std::string> notes = modeRoundoffNotes(modes);
  const Outcome o{std::abs(l1 - exact) / exact, modes.lambda_roundoff(0) / l1, modes.lambda_spread(0) / l1,
                  !notes.empty() && (notes[0].rfind("structure mode 1 ", 0) == 0 ||
                                     notes[0].rfind("structure modes 1,", 0) == 0)};
  BOOST_TEST_MESSAGE("L = " << c.length << " m, I = " << c.I << " m^4, " << c.elements << " elements: lambda_1 error "
                            << o.error << ", floor " << o.floor << ", spread " << o.spread
                            << (o.noted ? " (noted)" : ""));
  if (!notes.empty()) BOOST_TEST_MESSAGE("  " << notes[0]);
  return o;
}

}  // namespace

// A well-conditioned beam: the floor is small, the error below it, and no note.
BOOST_AUTO_TEST_CASE(a_well_conditioned_beam_has_a_small_floor_and_no_note) {
  const Outcome o = solve({100.0, 1e-2, 1000});
  BOOST_TEST(o.floor < 1e-4);
  BOOST_TEST(o.error <= o.floor);
  BOOST_TEST(!o.noted);
}

// Deep (r = 1 m) and slender (r = 1 cm) beams with ever shorter elements. Before the floor was
// kept, every one of these ran silently, the 20,000-element beam with omega_1 = 7.7 rad/s
// against the closed form's 5.0 (lambda_1 off by 138 %). Checked: every beam whose lambda_1 is
// off by more than the note's 1 % gets the note (none is missed), and where the floor is below
// 1 % the actual error is below the floor (there it is a bound: measured 4.6x to 550x above
// the error on these beams and the 1000-element one). Beyond that (floors of 38-57 %) the error
// is of the floor's order (0.27x to 2.1x it): such modes are round-off.
BOOST_AUTO_TEST_CASE(every_beam_whose_first_mode_is_off_by_a_percent_is_noted) {
  int noted = 0, off = 0;
  for (const Case& c : {Case{100.0, 1e-2, 4000}, Case{100.0, 1e-2, 8000}, Case{100.0, 1e-2, 16000},
                        Case{100.0, 1e-2, 20000}, Case{2000.0, 1e-6, 8000}, Case{2000.0, 1e-6, 16000}}) {
    const Outcome o = solve(c);
    if (o.error > kModeRoundoffTolerance) {
      ++off;
      BOOST_TEST(o.noted, "lambda_1 off by " << o.error << " without a note (floor " << o.floor << ")");
    }
    if (o.floor <= kModeRoundoffTolerance) BOOST_TEST(o.error <= o.floor);
    noted += o.noted;
  }
  BOOST_TEST(off >= 2);  // the scan reaches the regime it is about (16,000 and 20,000 deep)
  BOOST_TEST(noted >= off);
}
