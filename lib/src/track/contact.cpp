#include "flextrack/track/contact.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "track/contact_offset.hpp"

namespace flextrack {
namespace {

std::string railName(int r) { return "rails[" + std::to_string(r) + "]"; }

// Rail r's scalar fields and element list: finite approach and exit lengths, beam elements of
// the structure.
void checkRail(const FeModel& structure, const Rail& rail, int r) {
  const int n_el = static_cast<int>(structure.elements.size());
  if (rail.elements.empty())
    throw std::invalid_argument(railName(r) + ".elements: found none, expected a chain of beam elements");
  if (!(rail.approach_length >= 0) || !std::isfinite(rail.approach_length))
    throw std::invalid_argument(railName(r) + ".approach: found " + std::to_string(rail.approach_length) +
                                ", expected a finite length >= 0");
  if (!(rail.exit_length >= 0) || !std::isfinite(rail.exit_length))
    throw std::invalid_argument(railName(r) + ".exit: found " + std::to_string(rail.exit_length) +
                                ", expected a finite length >= 0");
  for (int j = 0; j < static_cast<int>(rail.elements.size()); ++j) {
    const int e = rail.elements[j];
    if (e < 0 || e >= n_el)
      throw std::invalid_argument(railName(r) + ".elements[" + std::to_string(j) + "]: found " +
                                  std::to_string(e) + ", expected an element index in [0, " +
                                  std::to_string(n_el) + ")");
    if (structure.elements[e].kind != ElementKind::Beam)
      throw std::invalid_argument(railName(r) + ".elements[" + std::to_string(j) + "]: element " +
                                  std::to_string(e) +
                                  " is an axial-only bar, expected a beam element (a bar has no "
                                  "rotations, so G_s and G_ss are not usable on it)");
  }
}

// Rail r's node chain in travel order (its elements connected end to end).
std::vector<int> railNodeChain(const FeModel& structure, const Rail& rail, int r) {
  const Element& first = structure.elements[rail.elements[0]];
  if (rail.elements.size() == 1) return {first.a, first.b};
  const Element& second = structure.elements[rail.elements[1]];
  const int shared = (first.b == second.a || first.b == second.b) ? first.b
                     : (first.a == second.a || first.a == second.b) ? first.a
                                                                    : -1;
  if (shared < 0)
    throw std::invalid_argument(railName(r) + ".elements[1]: element " + std::to_string(rail.elements[1]) +
                                " shares no node with element " + std::to_string(rail.elements[0]) +
                                ", expected consecutive connected elements");
  std::vector<int> nodes = {shared == first.b ? first.a : first.b, shared};
  for (size_t j = 1; j < rail.elements.size(); ++j) {
    const Element& el = structure.elements[rail.elements[j]];
    const int last = nodes.back();
    if (el.a == last) {
      nodes.push_back(el.b);
    } else if (el.b == last) {
      nodes.push_back(el.a);
    } else {
      throw std::invalid_argument(railName(r) + ".elements[" + std::to_string(j) + "]: element " +
                                  std::to_string(rail.elements[j]) + " does not start at node " +
                                  std::to_string(last) +
                                  " where the previous element ends, expected connected elements in order");
    }
  }
  return nodes;
}

// Stations of rail r's nodes along its unit direction e from x0, checked collinear and increasing.
std::vector<double> railStations(const FeModel& structure, const std::vector<int>& nodes, int r,
                                 const Eigen::Vector3d& x0, const Eigen::Vector3d& e, double length) {
  std::vector<double> st;
  for (size_t j = 0; j < nodes.size(); ++j) {
    const Eigen::Vector3d x = structure.nodes.row(nodes[j]).transpose();
    const double sig = (x - x0).dot(e);
    const double off = (x - x0 - sig * e).norm();
    // Collinearity to 1e-9 of the rail length: a straight (rectilinear) track, paper Sec. IV-A.
    if (off > 1e-9 * length)
      throw std::invalid_argument(railName(r) + ": node " + std::to_string(nodes[j]) + " is " +
                                  std::to_string(off) +
                                  " m off the rail line, expected a straight rail (curved track is not supported)");
    if (j > 0 && !(sig > st.back()))
      throw std::invalid_argument(railName(r) + ".elements[" + std::to_string(j - 1) +
                                  "]: the rail turns back at node " + std::to_string(nodes[j]) +
                                  ", expected elements in order along the rail");
    st.push_back(sig);
  }
  return st;
}

}  // namespace

ContactKinematics::ContactKinematics(const FeModel& structure, const FeModel& vehicle,
                                     std::vector<Rail> rails, std::vector<Wheel> wheels)
    : dim_(structure.dim), rails_(std::move(rails)), wheels_(std::move(wheels)) {
  if (vehicle.dim != structure.dim) {
    throw std::invalid_argument("vehicle.dim: found " + std::to_string(vehicle.dim) +
                                ", expected the structure's dim " + std::to_string(structure.dim));
  }
  if (rails_.empty()) throw std::invalid_argument("rails: found none, expected at least one rail");
  if (wheels_.empty()) throw std::invalid_argument("vehicle.wheels: found none, expected at least one");
  for (int r = 0; r < static_cast<int>(rails_.size()); ++r) {
    const Rail& rail = rails_[r];
    checkRail(structure, rail, r);
    std::vector<int> nodes = railNodeChain(structure, rail, r);
    const Eigen::Vector3d x0 = structure.nodes.row(nodes.front()).transpose();
    const Eigen::Vector3d x1 = structure.nodes.row(nodes.back()).transpose();
    const double length = (x1 - x0).norm();
    if (!(length > 0)) throw std::invalid_argument(railName(r) + ": has zero length");
    const Eigen::Vector3d e = (x1 - x0) / length;
    std::vector<double> st = railStations(structure, nodes, r, x0, e, length);
    if (r == 0) {
      direction_ = e;
    } else if (e.dot(direction_) < 1 - 1e-12) {
      throw std::invalid_argument(railName(r) + ": not parallel to rails[0], expected all rails along one "
                                  "direction (the vehicle translates rigidly along the track)");
    }
    Eigen::Matrix<int, Eigen::Dynamic, 6> dofs(nodes.size(), 6);
    for (size_t j = 0; j < nodes.size(); ++j) dofs.row(j) = structure.dof.row(nodes[j]);
    detail::checkOffset(r, rail.offset, e, dim_, dofs);
    rail_nodes_.push_back(std::move(nodes));
    stations_.push_back(std::move(st));
    origin_.push_back(x0);
    rail_dof_.push_back(std::move(dofs));
  }
  cross_e_ = detail::crossMatrix(direction_);
  for (const Rail& rail : rails_) {
    has_offset_.push_back(rail.offset.isZero(0.0) ? 0 : 1);
    offset_cross_.push_back(-detail::crossMatrix(rail.offset));
  }
  for (int k = 0; k < numWheels(); ++k) {
    if (!wheels_[k].allConstrained(dim_)) all_constrained_ = false;
    const Wheel& w = wheels_[k];
    const std::string name = "vehicle.wheels[" + std::to_string(k) + "]";
    if (w.node < 0 || w.node >= vehicle.numNodes())
      throw std::invalid_argument(name + ".node: found " + std::to_string(w.node) + ", expected a vehicle node in [0, " +
                                  std::to_string(vehicle.numNodes()) + ")");
    if (w.rail < 0 || w.rail >= static_cast<int>(rails_.size()))
      throw std::invalid_argument(name + ".rail: found " + std::to_string(w.rail) + ", expected a rail in [0, " +
                                  std::to_string(rails_.size()) + ")");
    const Eigen::Vector3d X = vehicle.nodes.row(w.node).transpose();
    const Eigen::Vector3d rel = X - origin_[w.rail] - rails_[w.rail].offset;  // from the running line
    const double sig = rel.dot(direction_);
    const double off = (rel - sig * direction_).norm();
    const double L = stations_[w.rail].back();
    if (off > 1e-9 * std::max(1.0, L)) {
      std::ostringstream os;
      os << name << ": node " << w.node << " is " << off << " m off the line of rail " << w.rail
         << ", expected the contact node on the rail line"
         << (has_offset_[w.rail] ? " (the beam axis moved by the rail's offset)" : "");
      throw std::invalid_argument(os.str());
    }
    offset_.push_back(sig);
  }
  checkConstraints();
}

// Per-wheel constrained components (Wheel::constrained; docs/theory.md, "Wheels that roll").
void ContactKinematics::checkConstraints() const {
  const char* axis = "xyz";
  auto vec = [&](const Eigen::Vector3d& v) {
    std::ostringstream os;
    os << "(" << v(0) << ", " << v(1);
    if (dim_ == 3) os << ", " << v(2);
    os << ")";
    return os.str();
  };
  // A direction component counts as zero (or one) to 1e-12: the rails' direction is a unit
  // vector computed from node coordinates, exact for a track along an axis and off by
  // round-off (~1e-16) otherwise; any real obliquity is far larger.
  const double tol = 1e-12;
  bool driven = false;
  for (int k = 0; k < numWheels(); ++k) {
    const Wheel& w = wheels_[k];
    const std::string name = "vehicle.wheels[" + std::to_string(k) + "].constrain";
    bool any = false, along = true;
    for (int c = 0; c < dim_; ++c) {
      if (w.constrained[c]) {
        any = true;
        continue;
      }
      const double ec = std::abs(direction_(c));
      if (ec > tol) along = false;
      if (ec > tol && std::abs(ec - 1) > tol)
        throw std::invalid_argument(name + ": the " + std::string(1, axis[c]) +
                                    " translation is left free, but the travel direction " + vec(direction_) +
                                    " is neither along nor across that axis; expected free components along or "
                                    "perpendicular to the track (constrain the " + std::string(1, axis[c]) +
                                    " translation, or align the track with an axis)");
    }
    if (!any)
      throw std::invalid_argument(name + ": found no constrained component, expected at least one (a wheel that "
                                  "constrains nothing is not in contact)");
    driven = driven || along;
  }
  if (!driven)
    throw std::invalid_argument(
        "vehicle.wheels[*].constrain: no wheel is constrained along the track (travel direction " + vec(direction_) +
        "), expected at least one (the driven wheel): the motion s(t) is prescribed through it");
}

TrackZone ContactKinematics::zone(int wheel, double s) const {
  const int r = wheels_[wheel].rail;
  const double sig = sigma(wheel, s);
  const double L = stations_[r].back();
  const double tol = 1e-12 * L;
  if (sig < -rails_[r].approach_length - tol) return TrackZone::Beyond;
  if (sig > L + rails_[r].exit_length + tol) return TrackZone::Beyond;
  if (sig < -tol) return TrackZone::Approach;
  if (sig > L + tol) return TrackZone::Exit;
  return TrackZone::Structure;
}

void ContactKinematics::stencil(int wheel, double s, Side side, WheelStencil& out) const {
  const int r = wheels_[wheel].rail;
  if (zone(wheel, s) == TrackZone::Beyond) {
    std::ostringstream os;
    os << "wheel " << wheel << " at s = " << s << " m (rail coordinate " << sigma(wheel, s) << " m) is beyond all track of rail "
       << r << " (approach from " << -rails_[r].approach_length << " m to exit at "
       << stations_[r].back() + rails_[r].exit_length << " m)";
    throw std::out_of_range(os.str());
  }
  fill(r, sigma(wheel, s), side, out);
}

void ContactKinematics::railPointStencil(int rail, double sig, Side side, WheelStencil& out) const {
  // A point of the rail is on the structure over [0, L], both ends included: at an end the one
  // element there is taken whatever `side` asks (fill() would give the rigid track beyond it).
  const double L = stations_[rail].back(), tol = 1e-12 * L;
  if (sig >= L - tol) side = Side::kBehind;
  else if (sig <= tol) side = Side::kAhead;
  fill(rail, sig, side, out);
}

void ContactKinematics::fill(int r, double sig, Side side, WheelStencil& out) const {
  const std::vector<double>& st = stations_[r];
  const double L = st.back();
  const double tol = 1e-12 * L;
  // Zone, with the one-sided limit at the two ends of the structure.
  const bool before = sig < -tol || (sig <= tol && side == Side::kBehind);
  const bool after = !before && (sig > L + tol || (sig >= L - tol && side == Side::kAhead));
  // Off the structure G = 0. A stencil that an earlier call left off the structure (element
  // and DOFs -1, N zero) is not cleared again: the axles of a long train on rigid track cost a
  // comparison each, not the 108 entries of N, N_s, N_ss.
  const bool cleared = out.element == -1 && out.dof[0] == -1;
  if (!(before || after) || !cleared) {
    out.N.setZero();
    out.N_s.setZero();
    out.N_ss.setZero();
    out.dof.fill(-1);
    out.element = -1;
  }
  out.xi = 0;
  if (before) {
    out.zone = sig < -rails_[r].approach_length - tol ? TrackZone::Beyond : TrackZone::Approach;
    return;
  }
  if (after) {
    out.zone = sig > L + rails_[r].exit_length + tol ? TrackZone::Beyond : TrackZone::Exit;
    return;
  }
  out.zone = TrackZone::Structure;
  // Element j with st[j] <= sig < st[j+1]; at a station, side picks the element entered.
  const int n_el = static_cast<int>(st.size()) - 1;
  int j = static_cast<int>(std::upper_bound(st.begin(), st.end(), sig) - st.begin()) - 1;
  j = std::clamp(j, 0, n_el - 1);
  if (side == Side::kBehind && j > 0 && std::abs(sig - st[j]) <= tol) j -= 1;
  if (side == Side::kAhead && j + 1 < n_el && std::abs(sig - st[j + 1]) <= tol) j += 1;
  const double l = st[j + 1] - st[j];
  fillElement(r, j, std::clamp((sig - st[j]) / l, 0.0, 1.0), out);
  // Columns of absent/fixed DOFs do not contribute; zero them so callers may ignore dof = -1.
  for (int c = 0; c < 12; ++c) {
    if (out.dof[c] < 0) {
      out.N.col(c).setZero();
      out.N_s.col(c).setZero();
      out.N_ss.col(c).setZero();
    }
  }
}

void ContactKinematics::elementStencil(int rail, int element, double xi, WheelStencil& out) const {
  out.zone = TrackZone::Structure;
  fillElement(rail, element, xi, out);
}

void ContactKinematics::fillElement(int r, int j, double xi, WheelStencil& out) const {
  const std::vector<double>& st = stations_[r];
  const double l = st[j + 1] - st[j];
  out.N.setZero();
  out.N_s.setZero();
  out.N_ss.setZero();
  out.element = j;
  out.xi = xi;
  const double xi2 = xi * xi, xi3 = xi2 * xi;
  // Eqs. (73)-(75) and their xi-derivatives; d/ds = (1/l) d/dxi.
  const double N1 = 1 - xi, N2 = xi, dN1 = -1, dN2 = 1;
  const double H1 = 1 - 3 * xi2 + 2 * xi3, H2 = xi - 2 * xi2 + xi3;
  const double H3 = 3 * xi2 - 2 * xi3, H4 = -xi2 + xi3;
  const double dH1 = -6 * xi + 6 * xi2, dH2 = 1 - 4 * xi + 3 * xi2;
  const double dH3 = 6 * xi - 6 * xi2, dH4 = -2 * xi + 3 * xi2;
  const double ddH1 = -6 + 12 * xi, ddH2 = -4 + 6 * xi, ddH3 = 6 - 12 * xi, ddH4 = -2 + 6 * xi;
  const Eigen::Matrix3d Ppar = direction_ * direction_.transpose();
  const Eigen::Matrix3d Pperp = Eigen::Matrix3d::Identity() - Ppar;
  // r x e = -[e]x r: the rotation columns carry -l H [e]x.
  const Eigen::Matrix3d Rot = -l * cross_e_;
  auto put = [&](Eigen::Matrix<double, 3, 12>& A, double a1, double a2, double b1, double b2, double h2, double h4) {
    A.block<3, 3>(0, 0) = a1 * Ppar + b1 * Pperp;
    A.block<3, 3>(0, 3) = h2 * Rot;
    A.block<3, 3>(0, 6) = a2 * Ppar + b2 * Pperp;
    A.block<3, 3>(0, 9) = h4 * Rot;
  };
  put(out.N, N1, N2, H1, H3, H2, H4);
  put(out.N_s, dN1 / l, dN2 / l, dH1 / l, dH3 / l, dH2 / l, dH4 / l);
  put(out.N_ss, 0, 0, ddH1 / (l * l), ddH3 / (l * l), ddH2 / (l * l), ddH4 / (l * l));
  if (has_offset_[r]) addOffset(r, l, xi, out);  // G gains theta x offset (contact_offset.cpp)
  for (int c = 0; c < 6; ++c) {
    out.dof[c] = rail_dof_[r](j, c);
    out.dof[6 + c] = rail_dof_[r](j + 1, c);
  }
}

std::vector<double> ContactKinematics::switchPoints(double s_lo, double s_hi) const {
  const double lo = std::min(s_lo, s_hi), hi = std::max(s_lo, s_hi);
  std::vector<double> out;
  for (int k = 0; k < numWheels(); ++k) {
    // The same tolerance as zone(): a station within 1e-12 L of hi counts as reached.
    const std::vector<double>& stations = stations_[wheels_[k].rail];
    const double tol = 1e-12 * stations.back();
    // st - offset_k rises with st (a rounded difference is monotone): the stations inside are
    // one run of the sorted list, found by bisection with the same comparisons, so that a long
    // train costs its axles near the structure, not every station of every axle.
    const auto first = std::partition_point(stations.begin(), stations.end(),
                                            [&](double st) { return !(st - offset_[k] > lo + tol); });
    for (auto it = first; it != stations.end() && *it - offset_[k] <= hi + tol; ++it) out.push_back(*it - offset_[k]);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1 + std::abs(a)); }),
            out.end());
  return out;
}

}  // namespace flextrack
