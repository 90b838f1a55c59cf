#pragma once
/// @file
/// The full constrained model of a ModelSpec with no modal truncation, built by direct
/// elimination with Tbar (Eq. 15), for comparisons with the reduced model (reduced_model_test,
/// rolling_wheel_test). The contact constrains the components each Wheel::constrained names;
/// a free component is an internal DOF of body 2 (q2i), as in the reduced model.

#include <Eigen/Core>
#include <random>
#include <utility>
#include <vector>

#include "flextrack/model/reduced_model.hpp"

namespace flextrack::testing {

// Full constrained model in q = [q1; q2i] by Tbar (Eq. 17), qbar = Tbar q + pbar (Eq. 15):
//   Tbar^T (Mbar qbar'' + Dbar (qbar' - s' rbar) + Kbar qbar - Fbar) = 0 with
//   qbar'  = Tbar q' + s' Tbar_s q + s' pbar_s,
//   qbar'' = Tbar q'' + 2 s' Tbar_s q' + s'' Tbar_s q + s'^2 Tbar_ss q + s'' pbar_s.
// Body-2 damping: its damping matrix D (DampingSpec::Kind::Matrix) or Rayleigh.
// Damping acts on the deformation (docs/theory.md): on body 2 on the velocity relative to the
// rigid travel s' rbar (rbar = the rigid translation of every body-2 node along the track),
// and on body 1 the alpha M1 part is projected off the rigid-body motions of a free structure,
// M1 -> M1 - M1 R (R^T M1 R)^-1 R^T M1 with R its rigid-body fields built from the geometry.
// b: the constrained wheel DOFs of body 2 (wheel-major), row: their contact coordinate
// (k * dim + c); i: the other body-2 DOFs, ascending.
struct FullModel {
  Eigen::MatrixXd Mb, Db, Kb, T, Ts, Tss;
  Eigen::VectorXd Fb, pb, pbs, pbss, rb;
  std::vector<int> b, row, i;
  int n1, n2;
};

FullModel buildFull(const ModelSpec& spec, const ContactKinematics& ck, double s, Side side);

/// Accelerations and contact forces of the reduced model in a random state (eta, eta') after
/// evaluate(model, ws, s, sd, sdd) against the full constrained model in the same physical
/// state: the worst relative differences of the accelerations and of the constrained contact
/// forces (the Lagrange multipliers), and the largest |F_c| the reduced model gives at a free
/// component (0 expected).
struct Comparison {
  double acc = 0, force = 0, free_force = 0;
};
/// Chain of the elements joining consecutive nodes along x among `nodes` (for rails).
std::vector<int> chain(const FeModel& m, const std::vector<int>& nodes);

/// The scenes of the full-model comparisons, without their modes and damping: planar, a
/// pinned-pinned beam of 6 elements with a spring vehicle on 2 wheels; spatial, a free-free box
/// truss of 3 bays with a spring vehicle on 3 wheels over two longerons (gravity any load
/// vector, Eq. 40).
ModelSpec fullModelScene(int dim);

/// Rayleigh damping on both bodies as the full-model tests use it (structure alpha 0.05,
/// beta 2e-5; vehicle alpha 0.2, beta 1e-4): every damping block of Eq. (62) non-zero.
inline void setRayleighDamping(ModelSpec& spec) {
  spec.structure_damping.kind = DampingSpec::Kind::Rayleigh;
  spec.structure_damping.alpha = 0.05;
  spec.structure_damping.beta = 2e-5;
  spec.vehicle_damping.kind = DampingSpec::Kind::Rayleigh;
  spec.vehicle_damping.alpha = 0.2;
  spec.vehicle_damping.beta = 1e-4;
}

Comparison compareWithFull(const ModelSpec& spec, const ReducedModel& model, Workspace& ws, double s, double sd,
                           double sdd, std::mt19937& rng);

}  // namespace flextrack::testing
