#pragma once
/// @file
/// Private header: how well a collocation method (collocation_tableau.hpp) resolves a free
/// oscillation at a given number of steps per period, from its stability function
/// (docs/theory.md, "Collocation integrators", "The step a collocation method needs").

#include <complex>

#include "integrators/collocation_tableau.hpp"

namespace flextrack::detail {

/// R(z) = 1 + z b^T (I - z a)^-1 1: the factor by which one step of the method multiplies the
/// solution of y' = lambda y, z = h lambda (Hairer & Wanner II, Section IV.3).
std::complex<double> stabilityFunction(const CollocationTableau& t, std::complex<double> z);

/// The error after one period of the free undamped oscillation exp(i omega t) integrated with
/// N = 2 pi / (omega h) steps: | |R(i omega h)|^N exp(i N phi) - 1 |, phi the phase of
/// R(i omega h) followed continuously from omega h = 0 (so a step longer than half a period
/// is not aliased). 2 sin(dphi / 2) for a phase error dphi alone, 1 - rho^N for a damping alone.
double periodResponseError(const CollocationTableau& t, double omega_h);

/// The fewest steps per period N* (>= 1) for which every N >= N* (up to 1e4) makes at most
/// `tol` of periodResponseError; bisected to 1e-6 relative.
double minStepsPerPeriod(const CollocationTableau& t, double tol);

}  // namespace flextrack::detail
