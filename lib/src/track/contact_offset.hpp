#pragma once
// Private to the library: the contact offset of a rail (docs/theory.md
// "Contact offset"): the checks of Rail::offset and the cross-product matrix that both
// contact.cpp and contact_offset.cpp use. Not installed.

#include <Eigen/Core>

namespace flextrack::detail {

/// [v]x: the matrix of the cross product, [v]x w = v x w.
Eigen::Matrix3d crossMatrix(const Eigen::Vector3d& v);

/// Checks rails[rail].offset against the rail direction e, the dimension and the rail nodes'
/// DOF map rows (one row of 6 per node). @throws std::invalid_argument naming
/// "rails[R].offset", the value and what was expected: a non-finite component, a component
/// along the rail, a component out of the plane of a planar model, or an offset on a rail none
/// of whose nodes has a free rotational DOF (the offset acts through the rail's rotations).
void checkOffset(int rail, const Eigen::Vector3d& offset, const Eigen::Vector3d& e, int dim,
                 const Eigen::Matrix<int, Eigen::Dynamic, 6>& dofs);

}  // namespace flextrack::detail
