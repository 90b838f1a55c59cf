#pragma once
// The rotation of a structure's cross-sections about the track axis, fitted to their node
// translations (docs/theory.md, "Mode kinds"): a truss or a deck made of several nodes per
// section twists by turning the section, a motion of its nodes' translations that no nodal
// rotation DOF carries. Internal to the library (mode_kinds.cpp): not installed.

#include <Eigen/Core>
#include <vector>

#include "flextrack/fe/fe_model.hpp"

namespace flextrack::detail {

/// The sections of a body across the track direction `along`: the nodes with translation DOFs
/// that share one coordinate X . along (to 1e-9 of the body's extent), two or more per section
/// and not all on the section's centroid. Per node: its section (-1: none) and its arm r, the
/// position relative to the section's mass centroid (weights `mt`, the node's mean diagonal
/// translational mass) without its part along the track; per section its polar inertia
/// I_p = sum m_t |r|^2.
struct TrackSections {
  std::vector<int> section;              ///< per node, or -1
  std::vector<Eigen::Vector3d> arm;      ///< per node (zero outside a section)
  std::vector<double> polar;             ///< per section: I_p [kg m^2]
  int count() const { return static_cast<int>(polar.size()); }
};

TrackSections trackSections(const FeModel& body, const std::vector<double>& mt, const Eigen::Vector3d& along);

}  // namespace flextrack::detail
