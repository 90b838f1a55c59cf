// The slow stiff cases of the GSL BDF (reference_models/extreme/): msbdf on the stiff vehicles
// of 1e4 and 1e5 omega_1 and on the 150-mode structure. It is stable and accurate there, but
// its steps still follow the stiff mode (docs/stability.md), so these runs take 8-60 s each in
// a Release build (1 min 46 s in all); they have their own executable, labelled "slow", which
// the sanitizer job leaves out (tools/dev/sanitize.sh: the same msbdf code runs there on the 1e2
// and 1e3 scenes of extreme_stiff_test.cpp).

#include <boost/test/unit_test.hpp>

#include "extreme_common.hpp"

using namespace flextrack;

// Against generalized-alpha at a quarter of its step, whose own error is below 2% for these
// scenes (extreme_stiff_test, checkGalpha): a difference above 2% + the 1% asked of the
// adaptive runs would be msbdf's. Measured 3.4e-3 (1e4) and 9.9e-4 (1e5).
BOOST_AUTO_TEST_CASE(stiff_vehicle_bdf_1e4_handled) {
  extreme::checkHandled("stiff_vehicle_1e4_bdf", "stiff_vehicle_1e4_galpha", 3e-2);
}
BOOST_AUTO_TEST_CASE(stiff_vehicle_bdf_1e5_handled) {
  extreme::checkHandled("stiff_vehicle_1e5_bdf", "stiff_vehicle_1e5_galpha", 3e-2);
}

// 150 modes (omega_max / omega_1 = 21262): msbdf against generalized-alpha at the scene's
// 4000 steps, which is within 2.7e-5 of the 12-mode run (extreme_stiff_test); measured 8.2e-5.
BOOST_AUTO_TEST_CASE(many_modes_bdf_handled) {
  extreme::checkHandled("many_modes_bdf", "many_modes_galpha", 1e-3, 1);
}
