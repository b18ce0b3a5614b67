// Uses an installed wbik: builds a planar 2-link arm twice (with ModelBuilder and from URDF text,
// which also needs urdfdom through the installed package), runs forward kinematics and checks the
// hand position against the hand-computed one, and loads the installed ASIMO model from the
// package's wbik_MODELS_DIR. Prints "wbik consumer: ok" and returns 0 on success.

#include <wbik/wbik.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace {

constexpr double kUpperArm = 0.4, kForearm = 0.3;

const char* const kArmUrdf = R"(<?xml version="1.0"?>
<robot name="two_link_arm">
  <link name="base"/>
  <link name="upper_arm"/>
  <link name="forearm"/>
  <link name="hand"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper_arm"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="forearm"/><child link="hand"/><origin xyz="0.3 0 0"/>
  </joint>
</robot>)";

wbik::JointSpec revoluteZ(const char* name, const char* parent, const char* child, double x) {
  wbik::JointSpec joint;
  joint.name = name;
  joint.parent = parent;
  joint.child = child;
  joint.origin = Eigen::Translation3d(x, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  joint.axis = Eigen::Vector3d::UnitZ();
  joint.lower = -2.0;
  joint.upper = 2.0;
  return joint;
}

wbik::Model builtArm() {
  wbik::ModelBuilder builder;
  builder.addLink({"base"}).addLink({"upper_arm"}).addLink({"forearm"});
  builder.addJoint(revoluteZ("shoulder", "base", "upper_arm", 0.0));
  builder.addJoint(revoluteZ("elbow", "upper_arm", "forearm", kUpperArm));
  builder.addFrame("hand", "forearm",
                   Eigen::Translation3d(kForearm, 0.0, 0.0) * Eigen::Isometry3d::Identity());
  return builder.build();
}

// Largest deviation of the hand position and of its planar Jacobian from the hand computation.
double handError(const char* label, const wbik::Model& model, const Eigen::Vector2d& q) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  const int hand = model.frameIndex("hand");
  const Eigen::Vector3d position = wbik::framePoint(data, hand, Eigen::Vector3d::Zero());
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
  const Eigen::Vector3d expected(kUpperArm * c1 + kForearm * c12, kUpperArm * s1 + kForearm * s12,
                                 0.0);
  Eigen::Matrix3Xd J(3, model.nv());
  wbik::pointJacobian(model, data, hand, Eigen::Vector3d::Zero(), J);
  Eigen::Matrix<double, 3, 2> expected_J;
  expected_J << -expected.y(), -kForearm * s12,  //
      expected.x(), kForearm * c12,              //
      0.0, 0.0;
  std::printf("wbik consumer: %-13s hand at (%.6f, %.6f, %.6f)\n", label, position.x(),
              position.y(), position.z());
  return std::max((position - expected).cwiseAbs().maxCoeff(),
                  (J - expected_J).cwiseAbs().maxCoeff());
}

}  // namespace

int main() {
  try {
    const Eigen::Vector2d q(0.3, -0.7);
    const double built_error = handError("ModelBuilder:", builtArm(), q);
    const double urdf_error = handError("URDF:", wbik::loadUrdfString(kArmUrdf), q);
    const double error = std::max(built_error, urdf_error);
    const wbik::Model asimo =
        wbik::loadUrdfFile(std::string(WBIK_INSTALLED_MODELS_DIR) + "/asimo21.urdf");
    std::printf("wbik consumer: installed asimo21 has %d coordinates\n", asimo.nq());
    if (asimo.nq() != 21) return 1;
    if (!(error < 1e-12)) {
      std::printf("wbik consumer: forward kinematics off by %g\n", error);
      return 1;
    }
  } catch (const std::exception& e) {
    std::printf("wbik consumer: %s\n", e.what());
    return 1;
  }
  std::printf("wbik consumer: ok\n");
  return 0;
}
