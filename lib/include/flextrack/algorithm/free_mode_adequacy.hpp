#pragma once
/// @file
/// Adequacy of the kept modes of a free structure under the vehicle's drive (docs/theory.md,
/// "Kept modes of a free structure: inertia relief"). Report time only: nothing here is used per
/// step.
///
/// The traction that accelerates the vehicle along the rail reacts on the structure at the
/// wheels, f (the vehicle's inertial load at the contact). A free structure takes it with the
/// inertia of its rigid-body motion (inertia relief): the self-equilibrated load P f, with
/// P = I - M R (R^T M R)^-1 R^T over the rigid fields R, and the elastic static response
///   u_e = P^T K^+ P f,   P^T = I - R (R^T M R)^-1 R^T M  (R^T M u_e = 0),
/// K^+ any generalised inverse of K (here: K with a statically determinate set of r DOFs held,
/// which takes no reaction from a self-equilibrated load). Its work f^T u_e, the generalised
/// deflection under the load, is the sum over ALL flexible modes of (phi_j^T f)^2 / lambda_j;
/// the kept ones give their part of that sum, and `missed` is the share of the rest.

#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/probe.hpp"

namespace flextrack {

/// The elastic static deflection under the traction at one displacement probe on the structure
/// (a structure DOF or a rail point), at the position where it is largest.
struct ProbeTractionStatics {
  int probe = -1;            ///< index into the probes given
  double full = 0;           ///< e_P^T u_e for a unit total traction [m/N] (or [rad/N])
  double kept = 0;           ///< the kept flexible modes' part, e_P^T phi Lambda^-1 phi^T f
  double s = 0;              ///< the position [m]
  /// |kept - full| / |full|: the share of the probe's elastic static deflection the kept modes
  /// miss, as the supported check (ProbeStatics::reducedError).
  double missed() const;
};

/// The inertia-relief check at the vehicle positions asked for.
struct FreeModeAdequacy {
  bool available = false;
  std::string reason;        ///< why not, when !available
  /// Worst position: the largest 1 - work_kept / work_full over the positions with a wheel on
  /// the structure, and that position s [m].
  double missed = 0;
  double s = 0;
  double work_full = 0;      ///< f^T u_e at s, for a unit total traction [m/N]
  double work_kept = 0;      ///< the kept flexible modes' part of it [m/N]
  int positions = 0;         ///< positions with a wheel on the structure
  /// The probes given that are displacements of the structure (absolute or relative_to rigid:
  /// the elastic part is the same), with a non-zero deflection under the traction somewhere.
  std::vector<ProbeTractionStatics> probes;
};

/// The unit traction load of the vehicle at position s on the structure's DOFs: a total force
/// of 1 N along the travel direction e, shared equally by the wheels on the structure whose
/// contact is constrained along e, each applied through its wheel stencil (Eq. (63); a rail
/// offset's lever included). Zero when no such wheel is on the structure.
Eigen::VectorXd unitTractionLoad(const ReducedModel& model, double s);

/// The check at `positions` (vehicle positions s [m]). Available for a structure with rigid-body
/// modes, given by its FE matrices (not modal input).
/// `probes`: the run's probes (only structure displacement probes are checked).
FreeModeAdequacy freeModeAdequacy(const ReducedModel& model, const std::vector<double>& positions,
                                  const std::vector<Probe>& probes = {});

}  // namespace flextrack
