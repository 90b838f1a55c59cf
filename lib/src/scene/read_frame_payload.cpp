// vehicle.type "frame": the payload's arm vector, inertia tensor and arm joint
// (docs/scene-format.md, type "frame"; frame_vehicle.hpp).

#include "scene/scene_readers.hpp"

#include <Eigen/Core>

#include "flextrack/scene/frame_vehicle.hpp"
#include "scene/frame_payload.hpp"

namespace flextrack::detail {

namespace {

// A number (the same on every axis), [a, b, c] (one per global axis) or, when `matrix`,
// [[3 x 3]] (symmetric, global axes).
Eigen::Matrix3d readAxesValue(const JsonValue& v, bool matrix, const std::string& what) {
  if (v.json().is_number()) return v.nonNegative() * Eigen::Matrix3d::Identity();
  const std::vector<JsonValue> rows = v.array();
  if (rows.size() == 3 && !rows[0].json().is_array()) {
    Eigen::Matrix3d d = Eigen::Matrix3d::Zero();
    for (int c = 0; c < 3; ++c) d(c, c) = rows[c].nonNegative();
    return d;
  }
  if (!matrix || rows.size() != 3) v.fail(what);
  Eigen::Matrix3d J;
  for (int r = 0; r < 3; ++r) {
    const std::vector<JsonValue> row = rows[r].array();
    if (row.size() != 3) rows[r].fail("a row of 3 numbers");
    for (int c = 0; c < 3; ++c) J(r, c) = row[c].number();
  }
  return J;
}

}  // namespace

// Declared in read_vehicle.cpp, its only caller.
void readFramePayload(const JsonValue& ve, FrameVehicleSpec& fs);

void readFramePayload(const JsonValue& ve, FrameVehicleSpec& fs) {
  if (ve.has("arm_length") && ve.has("arm"))
    ve.at("arm").failMessage("give the arm as arm_length (along the travel) or as arm [x, y, z], not both");
  if (ve.has("arm_length")) fs.arm_length = ve.at("arm_length").nonNegative();
  if (auto a = ve.find("arm")) {
    fs.arm = a->vector3();
    if (fs.arm.isZero(0.0)) a->fail("a non-zero vector [x, y, z] [m] (no arm: leave the key out)");
  }
  if (auto p = ve.find("payload_inertia")) {
    // One number keeps its meaning (the same inertia about every axis); a list is the tensor.
    if (p->json().is_number()) fs.payload_inertia = p->nonNegative();
    else fs.payload_inertia_tensor = readAxesValue(*p, true, "a number, [Ixx, Iyy, Izz] or a 3 x 3 tensor [kg m^2]");
    wrap(*p, [&] { checkInertiaTensor(fs.payload_inertia_tensor); return 0; });
  }
  if (auto j = ve.find("arm_joint")) {
    j->requireKeys({"translational", "rotational"});
    if (!ve.has("arm") && !(fs.arm_length > 0)) j->failMessage("an arm joint needs an arm (arm_length > 0 or arm)");
    fs.arm_joint.present = true;
    fs.arm_joint.translational = j->at("translational", "the joint's stiffness along each axis > 0 [N/m]").positive();
    const JsonValue r = j->at("rotational", "a number or [kx, ky, kz] > 0 [N m/rad]");
    fs.arm_joint.rotational = readAxesValue(r, false, "a number or [kx, ky, kz] > 0 [N m/rad]").diagonal();
    if (!(fs.arm_joint.rotational.minCoeff() > 0)) r.fail("stiffnesses > 0 (a zero one leaves the arm free to turn)");
  }
}

}  // namespace flextrack::detail
