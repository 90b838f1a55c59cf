#pragma once
// Private to the validation harness's Simbody model (validation/simbody/full_order.cpp): the
// geometry of a rail (a straight chain of Beam elements) and the kinematics of a wheel on it,
// S(sigma) and its sigma-derivatives for the contact equation q_w - S(sigma) u_ab - p(sigma) = 0
// (Eq. 1), written from the element shape functions again (no library code), including the
// contact offset of a running line beside or above the beam axis.

#include <flextrack/fe/fe_model.hpp>

#include "simbody/full_order.hpp"

#include <Eigen/Core>
#include <array>
#include <vector>

namespace flextrack::validation::detail {

using Mat3x12 = Eigen::Matrix<double, 3, 12>;

struct RailGeometry {
  std::vector<int> nodes;      // chain n0 .. nE (structure nodes)
  std::vector<double> sigma;   // rail coordinate of each chain node
  std::vector<double> le;      // element lengths
  Eigen::Vector3d origin, e;
  double length = 0;
  double offset = 0;           // d_k
  double sigma_w0 = 0;         // rail coordinate of the wheel's reference position
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  // contact offset of the running line (FullOrderRail)
};

/// The rail of wheel k (rails[k] in errors), its chain checked: Beam elements of `structure`,
/// consecutive, straight; the wheel's reference position `wheel_pos` gives sigma_w0.
/// @throws std::invalid_argument naming rails[k] and what is wrong
RailGeometry buildRail(const FeModel& structure, const FullOrderRail& rail, const Eigen::Vector3d& wheel_pos, int k);

// Kinematics of one wheel at one instant.
struct WheelKin {
  bool on = false;
  std::array<int, 12> dofs{};  // structure physical DOFs [t_a, r_a, t_b, r_b], -1 = none
  Mat3x12 S, S1, S2;           // S(sigma), dS/dsigma, d2S/dsigma2 (global components)
  Eigen::Vector3d p, e;        // p(sigma), dp/dsigma
  double sdot = 0, sddot = 0;
};

/// The kinematics of a wheel at rail coordinate sigma moving at s-dot, s-ddot. Element
/// selection: a wheel exactly on a node is on the element being entered (the one ahead in the
/// direction of s-dot; s-dot = 0 counts as forward). Off [0, L]: rigid track (S = 0, on = false).
WheelKin railKinematics(const RailGeometry& rail, const Eigen::Matrix<int, Eigen::Dynamic, 6>& dof1, double sigma,
                        double s_dot, double s_ddot);

}  // namespace flextrack::validation::detail
