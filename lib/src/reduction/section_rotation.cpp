// Cross-sections of a body across the track (section_rotation.hpp).

#include "reduction/section_rotation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace flextrack::detail {

TrackSections trackSections(const FeModel& body, const std::vector<double>& mt, const Eigen::Vector3d& along) {
  const int nn = body.numNodes();
  TrackSections out;
  out.section.assign(nn, -1);
  out.arm.assign(nn, Eigen::Vector3d::Zero());
  if (nn == 0) return out;
  // One coordinate to 1e-9 of the extent: node coordinates of one section generated or read
  // from a mesh agree to round-off (1e-16 relative) or to the digits written (1e-9 and better in
  // the FE formats read); distinct sections are a fraction of the extent apart.
  const Eigen::Vector3d lo = body.nodes.colwise().minCoeff().transpose(), hi = body.nodes.colwise().maxCoeff().transpose();
  const double tol = 1e-9 * std::max((hi - lo).norm(), 1e-300);
  std::map<long long, std::vector<int>> groups;
  for (int node = 0; node < nn; ++node)
    if (mt[node] > 0) groups[std::llround(body.nodes.row(node).dot(along) / tol)].push_back(node);
  for (const auto& [key, nodes] : groups) {
    if (nodes.size() < 2) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double m = 0;
    for (int node : nodes) {
      c += mt[node] * body.nodes.row(node).transpose();
      m += mt[node];
    }
    c /= m;
    double ip = 0;
    for (int node : nodes) {
      Eigen::Vector3d r = body.nodes.row(node).transpose() - c;
      r -= r.dot(along) * along;
      ip += mt[node] * r.squaredNorm();
    }
    // Nodes all on the centroid (a section of coincident nodes) turn nothing.
    if (!(ip > 1e-18 * m * std::pow((hi - lo).norm(), 2))) continue;
    const int id = out.count();
    out.polar.push_back(ip);
    for (int node : nodes) {
      Eigen::Vector3d r = body.nodes.row(node).transpose() - c;
      out.arm[node] = r - r.dot(along) * along;
      out.section[node] = id;
    }
  }
  return out;
}

}  // namespace flextrack::detail
