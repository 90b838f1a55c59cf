#pragma once
/// @file
/// Shared test fixtures: small FE models with known properties.

#include "flextrack/track/contact.hpp"
#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

/// Aluminium-like section of the fixtures: E = 70 GPa, A = 0.01 m^2, Iz = 8.33e-6 m^4,
/// rho = 2700 kg/m^3 (3D data Iy = Iz, J = 2 Iz, G = 26 GPa for spatial use).
BeamSection testBeamSection();

/// Pinned-pinned (simply supported: pin at x = 0, roller at x = 10) planar beam along x,
/// length 10 m, `elements` equal Hermite elements, testBeamSection(), consistent mass.
/// First bending frequency (pi/10)^2 sqrt(EI/(rho A)) = 14.50 rad/s.
FeModel testBeam2d(int elements);

/// Free-free planar truss of `bays` bays of 1 m, depth 1 m: chords E = 70 GPa, A = 2e-3 m^2,
/// Iz = 1e-6 m^4, rho = 2700 kg/m^3 (Beam elements); web Bars, A = 1e-3 m^2, same material;
/// consistent mass. See makePlanarTruss for the numbering.
FeModel testTruss2d(int bays);

/// A supported 3D box truss of `bays` bays of 1 m (makeBoxTruss, testBeamSection() longerons,
/// webs with A = 2e-3 m^2, consistent mass; 5 DOFs a node): pinned at node 0, held in y, z at
/// nodes bays and bays + 1 and in z at 2 bays + 1, which leaves 20 (bays + 1) - 8 DOFs free
/// and no rigid-body mode.
FeModel supportedBoxTruss(int bays);

/// A rail along all elements of a beam (in element order), with rigid approach and exit track.
Rail wholeBeamRail(const FeModel& beam, double approach, double exit);

}  // namespace flextrack
