// Mode kinds by kinetic-energy share in the track frame (mode_kinds.hpp).

#include "flextrack/reduction/mode_kinds.hpp"

#include "reduction/section_rotation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace flextrack {

namespace {
/// lowestModesOfKinds widens its search (3 count + 6, doubled) up to this many modes.
constexpr int kMaxModesSearched = 400;
}  // namespace

const char* modeKindName(ModeKind kind) {
  switch (kind) {
    case ModeKind::Rigid: return "rigid";
    case ModeKind::ZeroEnergy: return "zero_energy";
    case ModeKind::Axial: return "axial";
    case ModeKind::Transverse: return "transverse";
    case ModeKind::Lateral: return "lateral";
    case ModeKind::Torsion: return "torsion";
  }
  return "?";
}

bool parseModeKind(const std::string& name, ModeKind& kind) {
  for (ModeKind k : {ModeKind::Axial, ModeKind::Transverse, ModeKind::Lateral, ModeKind::Torsion})
    if (name == modeKindName(k)) {
      kind = k;
      return true;
    }
  return false;
}

TrackFrame trackFrame(int dim, const Eigen::Vector3d& travel, const Eigen::Vector3d& gravity,
                      const Eigen::Vector3d& up) {
  TrackFrame f;
  f.along = travel.normalized();
  if (dim == 2) {
    f.normal = Eigen::Vector3d(-f.along.y(), f.along.x(), 0);
  } else {
    // The given up without its part along the track (the scene reader refuses an up within
    // 1e-6 of the track direction), else -g without it.
    const Eigen::Vector3d u = up - up.dot(f.along) * f.along;
    Eigen::Vector3d n = -gravity + gravity.dot(f.along) * f.along;
    if (u.norm() > 1e-6 * up.norm()) n = u;
    else if (!(n.norm() > 1e-6 * gravity.norm()) || gravity.norm() == 0) {
      const Eigen::Vector3d ref = std::abs(f.along.y()) > 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY();
      n = ref - ref.dot(f.along) * f.along;
    }
    f.normal = n.normalized();
  }
  f.lateral = f.along.cross(f.normal);
  return f;
}

ModeKind ModeShares::dominant() const {
  ModeKind k = ModeKind::Axial;
  double best = axial;
  if (transverse > best) best = transverse, k = ModeKind::Transverse;
  if (lateral > best) best = lateral, k = ModeKind::Lateral;
  if (torsion > best) best = torsion, k = ModeKind::Torsion;
  return k;
}

std::vector<ModeShares> modeShares(const FeModel& body, const Modes& m, const TrackFrame& frame) {
  const int n_modes = static_cast<int>(m.phi.cols());
  std::vector<ModeShares> out(n_modes);
  const Eigen::VectorXd diag = body.M.diagonal();
  // Per node: its DOF of each component and the mean diagonal mass of its free translations
  // and rotations. Then one mode at a time, reading a column of phi in order (the sums over
  // the nodes are formed in the same order as before, node by node).
  const int nn = body.numNodes();
  std::vector<std::array<int, 6>> dofs(nn);
  std::vector<double> mt(nn, 0.0), mr(nn, 0.0);
  for (int node = 0; node < nn; ++node) {
    int nt = 0, nr = 0;
    for (int c = 0; c < 6; ++c) {
      const int d = dofs[node][c] = body.dof(node, c);
      if (d < 0) continue;
      (c < 3 ? mt[node] : mr[node]) += diag(d);
      ++(c < 3 ? nt : nr);
    }
    if (nt > 0) mt[node] /= nt;
    if (nr > 0) mr[node] /= nr;
  }
  // A section of several nodes (a truss, a deck) twists by turning: its rotation about the
  // track, fitted to the node translations by least squares (theta = sum m_t (r x u) . along /
  // I_p), is torsion, and the translations left after it are the bending and axial ones. The
  // rotation field theta along x r is M-orthogonal (lumped) to what is left, so the shares
  // still sum to one.
  const detail::TrackSections sec = frame.along.isZero() || body.dim != 3
                                        ? detail::TrackSections{}
                                        : detail::trackSections(body, mt, frame.along);
  std::vector<double> theta(sec.count());
  auto translation = [&](const double* phi, int node) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c)
      if (const int d = dofs[node][c]; d >= 0) u(c) = phi[d];
    return u;
  };
  for (int j = 0; j < n_modes; ++j) {
    const double* phi = m.phi.col(j).data();
    ModeShares& s = out[j];
    std::fill(theta.begin(), theta.end(), 0.0);
    for (int node = 0; node < nn && sec.count() > 0; ++node)
      if (const int k = sec.section[node]; k >= 0)
        theta[k] += mt[node] * sec.arm[node].cross(translation(phi, node)).dot(frame.along);
    for (int k = 0; k < sec.count(); ++k) {
      theta[k] /= sec.polar[k];
      s.torsion += sec.polar[k] * theta[k] * theta[k];
    }
    for (int node = 0; node < nn; ++node) {
      Eigen::Vector3d u = translation(phi, node), r = Eigen::Vector3d::Zero();
      for (int c = 3; c < 6; ++c)
        if (const int d = dofs[node][c]; d >= 0) r(c - 3) = phi[d];
      if (!sec.section.empty() && sec.section[node] >= 0)
        u -= theta[sec.section[node]] * frame.along.cross(sec.arm[node]);
      s.axial += mt[node] * std::pow(u.dot(frame.along), 2);
      s.transverse += mt[node] * std::pow(u.dot(frame.normal), 2) + mr[node] * std::pow(r.dot(frame.lateral), 2);
      s.lateral += mt[node] * std::pow(u.dot(frame.lateral), 2) + mr[node] * std::pow(r.dot(frame.normal), 2);
      s.torsion += mr[node] * std::pow(r.dot(frame.along), 2);
    }
  }
  for (ModeShares& s : out) {
    const double total = s.axial + s.transverse + s.lateral + s.torsion;
    if (total > 0) {
      s.axial /= total;
      s.transverse /= total;
      s.lateral /= total;
      s.torsion /= total;
    }
  }
  return out;
}

std::vector<ModeKind> modeKinds(const FeModel& body, const Modes& m, const TrackFrame& frame) {
  return modeKinds(m, modeShares(body, m, frame));
}

std::vector<ModeKind> modeKinds(const Modes& m, const std::vector<ModeShares>& shares) {
  std::vector<ModeKind> out(shares.size());
  for (std::size_t j = 0; j < shares.size(); ++j) {
    const int i = static_cast<int>(j);
    out[j] = i < m.rigid ? ModeKind::Rigid : (i < m.firstFlexible() ? ModeKind::ZeroEnergy : shares[j].dominant());
  }
  return out;
}

Modes lowestModesOfKinds(const FeModel& body, int count, const std::vector<ModeKind>& kinds,
                         const TrackFrame& frame) {
  const int n = body.numDofs();
  const int cap = std::min(n, std::max(3 * count + 6, kMaxModesSearched));
  int computed = std::min(n, 3 * count + 6);
  Modes all;
  std::vector<int> keep;
  int found = 0;
  for (;;) {
    all = lowestModes(body, computed);
    const std::vector<ModeKind> kind = modeKinds(body, all, frame);
    keep.clear();
    found = 0;
    for (int j = 0; j < all.firstFlexible(); ++j) keep.push_back(j);
    for (int j = all.firstFlexible(); j < static_cast<int>(kind.size()) && found < count; ++j)
      if (std::find(kinds.begin(), kinds.end(), kind[j]) != kinds.end()) {
        keep.push_back(j);
        ++found;
      }
    if (found == count || computed >= cap) break;
    computed = std::min(cap, 2 * computed);  // too few of the kind among them: widen
  }
  if (found < count) {
    std::string names;
    for (ModeKind k : kinds) names += (names.empty() ? "" : " or ") + std::string(modeKindName(k));
    throw std::invalid_argument("structure.modes.kind: found " + std::to_string(found) + " " + names +
                                " mode(s) among the lowest " + std::to_string(computed) +
                                " modes of the structure, expected count = " +
                                std::to_string(count) + " (ask for fewer, or for more kinds)");
  }
  Modes out;
  out.rigid = all.rigid;
  out.zero_energy = all.zero_energy;
  out.rigid_source = all.rigid_source;
  out.lambda.resize(keep.size());
  if (all.lambda_spread.size() == all.lambda.size()) out.lambda_spread.resize(keep.size());
  if (all.lambda_roundoff.size() == all.lambda.size()) out.lambda_roundoff.resize(keep.size());
  out.phi.resize(all.phi.rows(), keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i) {
    out.lambda(i) = all.lambda(keep[i]);
    if (out.lambda_spread.size() > 0) out.lambda_spread(i) = all.lambda_spread(keep[i]);
    if (out.lambda_roundoff.size() > 0) out.lambda_roundoff(i) = all.lambda_roundoff(keep[i]);
    out.phi.col(i) = all.phi.col(keep[i]);
  }
  return out;
}

}  // namespace flextrack
