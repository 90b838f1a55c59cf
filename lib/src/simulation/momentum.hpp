#pragma once
/// @file
/// Linear and angular momentum of both bodies and the angular-momentum balance of the reduced
/// model (docs/theory.md, "Momentum"). Internal to simulate(): built once per run from the
/// invariant model, then O(m1 n_c + m2 n_c) per sample (no allocation).
///
/// Angular momentum about the origin, axis a (z in 2D; x, y, z in 3D), linearized about the
/// reference configuration of the structure and the TRAVELLING reference of the vehicle
/// (its mesh at s = 0 shifted by s e):
///   L = l_1.eta_1' + R_2b(s).(Mcc q_2b' + Mnc^T eta_2') + s' h.(Mcc q_2b + Mnc^T eta_2),
/// l_1 = phi_1^T M_1 R_1 (R_1 the rigid rotation field a x X of body 1, its nodal rotations a),
/// R_2b(s) = a x (X_w + s e) at the wheel DOFs, h = e x a at the wheel DOFs. The last term is
/// the moment of the travel momentum m s' e about the displaced vehicle (u x m s' e): it is first
/// order in u because s' is not small. The vehicle's rotation field is the one its wheels impose
/// through the constraint modes phi~_2 (the vehicle's own when it is rotation invariant).
/// Its rate, from the equations of motion of the reduced model:
///   dL/dt = l_1.(f_1 - D_1 eta_1' - Lambda_1 eta_1)                   structure: loads, damping, elastic/supports
///         + R_2b(s).(f_2c - D_2 q_2' - K_cc q_2b)                    vehicle: loads, damping, elastic
///         + (B(s) l_1 - R_2b(s)).F_c                                 contact forces (F_c: of body 2 on body 1)
///         + s'' h.(Mcc q_2b + Mnc^T eta_2)                           drive (see below)
/// The contact term vanishes for a wheel on the structure when the rigid modes are kept
/// (G(s) R_1 = a x X_sigma = R_2b(s): the rail point and the wheel coincide); on the rigid
/// approach or exit track B = 0 and it is the torque of the track on the vehicle. The drive
/// term is the moment about the displaced vehicle of the along-track traction that accelerates
/// it: the linearized equations apply that force at the undisplaced rail point, so the model's
/// angular momentum changes by s'' m (u_cm x e).a; it is zero at constant speed.
/// Free-free, undamped, no loads, constant speed, wheels on the structure: every term is zero
/// and L is conserved.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "flextrack/model/reduced_model.hpp"
#include "flextrack/algorithm/recover.hpp"

namespace flextrack::detail {

class MomentumBalance {
 public:
  explicit MomentumBalance(const ReducedModel& model);

  /// Column names: "P_x [N s]", ... (dim of them) and "L_z [N m s]" (2D) or L_x, L_y, L_z (3D).
  std::vector<std::string> linearNames() const;
  std::vector<std::string> angularNames() const;
  int numLinear() const { return static_cast<int>(lin_.size()); }
  int numAngular() const { return static_cast<int>(ang_.size()); }

  /// Total linear momentum r_c^T (M1 q1' + M2 q2'), r_c the unit rigid translation along axis c.
  /// `rec` recovered at the state (eta, eta_dot).
  void linear(const Recovered& rec, const Eigen::VectorXd& eta_dot, Eigen::Ref<Eigen::VectorXd> P) const;
  /// Angular momentum about the origin (see the file comment). ws evaluated at the state's s.
  void angular(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta, const Eigen::VectorXd& eta_dot,
               Eigen::Ref<Eigen::VectorXd> L) const;
  /// dL/dt from the forces of the model at time t (see the file comment); with `gross`, also
  /// the sum of the magnitudes of its terms per axis (the scale of the momentum balance).
  void torque(const Workspace& ws, const Recovered& rec, const Eigen::VectorXd& eta, const Eigen::VectorXd& eta_dot,
              double t, Eigen::Ref<Eigen::VectorXd> tau, Eigen::VectorXd* gross = nullptr) const;

 private:
  struct LinearRows {
    Eigen::VectorXd r1, rc, rn;  // on eta_1', on q_2b', on eta_2'
  };
  struct AngularRows {
    Eigen::VectorXd l1, lam_l1, d1_l1;  // m1: l_1, Lambda_1 l_1, D_1^T l_1
    Eigen::VectorXd r0, h;              // n_c: R_2b(0), e x a at the wheel DOFs
    Eigen::VectorXd Mr0, Mh, Kr0, Kh, Dr0, Dh;  // n_c: Mcc, Kcc, Dcc times r0 and h
    Eigen::VectorXd Nr0, Nh, Er0, Eh;           // m_2: Mnc and Dnc times r0 and h
    double g1 = 0, gr0 = 0, gh = 0;             // gravity: l_1.f_1, r0.f_2c, h.f_2c
    Eigen::VectorXd load1, loadr0, loadh;       // per nodal load: the same with its projection
  };
  const ReducedModel& model_;
  std::vector<LinearRows> lin_;
  std::vector<AngularRows> ang_;
  std::vector<int> axis_;           // axis index of each angular component
  mutable Eigen::VectorXd Bl_, rs_;  // scratch: B(s) l_1, R_2b(s)  (n_c)
};

}  // namespace flextrack::detail
