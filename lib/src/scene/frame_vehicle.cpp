// The flexible "frame" vehicle of scene files: chassis, mast, arm, payload (frame_vehicle.hpp).

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fe/fe_elements.hpp"
#include "flextrack/scene/frame_vehicle.hpp"
#include "scene/frame_payload.hpp"

namespace flextrack {

namespace {

// Node and member bookkeeping before assembly (the Assembler needs all nodes up front).
struct FrameLayout {
  std::vector<Eigen::Vector3d> nodes;
  struct Member {
    int a, b;
    bool mast;  // mast section (mast and arm) or chassis section
  };
  std::vector<Member> members;

  int addNode(const Eigen::Vector3d& x) {
    nodes.push_back(x);
    return static_cast<int>(nodes.size()) - 1;
  }
  // A straight member from node a to node b split into n elements; returns its nodes a..b.
  std::vector<int> addMember(int a, int b, int n, bool mast) {
    std::vector<int> chain{a};
    const Eigen::Vector3d xa = nodes[a], xb = nodes[b];
    for (int i = 1; i < n; ++i) chain.push_back(addNode(xa + (xb - xa) * (double(i) / n)));
    chain.push_back(b);
    for (int i = 0; i < n; ++i) members.push_back({chain[i], chain[i + 1], mast});
    return chain;
  }
};

void requireFrame(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("frame vehicle: " + message);
}

void checkSpec(const FrameVehicleSpec& spec) {
  requireFrame(spec.wheelbase > 0 && std::isfinite(spec.wheelbase),
          "wheelbase must be > 0, found " + std::to_string(spec.wheelbase));
  requireFrame(spec.elements_per_member >= 2 && spec.elements_per_member % 2 == 0,
          "elements_per_member must be even and >= 2 (the cross member and the sides need a "
          "middle node), found " + std::to_string(spec.elements_per_member));
  requireFrame(spec.mast_height > 0 && std::isfinite(spec.mast_height),
          "mast_height must be > 0, found " + std::to_string(spec.mast_height));
  requireFrame(spec.arm_length >= 0 && std::isfinite(spec.arm_length),
          "arm_length must be >= 0, found " + std::to_string(spec.arm_length));
  requireFrame(spec.payload_mass >= 0 && spec.payload_inertia >= 0 && spec.wheel_mass >= 0,
          "payload_mass, payload_inertia and wheel_mass must be >= 0");
  requireFrame(std::abs(spec.direction.norm() - 1) < 1e-9 && std::abs(spec.up.norm() - 1) < 1e-9,
          "direction and up must be unit vectors");
  requireFrame(std::abs(spec.direction.dot(spec.up)) < 1e-6,
          "the mast direction (up) must be perpendicular to the travel direction");
  const Eigen::Vector3d track = spec.right_front - spec.left_front;
  requireFrame(track.norm() > 0, "the two front wheels coincide: the rails must be distinct");
  requireFrame(std::abs(track.dot(spec.direction)) < 1e-9 * (1 + track.norm()),
          "the front wheels must face each other across the track (rails at the same station)");
  requireFrame(spec.arm.allFinite(), "arm must be finite");
  requireFrame(spec.arm_length == 0 || spec.arm.isZero(0.0), "give the arm as arm_length (along the travel) or as a vector, not both");
  const FrameJoint& j = spec.arm_joint;
  requireFrame(!j.present || spec.arm_length > 0 || !spec.arm.isZero(0.0), "an arm joint needs an arm");
  requireFrame(!j.present || (j.translational > 0 && std::isfinite(j.translational) && j.rotational.allFinite() &&
                         j.rotational.minCoeff() > 0),
          "the arm joint's translational and rotational stiffnesses must be > 0 and finite (a zero one is a "
          "mechanism: the arm would move freely)");
  detail::checkInertiaTensor(spec.payload_inertia_tensor);
}

}  // namespace

FrameVehicle makeFrameVehicle(const FrameVehicleSpec& spec) {
  checkSpec(spec);
  const int n = spec.elements_per_member;
  const Eigen::Vector3d back = -spec.wheelbase * spec.direction;
  FrameLayout f;
  const int lf = f.addNode(spec.left_front);
  const int rf = f.addNode(spec.right_front);
  const int lr = f.addNode(spec.left_front + back);
  const int rr = f.addNode(spec.right_front + back);
  const std::vector<int> left = f.addMember(lr, lf, n, false);
  const std::vector<int> right = f.addMember(rr, rf, n, false);
  f.addMember(lf, rf, n, false);
  f.addMember(lr, rr, n, false);
  const std::vector<int> centre = f.addMember(left[n / 2], right[n / 2], n, false);
  const int base = centre[n / 2];
  const int top = f.addNode(f.nodes[base] + spec.mast_height * spec.up);
  f.addMember(base, top, n, true);
  int tip = top, root = top;
  const Eigen::Vector3d arm = spec.arm_length > 0 ? Eigen::Vector3d(spec.arm_length * spec.direction) : spec.arm;
  if (!arm.isZero(0.0)) {
    if (spec.arm_joint.present) root = f.addNode(f.nodes[top]);  // the joint's arm side
    tip = f.addNode(f.nodes[top] + arm);
    f.addMember(root, tip, n, true);
  }

  Eigen::MatrixX3d nodes(static_cast<int>(f.nodes.size()), 3);
  for (std::size_t i = 0; i < f.nodes.size(); ++i) nodes.row(static_cast<int>(i)) = f.nodes[i];
  detail::checkSection(spec.chassis, 3, false, "frame vehicle chassis");
  detail::checkSection(spec.mast, 3, false, "frame vehicle mast");
  detail::Assembler assembler(3, nodes);
  for (const FrameLayout::Member& m : f.members)
    assembler.addBeam(m.a, m.b, m.mast ? spec.mast : spec.chassis, spec.mass);

  FrameVehicle out;
  out.model = assembler.finish("vehicle (frame)");
  if (spec.payload_mass > 0 || spec.payload_inertia > 0)
    addNodalMass(out.model, tip, spec.payload_mass, spec.payload_inertia);
  detail::addRotaryInertia(out.model, tip, spec.payload_inertia_tensor);
  if (root != top) detail::addJointSprings(out.model, top, root, spec.arm_joint);
  out.wheel_nodes = {lf, rf, lr, rr};
  if (spec.wheel_mass > 0)
    for (int w : out.wheel_nodes) addNodalMass(out.model, w, spec.wheel_mass, 0);
  out.payload_node = tip;
  out.mast_base_node = base;
  out.mast_top_node = top;
  out.arm_root_node = root;
  return out;
}

}  // namespace flextrack
