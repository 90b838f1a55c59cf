#pragma once
// Private to the library: the frame vehicle's payload inertia tensor and the elastic joint at
// its arm's root (frame_payload.cpp, used by frame_vehicle.cpp). Not installed.

#include <Eigen/Core>

#include "flextrack/fe/fe_model.hpp"
#include "flextrack/scene/frame_vehicle.hpp"

namespace flextrack::detail {

/// Checks an inertia tensor about a body's centre: finite, symmetric (to 1e-12 of its
/// largest entry), principal values >= 0 and I_max <= I_mid + I_min (to the same relative
/// round-off). @throws std::invalid_argument naming the failed condition and its values.
void checkInertiaTensor(const Eigen::Matrix3d& J);

/// Adds the rotary inertia tensor J (global axes) to the rotational DOFs of `node`: the kinetic
/// energy 1/2 theta'^T J theta' of a rigid body's small rotation vector. Rotational DOFs the node
/// lacks receive nothing.
void addRotaryInertia(FeModel& model, int node, const Eigen::Matrix3d& J);

/// Joins nodes a and b (at the same place) by the springs of `joint`: the potential energy
/// 1/2 k_t |u_b - u_a|^2 + 1/2 sum_c k_r,c (theta_b,c - theta_a,c)^2. Rigid-body motions of the
/// pair stretch nothing, so they stay strain free.
void addJointSprings(FeModel& model, int a, int b, const FrameJoint& joint);

}  // namespace flextrack::detail
