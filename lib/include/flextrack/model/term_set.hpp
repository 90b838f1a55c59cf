#pragma once
/// @file
/// The terms of Eq. (62) a model can have and a run computes (docs/theory.md).

#include <string>
#include <vector>

namespace flextrack {

/// Which terms of Eq. (62) a run needs: a term whose factor vanishes for the scene is not
/// computed (paper: "one can simply bypass that part of the computation").
struct TermSet {
  bool motion_damping = false;   ///< 2 s' D_alpha        (s' != 0)
  bool k_beta = false;           ///< s'' K_beta          (s'' != 0)
  bool k_gamma = false;          ///< s'^2 K_gamma        (s' != 0)
  bool k_alpha = false;          ///< s' K_alpha          (body-2 damping coupling contact DOFs, s' != 0)
  /// The body-2 damping blocks on the contact coordinates in D0 (B^T Dcc B, Dnc B): present
  /// whenever Dcc or Dnc is non-zero, whatever the motion (a parked vehicle is damped too).
  bool vehicle_contact_damping = false;
  bool structure_damping = false;///< phi_1^T D_1 phi_1
  bool vehicle_damping = false;  ///< D_2 blocks (Eq. 28 form or general)
  bool vehicle_modes = false;    ///< eta_2 block present (m2 > 0)
  bool k0_tilde = false;         ///< K~0 p       (body 2 not translation invariant on its rails)
  /// s' K~_alpha r_s: only the rail profile's part of p_s. Body-2 damping acts on the velocity
  /// relative to the rigid travel (q2b' - s' e), so the travel itself is not damped and the
  /// straight part of K~_alpha p_s cancels (docs/theory.md, "Damping acts on the
  /// deformation"); the profile's slope r_s is a real motion of the wheels and is damped.
  /// Needs a track irregularity and body-2 damping on the contact DOFs.
  bool k_alpha_tilde = false;
  bool k_beta_tilde = false;     ///< s'' K~_beta p_s  (drive reaction while accelerating; with a profile, r_s too)
  bool k_gamma_tilde = false;    ///< s'^2 K~_gamma p_ss (p_ss = r_ss: only with a track irregularity)
  bool time_loads = false;       ///< time-varying nodal loads
  /// A track irregularity: p(s) = s e + r(s), the profile evaluated at the wheels per step.
  bool irregularity = false;
  bool k0_tilde_r = false;       ///< K~0 r = B^T Kcc r (a vehicle strained by the profile's differences between wheels)
  /// A contact offset on some rail (Rail::offset): G, G_s, G_ss gain theta x offset (set by the
  /// model; the terms of Eq. 62 are the same, with the offset inside B, B_s, B_ss).
  bool contact_offset = false;
  /// s'' K_rot: the traction's work on the second-order turn of the vehicle's position about a
  /// free structure (free_rotation.hpp); only when the kept modes span every rigid-body motion.
  bool free_rotation = false;
  /// B^T Kcc B and Kcc q_2b on the structure's rigid modes. false when the vehicle's stiffness
  /// annihilates every rigid field at the wheels (a free vehicle on a free structure whose kept
  /// modes span its rigid motions, no track irregularity: B phi_r is such a field,
  /// G(s) R_1 = a x X_sigma): then the
  /// rigid modes' rows and columns of B^T Kcc B and their part of q_2b in Kcc q_2b are dropped.
  /// They are zero in exact arithmetic; computed, they are eps |Kcc| times the rigid motion,
  /// which on a free structure grows with the run (docs/theory.md, "A stiff vehicle on a free
  /// structure: the round-off of its rigid motion").
  bool k0_rigid = true;
  /// Names of the terms in use, e.g. {"M0", "D0", "2s'D_alpha", "s'^2K_gamma"}.
  std::vector<std::string> names() const;
};

}  // namespace flextrack
