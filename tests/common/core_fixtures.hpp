#pragma once
/// @file
/// Fixtures for the core tests: small flexible vehicles and dense helpers.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "flextrack/track/contact.hpp"
#include "flextrack/fe/fe_model.hpp"

namespace flextrack::testing {

/// The spatial beam section of the fine-mesh tests (a 100 m pinned beam in tens of thousands of
/// elements): E 2.1e11, A 0.05, Iy = Iz = 0.004, J 0.008, G 8e10, 800 kg/m.
inline BeamSection fineBeamSection() {
  BeamSection s;
  s.E = 2.1e11;
  s.A = 0.05;
  s.Iz = s.Iy = 0.004;
  s.J = 0.008;
  s.G = 8e10;
  s.rho = 800 / s.A;
  return s;
}

/// A vehicle of `wheels` contact nodes (translations only) and one body node at `body`,
/// joined to each wheel by an axial spring of stiffness k [N/m] (a bar), with lumped masses
/// wheel_mass [kg] at each wheel and body_mass at the body node. Nodes 0..wheels-1 are the
/// wheels; node `wheels` is the body. With the wheels held the body node is restrained iff
/// the springs span the space (not all collinear): K_2ii is then non-singular.
FeModel springVehicle(int dim, const Eigen::MatrixX3d& wheel_positions, const Eigen::Vector3d& body,
                      double k, double wheel_mass, double body_mass);

/// Dense G (rows: wheel translations, columns: body-1 DOFs) and its s-derivatives at s, from
/// the stencils of `ck`.
void denseG(const ContactKinematics& ck, int n1, double s, Side side, Eigen::MatrixXd& G, Eigen::MatrixXd& G_s,
            Eigen::MatrixXd& G_ss);

/// Dense G, G_s, G_ss of wheels on rails with a contact offset (Rail::offset), built without the
/// library's offset code (docs/theory.md, "Contact offset"): the axis interpolation of a
/// ContactKinematics whose rails have no offset (the wheel nodes moved back onto the axes), plus
/// theta x c with the section's rotation theta = (linear twist about e) + e x (transverse slope,
/// from the axis G_s); G_s and G_ss by exact five-point differentiation of that cubic in s, at
/// steps of h into the element being entered (the samples must stay in one element: checked,
/// throws).
void denseGOffsetReference(const FeModel& structure, const FeModel& vehicle, const std::vector<Rail>& rails,
                           const std::vector<Wheel>& wheels, double s, Side side, Eigen::MatrixXd& G,
                           Eigen::MatrixXd& G_s, Eigen::MatrixXd& G_ss, double h = 0.01);

}  // namespace flextrack::testing
