#pragma once
/// @file
/// Fixtures for the core tests: small flexible vehicles and dense helpers.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "flextrack/contact.hpp"
#include "flextrack/fe_model.hpp"

namespace flextrack::testing {

/// A vehicle of `wheels` contact nodes (translations only) and one body node at `body`,
/// joined to each wheel by an axial spring of stiffness k [N/m] (a bar), with lumped masses
/// wheel_mass [kg] at each wheel and body_mass at the body node. Nodes 0..wheels-1 are the
/// wheels; node `wheels` is the body. With the wheels held the body node is restrained iff
/// the springs span the space (not all collinear): K_2ii is then non-singular.
FeModel springVehicle(int dim, const Eigen::MatrixX3d& wheel_positions, const Eigen::Vector3d& body,
                      double k, double wheel_mass, double body_mass);

/// Dense G (rows: wheel translations, columns: body-1 DOFs) and its s-derivatives at s, from
/// the stencils of `ck`.
void denseG(const ContactKinematics& ck, int n1, double s, int side, Eigen::MatrixXd& G, Eigen::MatrixXd& G_s,
            Eigen::MatrixXd& G_ss);

}  // namespace flextrack::testing
