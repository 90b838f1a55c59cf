#pragma once
/// @file
/// Static response at rail-point probes, for the dynamic amplification factor (DAF) and the
/// adequacy check of the modal truncation (docs/theory.md, "Static response, DAF and the
/// adequacy of the kept modes"). Post-processing only: nothing here is used per step.
///
/// Influence line by Maxwell-Betti reciprocity (K symmetric): the static displacement at a
/// probe P due to a force F d at the rail point sigma is
///   w_P(sigma) = e_P^T K^-1 N(sigma)^T d F = F d^T N(sigma) u_P,   u_P = K^-1 e_P,
/// where e_P = N_P^T (row `component` of the probe's Hermite stencil) is the load vector of a
/// unit force at the probe and N(sigma) the same stencil at sigma. ONE sparse Cholesky
/// (sparse_cholesky.hpp: CHOLMOD supernodal or Eigen's SimplicialLLT) of the full
/// FE stiffness and ONE solve per probe give w_P for every position of every wheel, with the
/// shape functions of the contact (no other discretisation). The same with the kept modes,
///   u_P,red = phi Lambda^-1 phi^T e_P (flexible modes), gives the reduced model's static
/// deflection; it needs phi only at the rail DOFs (e_P and N(sigma) live there), so it works
/// on a model whose phi_1 was pruned to its rows (ModelSpec::prune_phi1).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "flextrack/algorithm/probe.hpp"
#include "flextrack/model/reduced_model.hpp"
#include "flextrack/linalg/sparse_cholesky.hpp"

namespace flextrack {

/// Static deflections at one rail-point probe [m], along the probe's component.
struct ProbeStatics {
  bool available = false;
  std::string reason;               ///< why not, when !available
  bool self_weight_applied = false; ///< gravity acts on the structure (loads.gravity_on_structure)
  double self_weight = 0;           ///< under the structure's self weight (0 if not applied)
  /// The static influence-line envelope: the vehicle's static deflection (its wheel weights
  /// along gravity, wheels off the structure carry nothing to it) of largest magnitude over
  /// every vehicle position s, with its sign, and the s where it occurs.
  double envelope = 0;
  double envelope_s = 0;
  /// The reduced model's (kept modes') static deflection with the vehicle at envelope_s.
  double reduced = 0;
  /// The kept modes' self-weight sag e_P^T phi Lambda^-1 phi^T F_self (0 if not applied): the
  /// state a static start begins in (the vehicle off the structure) and the one a start at rest
  /// vibrates about, so the baseline of the DAF.
  double self_weight_kept = 0;
  /// |reduced - envelope| / |envelope|: the share of the static response the kept modes miss.
  double reducedError() const;
  /// |self_weight_kept - self_weight| / |envelope|: how far the kept modes' self-weight sag is
  /// from the full FE one, in units of the vehicle's static envelope (the DAF's denominator).
  double selfWeightTruncation() const;
};

/// The structure's part of StaticResponse: the sparse Cholesky of the full FE stiffness and the
/// self-weight deflection, made on first use (a run without rail-point probes never factorises)
/// and then shared: the cases of a sweep on one model use one (ModelCache). Thread safe: the
/// factorisation is made once, solves are serialised (the CHOLMOD workspace is per factor).
class StaticStiffness {
 public:
  /// `model` must outlive this object.
  explicit StaticStiffness(const ReducedModel& model);
  ~StaticStiffness();
  StaticStiffness(const StaticStiffness&) = delete;
  StaticStiffness& operator=(const StaticStiffness&) = delete;
  /// Why there is no static solution, "" when there is: a free structure, modal
  /// input, or a stiffness that would not factorise. Factorizes on the first call.
  const std::string& reason() const;
  /// K^-1 b in place. @pre reason() is empty.
  void solveInPlace(Eigen::VectorXd& b) const;
  /// K^-1 F_self, empty if the self weight is not applied. @pre reason() is empty.
  const Eigen::VectorXd& selfWeight() const;
  /// Factorizations made (0 or 1), for tests of the sharing.
  int factorizations() const;

 private:
  friend class StaticResponse;  // keeps its probes' results with the factorization
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Static deflections at the rail-point probes of one vehicle: probe() costs one solve with the
/// structure's StaticStiffness.
class StaticResponse {
 public:
  /// @param wheel_weights the static weight of each wheel [N] (along the gravity direction),
  ///   Scene::wheel_weights; empty: the vehicle's wheel loads are unknown (no envelope).
  /// @param stiffness the model's StaticStiffness when one is shared, else nullptr (own one).
  StaticResponse(const ReducedModel& model, std::vector<double> wheel_weights,
                 std::shared_ptr<const StaticStiffness> stiffness = nullptr);
  ~StaticResponse();
  StaticResponse(const StaticResponse&) = delete;
  StaticResponse& operator=(const StaticResponse&) = delete;

  /// Static deflections at a probe (available only for a rail-point probe of a supported
  /// structure under gravity, with the wheel weights known). Computed once per probe point
  /// and wheel weights for the model of the StaticStiffness (shared by a sweep's cases).
  ProbeStatics probe(const Probe& p) const;

  /// The vehicle's static deflection at the probe with the vehicle at s, from an influence
  /// vector u (u_P of the file comment). Exposed for tests.
  double vehicleAt(const Eigen::VectorXd& u, double s) const;

 private:
  ProbeStatics compute(const Probe& p) const;  // probe() without the shared results
  const ReducedModel& model_;
  std::vector<double> weights_;
  std::string reason_;  ///< non-empty: no probe is available (the vehicle's part), and why
  std::shared_ptr<const StaticStiffness> stiffness_;
};

/// DAF of a probe column of a run: max over the rows of |w(t) - w_self,kept| / |envelope|, the
/// dynamic response over the crossing, measured from the kept modes' own self-weight sag (the
/// state the run starts in), against the largest static response over all vehicle positions
/// (0 if `st` is not available). From the column's extremes `w_max` and `w_min` (a
/// ColumnEnvelope's max and min): |w - w_self,kept| is largest at the largest or the smallest w
/// (rounded subtraction is monotone), so this is the maximum over the rows to the bit.
double dynamicAmplification(double w_max, double w_min, const ProbeStatics& st);

}  // namespace flextrack
