#pragma once
/// @file
/// Rigid bodies joined by spring-dampers between points of them, as an FE vehicle: the
/// assembly behind the rail-vehicle models (coach.hpp; docs/theory.md, "Rail vehicles").
/// A body is one node carrying its mass on its translations and its rotary inertia about each
/// axis on the rotation about it; a spring-damper acts along one direction between a point of one body and
/// a point of another. For small rotations the displacement of the point at r from the body's
/// node is u + theta x r, so the spring's extension is the linear form
///   delta = d^T q,  d = n . (u_b + theta_b x r_b) - n . (u_a + theta_a x r_a),
/// and its stiffness and damping are k d d^T and c d d^T (the spring's energy k delta^2 / 2).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack {

/// One rigid body (or a massless contact point) of a SuspensionLayout.
struct SuspensionBody {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< node position at s = 0 [m]
  std::array<bool, 6> dofs{};  ///< the components (Component) the body has
  double mass = 0;             ///< on each translation it has [kg]
  /// On the rotations it has, about the global x, y, z axes [kg m^2].
  Eigen::Vector3d rotary_inertia = Eigen::Vector3d::Zero();
};

/// A spring-damper along `direction` between the point a + ra of body a and b + rb of body b.
struct SuspensionSpring {
  int a = 0, b = 0;                               ///< body indices
  Eigen::Vector3d ra = Eigen::Vector3d::Zero();   ///< lever arm on body a [m]
  Eigen::Vector3d rb = Eigen::Vector3d::Zero();   ///< lever arm on body b [m]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitY();  ///< unit line of action
  double stiffness = 0;  ///< [N/m]
  double damping = 0;    ///< [N s/m]
};

/// Bodies and springs before assembly.
struct SuspensionLayout {
  int dim = 2;
  std::vector<SuspensionBody> bodies;
  std::vector<SuspensionSpring> springs;
  int addBody(const SuspensionBody& b) {
    bodies.push_back(b);
    return static_cast<int>(bodies.size()) - 1;
  }
};

/// The FE model of a layout: node k = body k, DOFs node-major in component order, M diagonal,
/// K = sum k d d^T, D = sum c d d^T (always present, zero without dampers). No elements.
/// @throws std::invalid_argument on a negative or non-finite mass, inertia, stiffness or
///   damping, a spring naming a body out of range or with a non-unit direction, a spring
///   whose point on a body moves along no DOF the body has (e.g. a lever arm needing a rotation
///   the body lacks), or (2D) a body with Uz, Rx or Ry.
FeModel assembleSuspension(const SuspensionLayout& layout, const std::string& name);

/// The row d of a spring (length model.numDofs()): its extension is d^T q. Exposed for tests
/// and for the static wheel loads.
Eigen::VectorXd springRow(const FeModel& model, const SuspensionSpring& spring);

}  // namespace flextrack
