#pragma once
/// @file
/// Analytic and semi-analytic beam series of the validation harness (pure Eigen + GSL,
/// independent of the flextrack library):
///  - pinned_beam.hpp      beam data, static deflection (closed form and sine series)
///  - moving_force.hpp     moving constant force, closed-form modal series (Fryba)
///  - free_free_modes.hpp  free-free roots and overflow-free mode shapes
///  - moving_mass.hpp      moving masses, Galerkin with full inertial coupling (pinned, free-free)
///  - convergence.hpp      N / 2N / 4N convergence study

#include "series/convergence.hpp"
#include "series/free_free_modes.hpp"
#include "series/moving_force.hpp"
#include "series/moving_mass.hpp"
#include "series/pinned_beam.hpp"
