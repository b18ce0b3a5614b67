// Forward kinematics against hand computations, and every Jacobian against central finite
// differences, for hand-built arms, synthetic models of every joint type and the ASIMO model.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/urdf.hpp"

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using wbik::JointSpec;
using wbik::JointType;
using wbik::MimicSpec;

constexpr double kPi = 3.14159265358979323846;
constexpr double kHandTolerance = 1e-12;
constexpr double kFiniteDifferenceTolerance = 1e-6;

// Elementary rotations written out entry by entry, so that expected poses share no code with the
// library.
Matrix3d rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}
Matrix3d rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}
Matrix3d rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}
// URDF's origin rpy: fixed-axis roll about x, then pitch about y, then yaw about z.
Matrix3d rpy(double roll, double pitch, double yaw) {
  return rotZ(yaw) * rotY(pitch) * rotX(roll);
}
Isometry3d pose(const Vector3d& xyz, const Matrix3d& R = Matrix3d::Identity()) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = R;
  T.translation() = xyz;
  return T;
}
Isometry3d translation(double x, double y, double z) {
  return pose(Vector3d(x, y, z));
}

JointSpec joint(const std::string& name, JointType type, const std::string& parent,
                const std::string& child, const Isometry3d& origin,
                const Vector3d& axis = Vector3d::UnitZ(), double lower = -2.5, double upper = 2.5) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = origin;
  j.axis = axis;
  if (type == JointType::Revolute || type == JointType::Prismatic) {
    j.lower = lower;
    j.upper = upper;
  }
  j.velocity = 2.0;
  return j;
}

JointSpec mimicJoint(JointSpec j, const std::string& master, double multiplier, double offset) {
  j.mimic = MimicSpec{master, multiplier, offset};
  return j;
}

const Isometry3d& framePose(const wbik::Model& model, const wbik::Data& data,
                            const std::string& name) {
  return data.frame_pose[static_cast<std::size_t>(model.frameIndex(name))];
}

void expectPoseNear(const Isometry3d& actual, const Isometry3d& expected, double tolerance,
                    const std::string& what) {
  EXPECT_LT((actual.translation() - expected.translation()).cwiseAbs().maxCoeff(), tolerance)
      << what << ": position " << actual.translation().transpose() << ", expected "
      << expected.translation().transpose();
  EXPECT_LT((actual.linear() - expected.linear()).cwiseAbs().maxCoeff(), tolerance)
      << what << ": rotation\n"
      << actual.linear() << "\nexpected\n"
      << expected.linear();
}

// ---------------------------------------------------------------------------------------------
// Hand-built arms

wbik::Model planarArm(const std::vector<double>& lengths, double base_height) {
  wbik::ModelBuilder b;
  b.addLink({"base"});
  std::string parent = "base";
  Isometry3d origin = translation(0, 0, base_height);
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const std::string link = "link" + std::to_string(i + 1);
    b.addLink({link});
    b.addJoint(joint("joint" + std::to_string(i + 1), JointType::Revolute, parent, link, origin));
    origin = translation(lengths[i], 0, 0);
    parent = link;
  }
  b.addFrame("tip", parent, origin);
  return b.build();
}

TEST(ForwardKinematics, PlanarTwoLinkArmMatchesClosedForm) {
  const double l1 = 0.5, l2 = 0.3, h = 0.2;
  const wbik::Model model = planarArm({l1, l2}, h);
  ASSERT_EQ(model.nq(), 2);
  wbik::Data data(model);
  std::mt19937 rng(7);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    const double a1 = q[0], a12 = q[0] + q[1];
    const Isometry3d tip = pose(
        Vector3d(l1 * std::cos(a1) + l2 * std::cos(a12), l1 * std::sin(a1) + l2 * std::sin(a12), h),
        rotZ(a12));
    expectPoseNear(framePose(model, data, "tip"), tip, kHandTolerance, "tip");
    expectPoseNear(framePose(model, data, "link1"), pose(Vector3d(0, 0, h), rotZ(a1)),
                   kHandTolerance, "link1");
    const Isometry3d elbow = pose(Vector3d(l1 * std::cos(a1), l1 * std::sin(a1), h), rotZ(a12));
    expectPoseNear(data.joint_pose[1], elbow, kHandTolerance, "elbow joint");
    EXPECT_LT((data.joint_axis[1] - Vector3d::UnitZ()).norm(), kHandTolerance);
    EXPECT_DOUBLE_EQ(data.joint_position[0], q[0]);
    EXPECT_DOUBLE_EQ(data.joint_position[1], q[1]);
  }
}

TEST(ForwardKinematics, PlanarThreeLinkArmMatchesClosedForm) {
  const double l1 = 0.4, l2 = 0.3, l3 = 0.2, h = -0.1;
  const wbik::Model model = planarArm({l1, l2, l3}, h);
  ASSERT_EQ(model.nq(), 3);
  wbik::Data data(model);
  std::mt19937 rng(11);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    const double a1 = q[0], a12 = q[0] + q[1], a123 = q[0] + q[1] + q[2];
    const Vector3d p(l1 * std::cos(a1) + l2 * std::cos(a12) + l3 * std::cos(a123),
                     l1 * std::sin(a1) + l2 * std::sin(a12) + l3 * std::sin(a123), h);
    expectPoseNear(framePose(model, data, "tip"), pose(p, rotZ(a123)), kHandTolerance, "tip");
  }
}

// A spatial arm: origins with general rpy, a revolute joint with a non-unit axis, a revolute
// joint about a negative axis, a prismatic joint and a fixed joint to a tool.
struct SpatialArm {
  Isometry3d o1 = pose(Vector3d(0.1, -0.05, 0.3), rpy(0.2, -0.3, 0.4));
  Isometry3d o2 = pose(Vector3d(0.0, 0.15, 0.25), rpy(1.1, 0.5, -0.7));
  Isometry3d o3 = pose(Vector3d(0.35, 0.0, 0.0), rpy(0.0, 0.25, 0.0));
  Isometry3d o_tool = pose(Vector3d(0.02, -0.01, 0.12), rpy(-0.6, 0.0, 0.9));
  Isometry3d tip_in_tool = pose(Vector3d(0.05, 0.02, -0.01), rpy(0.0, 0.0, 0.3));

  wbik::Model build() const {
    wbik::ModelBuilder b;
    for (const char* name : {"base", "link1", "link2", "link3", "tool"})
      b.addLink({name});
    b.addJoint(joint("j1", JointType::Revolute, "base", "link1", o1, Vector3d(0, 0, 2)));
    b.addJoint(joint("j2", JointType::Revolute, "link1", "link2", o2, Vector3d(0, -1, 0)));
    b.addJoint(
        joint("j3", JointType::Prismatic, "link2", "link3", o3, Vector3d::UnitX(), -0.2, 0.4));
    b.addJoint(joint("tool_mount", JointType::Fixed, "link3", "tool", o_tool));
    b.addFrame("tip", "tool", tip_in_tool);
    return b.build();
  }
};

TEST(ForwardKinematics, SpatialThreeLinkArmWithPrismaticJointMatchesHandComposition) {
  const SpatialArm arm;
  const wbik::Model model = arm.build();
  ASSERT_EQ(model.nq(), 3);
  ASSERT_EQ(model.numJoints(), 3) << "the fixed joint must be folded away";
  wbik::Data data(model);
  std::mt19937 rng(13);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    // Axis (0,0,2) is z after normalisation; axis (0,-1,0) turns by -q2 about y.
    const Isometry3d link1 = arm.o1 * pose(Vector3d::Zero(), rotZ(q[0]));
    const Isometry3d link2 = link1 * arm.o2 * pose(Vector3d::Zero(), rotY(-q[1]));
    const Isometry3d link3 = link2 * arm.o3 * translation(q[2], 0, 0);
    const Isometry3d tool = link3 * arm.o_tool;
    const Isometry3d tip = tool * arm.tip_in_tool;
    expectPoseNear(framePose(model, data, "base"), Isometry3d::Identity(), kHandTolerance, "base");
    expectPoseNear(framePose(model, data, "link1"), link1, kHandTolerance, "link1");
    expectPoseNear(framePose(model, data, "link2"), link2, kHandTolerance, "link2");
    expectPoseNear(framePose(model, data, "link3"), link3, kHandTolerance, "link3");
    expectPoseNear(framePose(model, data, "tool"), tool, kHandTolerance, "tool");
    expectPoseNear(framePose(model, data, "tip"), tip, kHandTolerance, "tip");
    // World axes: the joint frame's axis direction, whatever the joint's own motion.
    EXPECT_LT((data.joint_axis[0] - arm.o1.linear().col(2)).norm(), kHandTolerance);
    EXPECT_LT((data.joint_axis[1] + (link1 * arm.o2).linear().col(1)).norm(), kHandTolerance);
    EXPECT_LT((data.joint_axis[2] - link2.linear() * arm.o3.linear().col(0)).norm(),
              kHandTolerance);
    // Joint frames sit at the joints: the prismatic one has already slid.
    EXPECT_LT((data.joint_pose[2].translation() - link3.translation()).norm(), kHandTolerance);
  }
}

TEST(ForwardKinematics, RevoluteJointsAboutEverySignedCoordinateAxisAndASkewAxis) {
  const Isometry3d origin = pose(Vector3d(0.1, -0.2, 0.3), rpy(0.5, -0.4, 1.3));
  const Isometry3d tip_in_child = pose(Vector3d(0.2, 0.1, -0.05), rpy(-0.3, 0.2, 0.6));
  const Vector3d skew = Vector3d(1, -2, 2) / 3.0;
  const std::vector<Vector3d> axes = {Vector3d::UnitX(),
                                      -Vector3d::UnitX(),
                                      Vector3d::UnitY(),
                                      -Vector3d::UnitY(),
                                      Vector3d::UnitZ(),
                                      -Vector3d::UnitZ(),
                                      skew};
  std::mt19937 rng(29);
  for (std::size_t a = 0; a < axes.size(); ++a) {
    wbik::ModelBuilder b;
    b.addLink({"base"}).addLink({"child"});
    b.addJoint(joint("hinge", JointType::Revolute, "base", "child", origin, axes[a]));
    b.addFrame("tip", "child", tip_in_child);
    const wbik::Model model = b.build();
    wbik::Data data(model);
    for (int k = 0; k < 20; ++k) {
      const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      const double t = q[0];
      Matrix3d turn;
      switch (a) {
        case 0:
          turn = rotX(t);
          break;
        case 1:
          turn = rotX(-t);
          break;
        case 2:
          turn = rotY(t);
          break;
        case 3:
          turn = rotY(-t);
          break;
        case 4:
          turn = rotZ(t);
          break;
        case 5:
          turn = rotZ(-t);
          break;
        default: {
          // Rodrigues, written out: I + sin(t) K + (1 - cos(t)) K^2 with K = [skew]x.
          Matrix3d K;
          K << 0, -skew.z(), skew.y(), skew.z(), 0, -skew.x(), -skew.y(), skew.x(), 0;
          turn = Matrix3d::Identity() + std::sin(t) * K + (1 - std::cos(t)) * K * K;
        }
      }
      wbik::forwardKinematics(model, data, q);
      const Isometry3d child = origin * pose(Vector3d::Zero(), turn);
      const std::string what = "axis " + std::to_string(a);
      expectPoseNear(framePose(model, data, "child"), child, kHandTolerance, what);
      expectPoseNear(framePose(model, data, "tip"), child * tip_in_child, kHandTolerance, what);
      EXPECT_LT((data.joint_axis[0] - origin.linear() * axes[a]).norm(), kHandTolerance) << what;
    }
  }
}

// The model's shortcuts are exact tests of the placements, for every joint and frame.
TEST(ForwardKinematics, ModelShortcutsAreExactTestsOfThePlacements) {
  const wbik::Model& model = wbik_test::asimo();
  ASSERT_EQ(model.frameShortcuts().size(), model.frames().size());
  ASSERT_EQ(model.jointShortcuts().size(), static_cast<std::size_t>(model.numJoints()));
  int identity = 0, moved = 0;
  for (std::size_t f = 0; f < model.frames().size(); ++f) {
    const Isometry3d& X = model.frames()[f].placement;
    const wbik::FrameShortcut& shortcut = model.frameShortcuts()[f];
    EXPECT_EQ(shortcut.identity_rotation, X.linear() == Matrix3d::Identity()) << f;
    EXPECT_EQ(shortcut.zero_offset, X.translation() == Vector3d::Zero()) << f;
    identity += shortcut.identity_rotation && shortcut.zero_offset;
    moved += !shortcut.zero_offset;
  }
  EXPECT_GT(identity, 0);  // link frames at their joints
  EXPECT_GT(moved, 0);     // the hands' reference points
  for (std::size_t j = 0; j < model.jointShortcuts().size(); ++j) {
    const Isometry3d& X = model.placements()[j];
    EXPECT_EQ(model.jointShortcuts()[j].identity_rotation, X.linear() == Matrix3d::Identity());
    EXPECT_EQ(model.jointShortcuts()[j].zero_offset, X.translation() == Vector3d::Zero());
  }
}

TEST(ForwardKinematics, TinyOriginRotationsAreNotTakenForIdentity) {
  // cos(1e-9) rounds to exactly 1: these rotations have an identity diagonal, yet tilt a point
  // one metre away by 1e-9 m, far above the 1e-12 tolerance.
  const double tiny = 1e-9;
  const Isometry3d origin = pose(Vector3d(0.0, 0.0, 0.1), rotX(tiny));
  const Isometry3d tip_in_child = pose(Vector3d(0.0, 0.0, 1.0), rotX(-tiny));
  ASSERT_EQ(std::cos(tiny), 1.0);
  wbik::ModelBuilder b;
  b.addLink({"base"}).addLink({"child"});
  b.addJoint(joint("hinge", JointType::Revolute, "base", "child", origin, Vector3d::UnitZ()));
  b.addFrame("tip", "child", tip_in_child);
  b.addFrame("reach", "tip", translation(0.0, 1.0, 0.0));
  const wbik::Model model = b.build();
  wbik::Data data(model);
  for (const double q : {0.0, 0.7, -2.1}) {
    wbik::forwardKinematics(model, data, Eigen::VectorXd::Constant(1, q));
    const Isometry3d child = origin * pose(Vector3d::Zero(), rotZ(q));
    expectPoseNear(framePose(model, data, "child"), child, kHandTolerance, "child");
    expectPoseNear(framePose(model, data, "tip"), child * tip_in_child, kHandTolerance, "tip");
    expectPoseNear(framePose(model, data, "reach"),
                   child * tip_in_child * translation(0.0, 1.0, 0.0), kHandTolerance, "reach");
  }
}

TEST(ForwardKinematics, FloatingJointIsAPositionAndAUnitQuaternion) {
  const Isometry3d origin = pose(Vector3d(0.1, 0.2, 0.8), rpy(0.1, -0.2, 0.3));
  wbik::ModelBuilder b;
  b.addLink({"world"}).addLink({"body"});
  b.addJoint(joint("free", JointType::Floating, "world", "body", origin));
  b.addFrame("marker", "body", translation(0.1, -0.2, 0.3));
  const wbik::Model model = b.build();
  ASSERT_EQ(model.nq(), 7);
  ASSERT_EQ(model.nv(), 6);
  wbik::Data data(model);
  std::mt19937 rng(17);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    auto coordinate = [&](const char* suffix) {
      return q[model.dofIndex(std::string("free_") + suffix)];
    };
    // Independently: the rotation matrix of the unit quaternion (w, x, y, z) written out.
    const double w = coordinate("qw"), x = coordinate("qx"), y = coordinate("qy"),
                 z = coordinate("qz");
    ASSERT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-12);
    Matrix3d R;
    R << 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),  //
        2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),   //
        2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y);
    const Isometry3d body = origin *
                            translation(coordinate("x"), coordinate("y"), coordinate("z")) *
                            pose(Vector3d::Zero(), R);
    expectPoseNear(framePose(model, data, "body"), body, kHandTolerance, "body");
    expectPoseNear(framePose(model, data, "marker"), body * translation(0.1, -0.2, 0.3),
                   kHandTolerance, "marker");
  }
}

TEST(ForwardKinematics, FloatingJointNormalisesItsQuaternion) {
  // q and 3.7 q (and -q) are the same rotation: forward kinematics reads the direction only.
  const Isometry3d origin = pose(Vector3d(0.1, 0.2, 0.8), rpy(0.1, -0.2, 0.3));
  wbik::ModelBuilder b;
  b.addLink({"world"}).addLink({"body"});
  b.addJoint(joint("free", JointType::Floating, "world", "body", origin));
  const wbik::Model model = b.build();
  wbik::Data data(model);
  std::mt19937 rng(23);
  Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  wbik::forwardKinematics(model, data, q);
  const Isometry3d unit = framePose(model, data, "body");
  for (double scale : {3.7, -1.0, 0.01}) {
    Eigen::VectorXd scaled = q;
    scaled.tail<4>() *= scale;
    wbik::forwardKinematics(model, data, scaled);
    expectPoseNear(framePose(model, data, "body"), unit, 1e-12, "scaled quaternion");
  }
}

TEST(ForwardKinematics, PlanarJointSlidesInItsPlaneAndTurnsAboutItsNormal) {
  const Isometry3d origin = pose(Vector3d(0.3, -0.1, 0.2), rpy(0.4, 0.2, -0.3));
  const Vector3d normal = Vector3d(1, -2, 0.5).normalized();
  wbik::ModelBuilder b;
  b.addLink({"ground"}).addLink({"sled"});
  b.addJoint(joint("slide", JointType::Planar, "ground", "sled", origin, Vector3d(1, -2, 0.5)));
  const wbik::Model model = b.build();
  ASSERT_EQ(model.nq(), 3);
  wbik::Data data(model);
  std::mt19937 rng(19);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    const Isometry3d relative = origin.inverse() * framePose(model, data, "sled");
    const double tx = q[model.dofIndex("slide_tx")], ty = q[model.dofIndex("slide_ty")];
    const double angle = q[model.dofIndex("slide_rz")];
    // The translation stays in the plane and has the length of the two in-plane coordinates.
    EXPECT_NEAR(relative.translation().dot(normal), 0.0, kHandTolerance);
    EXPECT_NEAR(relative.translation().norm(), std::hypot(tx, ty), kHandTolerance);
    // The rotation is about the normal by the angle coordinate (Rodrigues, written out).
    Matrix3d K;
    K << 0, -normal.z(), normal.y(), normal.z(), 0, -normal.x(), -normal.y(), normal.x(), 0;
    const Matrix3d R = Matrix3d::Identity() + std::sin(angle) * K + (1 - std::cos(angle)) * K * K;
    EXPECT_LT((relative.linear() - R).cwiseAbs().maxCoeff(), kHandTolerance);
  }
  // The two translations are orthogonal unit directions: moving one at a time traces them.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  q[model.dofIndex("slide_tx")] = 0.7;
  wbik::forwardKinematics(model, data, q);
  const Vector3d u = (origin.inverse() * framePose(model, data, "sled")).translation() / 0.7;
  q.setZero();
  q[model.dofIndex("slide_ty")] = -0.4;
  wbik::forwardKinematics(model, data, q);
  const Vector3d v = (origin.inverse() * framePose(model, data, "sled")).translation() / -0.4;
  EXPECT_NEAR(u.norm(), 1.0, kHandTolerance);
  EXPECT_NEAR(v.norm(), 1.0, kHandTolerance);
  EXPECT_NEAR(u.dot(v), 0.0, kHandTolerance);
  EXPECT_LT((u.cross(v) - normal).norm(), kHandTolerance) << "in-plane axes must be right-handed";
}

// ---------------------------------------------------------------------------------------------
// Synthetic models of every joint type

// Revolute (non-unit axis), continuous, fixed (inside the chain and on a side branch),
// prismatic (non-unit axis), user frames on links and on other frames.
wbik::Model serialChainModel() {
  wbik::ModelBuilder b;
  for (const char* name : {"base", "l1", "l2", "l3", "l4", "l5", "side"})
    b.addLink({name});
  b.addJoint(joint("hinge", JointType::Revolute, "base", "l1",
                   pose(Vector3d(0.05, -0.02, 0.1), rpy(0.3, -0.2, 0.7)), Vector3d(1, 2, -0.5)));
  b.addJoint(joint("spin", JointType::Continuous, "l1", "l2",
                   pose(Vector3d(0.2, 0.1, 0.0), rpy(-0.4, 0.9, 0.1)), Vector3d(0, 0, 3)));
  b.addJoint(joint("weld", JointType::Fixed, "l2", "l3",
                   pose(Vector3d(0.0, 0.15, 0.05), rpy(1.2, 0.0, -0.5))));
  b.addJoint(joint("rail", JointType::Prismatic, "l3", "l4",
                   pose(Vector3d(0.1, 0.0, 0.0), rpy(0.0, 0.3, 0.0)), Vector3d(0.3, -1, 0.2), -0.5,
                   0.5));
  b.addJoint(joint("wrist", JointType::Revolute, "l4", "l5",
                   pose(Vector3d(0.0, 0.0, 0.2), rpy(0.1, 0.2, 0.3)), Vector3d::UnitY()));
  b.addJoint(joint("side_mount", JointType::Fixed, "l1", "side",
                   pose(Vector3d(0.0, -0.3, 0.1), rpy(0.0, 0.0, 1.0))));
  b.addFrame("tool", "l5", pose(Vector3d(0.1, 0.02, -0.03), rpy(0.2, 0.4, -0.1)));
  b.addFrame("tool_tip", "tool", translation(0, 0, 0.05));
  b.addFrame("marker", "l3", translation(0.01, 0.02, 0.03));
  return b.build();
}

wbik::Model floatingBaseModel() {
  wbik::ModelBuilder b;
  for (const char* name : {"world", "torso", "arm", "leg"})
    b.addLink({name});
  b.addJoint(joint("free", JointType::Floating, "world", "torso",
                   pose(Vector3d(0.1, 0.2, 0.8), rpy(0.1, -0.2, 0.3))));
  b.addJoint(joint("shoulder", JointType::Revolute, "torso", "arm",
                   pose(Vector3d(0.0, 0.2, 0.3), rpy(0.5, 0.0, 0.0)), Vector3d::UnitZ()));
  b.addJoint(joint("hip", JointType::Prismatic, "torso", "leg", translation(0.0, -0.1, -0.2),
                   Vector3d(0, 0, -1), -0.3, 0.1));
  b.addFrame("hand", "arm", translation(0.3, 0.0, 0.0));
  return b.build();
}

wbik::Model planarBaseModel() {
  wbik::ModelBuilder b;
  for (const char* name : {"ground", "sled", "arm"})
    b.addLink({name});
  b.addJoint(joint("slide", JointType::Planar, "ground", "sled",
                   pose(Vector3d(0.3, -0.1, 0.2), rpy(0.4, 0.2, -0.3)), Vector3d(1, -2, 0.5)));
  b.addJoint(joint("arm_joint", JointType::Revolute, "sled", "arm",
                   pose(Vector3d(0.2, 0.0, 0.1), rpy(0.0, 0.6, 0.0)), Vector3d(0, 1, 1)));
  b.addFrame("hand", "arm", translation(0.25, 0.05, 0.0));
  return b.build();
}

// The paper's structure in miniature: a planar heel, an upper body floating relative to it.
wbik::Model heelAndUpperBodyModel() {
  wbik::ModelBuilder b;
  for (const char* name : {"world", "heel", "upper_body", "head"})
    b.addLink({name});
  b.addJoint(
      joint("heel", JointType::Planar, "world", "heel", Isometry3d::Identity(), Vector3d::UnitZ()));
  b.addJoint(joint("upper_body", JointType::Floating, "heel", "upper_body",
                   pose(Vector3d(0.0, 0.0, 0.6), rpy(0.0, 0.1, 0.0))));
  b.addJoint(joint("head_pan", JointType::Revolute, "upper_body", "head", translation(0, 0, 0.4),
                   Vector3d::UnitZ()));
  b.addFrame("gaze", "head", translation(0.1, 0.0, 0.05));
  return b.build();
}

// Mimic joints: two mimics of one master in another branch (one revolute, one prismatic, with
// multipliers != 1 and offsets != 0) and a mimic of a mimic (continuous, skew axis).
struct MimicModel {
  static constexpr double kRevoluteMultiplier = -1.7, kRevoluteOffset = 0.3;
  static constexpr double kPrismaticMultiplier = 0.4, kPrismaticOffset = -0.1;
  static constexpr double kChainMultiplier = 2.0, kChainOffset = -0.2;

  static wbik::Model build() {
    wbik::ModelBuilder b;
    for (const char* name : {"base", "a1", "a2", "b1", "b2", "b3", "b4"})
      b.addLink({name});
    b.addJoint(joint("master", JointType::Revolute, "base", "a1",
                     pose(Vector3d(0.0, 0.2, 0.1), rpy(0.0, 0.0, 0.3)), Vector3d::UnitZ(), -1.5,
                     1.5));
    b.addJoint(
        joint("a2j", JointType::Revolute, "a1", "a2", translation(0.3, 0, 0), Vector3d::UnitY()));
    b.addJoint(joint("b1j", JointType::Revolute, "base", "b1",
                     pose(Vector3d(0.0, -0.2, 0.1), rpy(0.2, 0.0, 0.0)), Vector3d::UnitZ()));
    b.addJoint(mimicJoint(joint("b2j", JointType::Revolute, "b1", "b2",
                                pose(Vector3d(0.25, 0, 0), rpy(0.0, 0.3, 0.0)), Vector3d::UnitX()),
                          "master", kRevoluteMultiplier, kRevoluteOffset));
    b.addJoint(mimicJoint(joint("b3j", JointType::Prismatic, "b2", "b3", translation(0.1, 0, 0.05),
                                Vector3d::UnitY(), -1.0, 1.0),
                          "master", kPrismaticMultiplier, kPrismaticOffset));
    b.addJoint(mimicJoint(
        joint("b4j", JointType::Continuous, "b3", "b4", translation(0, 0, 0.1), Vector3d(1, 1, 0)),
        "b2j", kChainMultiplier, kChainOffset));
    b.addFrame("a_tip", "a2", translation(0.2, 0, 0));
    b.addFrame("b_tip", "b4", translation(0.15, 0.05, 0));
    return b.build();
  }
};

TEST(ForwardKinematics, MimicJointsFollowTheirMaster) {
  const wbik::Model model = MimicModel::build();
  ASSERT_EQ(model.nq(), 3) << "mimic joints are not coordinates";
  wbik::Data data(model);
  std::mt19937 rng(23);
  using M = MimicModel;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    const double master = q[model.dofIndex("master")], b1 = q[model.dofIndex("b1j")];
    const double b2 = M::kRevoluteMultiplier * master + M::kRevoluteOffset;
    const double b3 = M::kPrismaticMultiplier * master + M::kPrismaticOffset;
    const double b4 = M::kChainMultiplier * b2 + M::kChainOffset;
    EXPECT_NEAR(data.joint_position[model.jointIndex("b2j")], b2, kHandTolerance);
    EXPECT_NEAR(data.joint_position[model.jointIndex("b3j")], b3, kHandTolerance);
    EXPECT_NEAR(data.joint_position[model.jointIndex("b4j")], b4, kHandTolerance);
    const Isometry3d link_b1 =
        pose(Vector3d(0.0, -0.2, 0.1), rpy(0.2, 0.0, 0.0)) * pose(Vector3d::Zero(), rotZ(b1));
    const Isometry3d link_b2 =
        link_b1 * pose(Vector3d(0.25, 0, 0), rpy(0.0, 0.3, 0.0)) * pose(Vector3d::Zero(), rotX(b2));
    const Isometry3d link_b3 = link_b2 * translation(0.1, b3, 0.05);
    // A turn about (1,1,0)/sqrt(2) is a turn about x after yawing the frame by 45 degrees.
    const Matrix3d about_diagonal = rotZ(kPi / 4) * rotX(b4) * rotZ(-kPi / 4);
    const Isometry3d link_b4 =
        link_b3 * translation(0, 0, 0.1) * pose(Vector3d::Zero(), about_diagonal);
    expectPoseNear(framePose(model, data, "b2"), link_b2, kHandTolerance, "b2");
    expectPoseNear(framePose(model, data, "b3"), link_b3, kHandTolerance, "b3");
    expectPoseNear(framePose(model, data, "b_tip"), link_b4 * translation(0.15, 0.05, 0),
                   kHandTolerance, "b_tip");
  }
}

// The same joint types, through the URDF loader.
const char* const kEveryJointTypeUrdf = R"(<?xml version="1.0"?>
<robot name="every_joint_type">
  <link name="world"/>
  <link name="body"><inertial><mass value="2.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="sled"/>
  <link name="upper"/>
  <link name="lower"/>
  <link name="slider"/>
  <link name="tool"/>
  <link name="follower"/>
  <joint name="free" type="floating">
    <parent link="world"/><child link="body"/>
    <origin xyz="0.1 0 0.5" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="plane" type="planar">
    <parent link="body"/><child link="sled"/>
    <origin xyz="0 0.1 0.2" rpy="0.3 0 0"/>
    <axis xyz="0 1 1"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="sled"/><child link="upper"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/>
    <axis xyz="2 0 0"/>
    <limit lower="-1.2" upper="0.8" effort="10" velocity="2"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 0.3" rpy="0 0 -0.5"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="rail" type="prismatic">
    <parent link="lower"/><child link="slider"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 1 1"/>
    <limit lower="-0.2" upper="0.3" effort="10" velocity="1"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="slider"/><child link="tool"/>
    <origin xyz="0 0.05 0.05" rpy="0.7 -0.2 0.1"/>
  </joint>
  <joint name="copy" type="revolute">
    <parent link="body"/><child link="follower"/>
    <origin xyz="-0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
    <mimic joint="hinge" multiplier="-0.5" offset="0.2"/>
  </joint>
</robot>
)";

// ---------------------------------------------------------------------------------------------
// Jacobians against central finite differences

// Rotation vector of R (log map); accurate near the identity, where it is used.
Vector3d rotationVector(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct Worst {
  double error = 0.0;
  std::string where;
  void update(double e, int configuration, const std::string& frame) {
    if (e > error || std::isnan(e)) {
      error = e;
      where = "configuration " + std::to_string(configuration) + ", frame '" + frame + "'";
    }
  }
};

double maxAbs(const Eigen::MatrixXd& m) {
  return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff();
}

// Checks, at `configurations` random configurations and for every frame, against central finite
// differences of forward kinematics:
//   pointJacobian of an offset point, rotationJacobian (world angular velocity from the log of
//   R(q + h e_i) R(q)^T), both halves of frameJacobian, and expressInFrame of the point and
//   rotation Jacobians (in the frame's own axes and in another frame's axes), and
//   addPointJacobianDifference of the offset point minus a point on another frame (paths that
//   share their root side, or not at all).
// Also checks that columns of coordinates off the frame's path to the root are exactly zero,
// whatever the output held before, and that such coordinates indeed leave the frame in place.
void expectJacobiansMatchFiniteDifferences(const wbik::Model& model, unsigned seed,
                                           int configurations = 100) {
  const int nv = model.nv();
  const int nf = model.numFrames();
  std::mt19937 rng(seed);
  wbik::Data data(model), scratch(model);
  const Vector3d offset(0.07, -0.04, 0.12), other_offset(-0.03, 0.05, 0.02);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix3Xd Jp(3, nv), Jr(3, nv);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J6(6, nv);
  Eigen::Matrix3Xd Jd(3, nv);
  Worst point, rotation, frame_linear, frame_angular, local_point, local_rotation, other_point,
      difference;
  long off_path_nonzero = 0, off_path_moving = 0;
  std::string first_off_path;

  for (int k = 0; k < configurations; ++k) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    for (int f = 0; f < nf; ++f) {
      const std::size_t uf = static_cast<std::size_t>(f);
      const std::string& name = model.frame(f).name;
      const Matrix3d R0 = data.frame_pose[uf].linear();
      const std::size_t ug = static_cast<std::size_t>((f + 1) % nf);
      const Matrix3d Rg = data.frame_pose[ug].linear();
      auto kinematics = [&](const Eigen::VectorXd& x) {
        wbik::forwardKinematics(model, scratch, x);
        const Isometry3d& T = scratch.frame_pose[uf];
        Eigen::VectorXd out(21);
        out.segment<3>(0) = T * offset;
        out.segment<3>(3) = T.translation();
        out.segment<3>(6) = rotationVector(T.linear() * R0.transpose());  // world angular velocity
        out.segment<3>(9) = R0.transpose() * (T * offset);
        out.segment<3>(12) = rotationVector(R0.transpose() * T.linear());  // body angular velocity
        out.segment<3>(15) = Rg.transpose() * (T * offset);
        out.segment<3>(18) = T * offset - scratch.frame_pose[ug] * other_offset;
        return out;
      };
      const Eigen::MatrixXd fd = wbik_test::manifoldFiniteDifferenceJacobian(model, kinematics, q);

      Jp.setConstant(nan);
      Jr.setConstant(nan);
      J6.setConstant(nan);
      wbik::pointJacobian(model, data, f, offset, Jp);
      wbik::rotationJacobian(model, data, f, Jr);
      wbik::frameJacobian(model, data, f, J6);
      point.update(maxAbs(Jp - fd.middleRows(0, 3)), k, name);
      rotation.update(maxAbs(Jr - fd.middleRows(6, 3)), k, name);
      frame_linear.update(maxAbs(J6.topRows<3>() - fd.middleRows(3, 3)), k, name);
      frame_angular.update(maxAbs(J6.bottomRows<3>() - fd.middleRows(6, 3)), k, name);

      Eigen::Matrix3Xd local = Jp;
      wbik::expressInFrame(R0, local);
      local_point.update(maxAbs(local - fd.middleRows(9, 3)), k, name);
      local = Jr;
      wbik::expressInFrame(R0, local);
      local_rotation.update(maxAbs(local - fd.middleRows(12, 3)), k, name);
      local = Jp;
      wbik::expressInFrame(Rg, local);
      other_point.update(maxAbs(local - fd.middleRows(15, 3)), k, name);

      Jd.setZero();
      wbik::addPointJacobianDifference(data, wbik::splitPaths(model, f, static_cast<int>(ug)),
                                       data.frame_pose[uf] * offset,
                                       data.frame_pose[ug] * other_offset, Jd);
      difference.update(maxAbs(Jd - fd.middleRows(18, 3)), k, name);

      std::vector<bool> on_path(static_cast<std::size_t>(nv), false);
      for (int j = model.frame(f).parent_joint; j >= 0;
           j = model.parents()[static_cast<std::size_t>(j)])
        on_path[static_cast<std::size_t>(model.jointDofs()[static_cast<std::size_t>(j)])] = true;
      for (int c = 0; c < nv; ++c) {
        if (on_path[static_cast<std::size_t>(c)]) continue;
        const bool nonzero = !(Jp.col(c).array() == 0.0).all() ||
                             !(Jr.col(c).array() == 0.0).all() || !(J6.col(c).array() == 0.0).all();
        if (nonzero && off_path_nonzero++ == 0)
          first_off_path = "frame '" + name + "', coordinate '" +
                           model.dofNames()[static_cast<std::size_t>(c)] + "'";
        if (!(fd.col(c).head(18).array() == 0.0).all()) ++off_path_moving;  // not the difference
      }
    }
  }
  const double tol = kFiniteDifferenceTolerance;
  EXPECT_LT(point.error, tol) << "pointJacobian at " << point.where;
  EXPECT_LT(rotation.error, tol) << "rotationJacobian at " << rotation.where;
  EXPECT_LT(frame_linear.error, tol) << "frameJacobian (linear) at " << frame_linear.where;
  EXPECT_LT(frame_angular.error, tol) << "frameJacobian (angular) at " << frame_angular.where;
  EXPECT_LT(local_point.error, tol) << "expressInFrame (point, own axes) at " << local_point.where;
  EXPECT_LT(local_rotation.error, tol)
      << "expressInFrame (rotation, own axes) at " << local_rotation.where;
  EXPECT_LT(other_point.error, tol)
      << "expressInFrame (point, other frame's axes) at " << other_point.where;
  EXPECT_LT(difference.error, tol) << "addPointJacobianDifference at " << difference.where;
  EXPECT_EQ(off_path_nonzero, 0) << "non-zero column off the path to the root, first: "
                                 << first_off_path;
  EXPECT_EQ(off_path_moving, 0) << "a coordinate off the path moved the frame";
  std::ostringstream summary;
  summary << point.error << " " << rotation.error << " " << frame_linear.error << " "
          << frame_angular.error << " " << local_point.error << " " << local_rotation.error << " "
          << other_point.error << " " << difference.error;
  ::testing::Test::RecordProperty("max_errors", summary.str());
}

TEST(Jacobians, SerialChainOfRevoluteContinuousFixedAndPrismaticJoints) {
  expectJacobiansMatchFiniteDifferences(serialChainModel(), 101);
}

TEST(Jacobians, FloatingBaseOnTheManifold) {
  expectJacobiansMatchFiniteDifferences(floatingBaseModel(), 102);
}

// A base rotation (x, y, z, w of the quaternion) put into q.
void setBaseRotation(const wbik::Model& model, Eigen::VectorXd& q, const Eigen::Quaterniond& r) {
  q[model.dofIndex("free_qx")] = r.x();
  q[model.dofIndex("free_qy")] = r.y();
  q[model.dofIndex("free_qz")] = r.z();
  q[model.dofIndex("free_qw")] = r.w();
}

TEST(Jacobians, FloatingBaseHasNoSingularityAtPitchNinetyDegrees) {
  // An Euler-angle base loses a rotation direction at pitch +-pi/2; the base-frame twist does
  // not: its three angular columns stay orthonormal there, at the identity and near pi, and the
  // Jacobian is the derivative on the manifold.
  const wbik::Model model = floatingBaseModel();
  wbik::Data data(model), scratch(model);
  Eigen::Matrix3Xd Jr(3, model.nv()), Jp(3, model.nv());
  std::mt19937 rng(103);
  const int hand = model.frameIndex("hand");
  const std::size_t uh = static_cast<std::size_t>(hand);
  std::vector<Eigen::Quaterniond> rotations;
  for (double pitch : {kPi / 2, -kPi / 2})
    for (double yaw : {0.0, 0.7})
      rotations.emplace_back(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Vector3d::UnitX()));
  rotations.push_back(Eigen::Quaterniond::Identity());
  rotations.emplace_back(Eigen::AngleAxisd(1e-9, Vector3d(1, 2, 3).normalized()));
  rotations.emplace_back(Eigen::AngleAxisd(kPi, Vector3d(1, -2, 0.5).normalized()));
  rotations.emplace_back(Eigen::AngleAxisd(kPi - 1e-9, Vector3d(0.3, 1, -2).normalized()));
  for (const Eigen::Quaterniond& r : rotations) {
    Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    setBaseRotation(model, q, r);
    wbik::forwardKinematics(model, data, q);
    const Matrix3d R0 = data.frame_pose[uh].linear();
    wbik::rotationJacobian(model, data, hand, Jr);
    wbik::pointJacobian(model, data, hand, Vector3d(0.05, -0.02, 0.1), Jp);
    const Eigen::MatrixXd fd = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& x) {
          wbik::forwardKinematics(model, scratch, x);
          Eigen::VectorXd out(6);
          out.head<3>() = rotationVector(scratch.frame_pose[uh].linear() * R0.transpose());
          out.tail<3>() = scratch.frame_pose[uh] * Vector3d(0.05, -0.02, 0.1);
          return out;
        },
        q);
    EXPECT_LT(maxAbs(Jr - fd.topRows(3)), kFiniteDifferenceTolerance);
    EXPECT_LT(maxAbs(Jp - fd.bottomRows(3)), kFiniteDifferenceTolerance);
    const Matrix3d angular = Jr.middleCols<3>(model.velocityIndex("free_wx"));
    EXPECT_LT(maxAbs(angular.transpose() * angular - Matrix3d::Identity()), 1e-12);
    // The base columns are the base frame's axes: the world orientation of the base link.
    const Matrix3d base = framePose(model, data, "torso").linear();
    EXPECT_LT(maxAbs(angular - base), 1e-12);
    const Matrix3d linear = Jp.middleCols<3>(model.velocityIndex("free_vx"));
    EXPECT_LT(maxAbs(linear - base), 1e-12);
  }
}

TEST(Jacobians, PlanarBaseWithSkewNormal) {
  expectJacobiansMatchFiniteDifferences(planarBaseModel(), 104);
}

TEST(Jacobians, PlanarHeelAndFloatingUpperBody) {
  expectJacobiansMatchFiniteDifferences(heelAndUpperBodyModel(), 105);
}

TEST(Jacobians, MimicJointsInAnotherBranchThanTheirMaster) {
  expectJacobiansMatchFiniteDifferences(MimicModel::build(), 106);
}

TEST(Jacobians, EveryJointTypeLoadedFromUrdf) {
  const wbik::Model model = wbik::loadUrdfString(kEveryJointTypeUrdf);
  ASSERT_EQ(model.nq(), 7 + 3 + 1 + 1 + 1);
  ASSERT_EQ(model.nv(), 6 + 3 + 1 + 1 + 1);
  expectJacobiansMatchFiniteDifferences(model, 107);
}

TEST(Jacobians, AsimoModel) {
  const wbik::Model& model = wbik_test::asimo();
  ASSERT_EQ(model.nq(), 21);
  expectJacobiansMatchFiniteDifferences(model, 110);
}

TEST(Jacobians, AsimoModelOnAnExtraFloatingRoot) {
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Floating;
  const wbik::Model model = wbik::loadUrdfFile(wbik_test::modelPath("asimo21.urdf"), options);
  ASSERT_EQ(model.nq(), 28);
  ASSERT_EQ(model.nv(), 27);
  expectJacobiansMatchFiniteDifferences(model, 111);
}

TEST(Jacobians, AsimoHandsDependOnlyOnTheirOwnArmAndTheTrunk) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::Data data(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
  std::mt19937 rng(112);
  for (int k = 0; k < 20; ++k) {
    wbik::forwardKinematics(model, data, wbik_test::randomConfiguration(model, rng));
    for (const char side : {'l', 'r'}) {
      const char other = side == 'l' ? 'r' : 'l';
      wbik::frameJacobian(model, data, model.frameIndex(std::string(1, side) + "_hand_ref"), J);
      for (int c = 0; c < model.nv(); ++c) {
        const std::string& dof = model.dofNames()[static_cast<std::size_t>(c)];
        const bool foreign = dof[0] == other || dof.rfind("head_", 0) == 0;
        if (foreign)
          EXPECT_TRUE((J.col(c).array() == 0.0).all()) << side << " hand, " << dof;
        else
          EXPECT_GT(J.col(c).norm(), 0.0) << side << " hand, " << dof;
      }
    }
  }
}

TEST(SplitPaths, OfBothHandsAreTheArmsAndTheTrunkThatTheyShare) {
  const wbik::Model& model = wbik_test::asimo();
  const int left = model.frameIndex("l_hand_ref"), right = model.frameIndex("r_hand_ref");
  const wbik::SplitPaths paths = wbik::splitPaths(model, left, right);
  auto path = [&](int frame) {
    std::set<int> joints;
    for (int j = model.frame(frame).parent_joint; j >= 0;
         j = model.parents()[static_cast<std::size_t>(j)])
      joints.insert(j);
    return joints;
  };
  auto joints = [](const wbik::JointPath& p) {
    std::set<int> out;
    for (const wbik::JointPath::Joint& joint : p.joints())
      out.insert(static_cast<int>(joint.joint));
    return out;
  };
  const std::set<int> first = joints(paths.first), second = joints(paths.second),
                      shared = joints(paths.shared);
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(second.empty());
  ASSERT_FALSE(shared.empty());
  std::set<int> left_path = first, right_path = second;
  left_path.insert(shared.begin(), shared.end());
  right_path.insert(shared.begin(), shared.end());
  EXPECT_EQ(left_path, path(left));
  EXPECT_EQ(right_path, path(right));
  for (int j : shared) {
    EXPECT_EQ(first.count(j), 0u);
    EXPECT_EQ(second.count(j), 0u);
  }
  for (int j : first)
    EXPECT_EQ(model.dofNames()[static_cast<std::size_t>(
                  model.jointDofs()[static_cast<std::size_t>(j)])][0],
              'l');
  for (int j : second)
    EXPECT_EQ(model.dofNames()[static_cast<std::size_t>(
                  model.jointDofs()[static_cast<std::size_t>(j)])][0],
              'r');
  // A frame with itself: every joint of its path is shared.
  const wbik::SplitPaths same = wbik::splitPaths(model, left, left);
  EXPECT_TRUE(same.first.empty() && same.second.empty());
  EXPECT_EQ(joints(same.shared), path(left));
}

TEST(JointPath, HoldsEachJointOfTheFramesPathWithItsColumnMultiplierAndType) {
  const wbik::Model mimic = MimicModel::build();
  for (const wbik::Model* model : {&wbik_test::asimo(), &mimic}) {
    wbik::Data data(*model);
    std::mt19937 rng(113);
    wbik::forwardKinematics(*model, data, wbik_test::randomConfiguration(*model, rng));
    Eigen::Matrix<double, 2, 3> D;
    D << 0.3, -0.2, 0.9, 0.1, 0.7, -0.4;
    for (int f = 0; f < model->numFrames(); ++f) {
      const wbik::JointPath path(*model, f);
      std::vector<std::size_t> expected;
      for (int j = model->frame(f).parent_joint; j >= 0;
           j = model->parents()[static_cast<std::size_t>(j)])
        expected.push_back(static_cast<std::size_t>(j));
      ASSERT_EQ(path.joints().size(), expected.size()) << model->frame(f).name;
      for (std::size_t k = 0; k < expected.size(); ++k) {
        const wbik::JointPath::Joint& joint = path.joints()[k];
        const std::size_t u = expected[k];
        EXPECT_EQ(joint.joint, u);
        EXPECT_EQ(joint.dof, model->jointDofs()[u]);
        EXPECT_EQ(joint.multiplier, model->mimicMultipliers()[u]);
        EXPECT_EQ(joint.revolute, model->jointTypes()[u] == wbik::ElementaryJointType::Revolute);
      }
      // The projected rotation Jacobian over the path is the frame version, bit for bit.
      Eigen::MatrixXd by_frame = Eigen::MatrixXd::Zero(2, model->nv()), by_path = by_frame;
      wbik::addProjectedRotationJacobian(*model, data, f, D, -0.5, by_frame);
      wbik::addProjectedRotationJacobian(data, path, D, -0.5, by_path);
      EXPECT_EQ(by_frame, by_path) << model->frame(f).name;
    }
  }
}

TEST(Jacobians, ColumnsFollowTheKinematicTreeOfTheMimicModel) {
  // Which coordinates move which frame, by inspection of MimicModel.
  const wbik::Model model = MimicModel::build();
  const int master = model.dofIndex("master"), a2 = model.dofIndex("a2j"),
            b1 = model.dofIndex("b1j");
  wbik::Data data(model);
  std::mt19937 rng(108);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
  for (int k = 0; k < 20; ++k) {
    wbik::forwardKinematics(model, data, wbik_test::randomConfiguration(model, rng));
    wbik::frameJacobian(model, data, model.frameIndex("a_tip"), J);
    EXPECT_GT(J.col(master).norm(), 0.0);
    EXPECT_GT(J.col(a2).norm(), 0.0);
    EXPECT_TRUE((J.col(b1).array() == 0.0).all());
    wbik::frameJacobian(model, data, model.frameIndex("b_tip"), J);
    EXPECT_GT(J.col(master).norm(), 0.0) << "the master drives the mimics in the other branch";
    EXPECT_GT(J.col(b1).norm(), 0.0);
    EXPECT_TRUE((J.col(a2).array() == 0.0).all());
    wbik::frameJacobian(model, data, model.frameIndex("base"), J);
    EXPECT_TRUE((J.array() == 0.0).all());
  }
}

TEST(ExpressInFrame, IsTheInverseRotationAppliedToEveryColumn) {
  std::mt19937 rng(109);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (int k = 0; k < 20; ++k) {
    const Matrix3d R = rpy(angle(rng), angle(rng), angle(rng));
    const Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Random(3, 7);
    Eigen::Matrix3Xd local = J;
    wbik::expressInFrame(R, local);
    for (int c = 0; c < 7; ++c)
      for (int r = 0; r < 3; ++r)
        EXPECT_NEAR(local(r, c), R.col(r).dot(J.col(c)), 1e-15);
  }
}

}  // namespace

// ---- KinematicSubset and forward kinematics over a subset ----

namespace {

/// The joints on the paths from `frames` to the root, by walking Model::parents() by hand;
/// ascending.
std::vector<int> jointsOnPathsToRoot(const wbik::Model& model, const std::vector<int>& frames) {
  std::set<int> joints;
  for (int f : frames) {
    if (f < 0) continue;
    for (int j = model.frames()[static_cast<std::size_t>(f)].parent_joint; j >= 0;
         j = model.parents()[static_cast<std::size_t>(j)])
      joints.insert(j);
  }
  return {joints.begin(), joints.end()};
}

/// `frames` without negative entries and duplicates, ascending.
std::vector<int> sortedFrames(const std::vector<int>& frames) {
  std::set<int> sorted;
  for (int f : frames)
    if (f >= 0) sorted.insert(f);
  return {sorted.begin(), sorted.end()};
}

std::vector<int> allIndices(int n) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i)
    v.push_back(i);
  return v;
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

bool isAllNaN(const Isometry3d& T) {
  return T.linear().array().isNaN().all() && T.translation().array().isNaN().all();
}

void expectValidSubset(const wbik::Model& model, const std::vector<int>& frames) {
  const wbik::KinematicSubset subset(model, frames);
  EXPECT_EQ(subset.frames(), sortedFrames(frames));
  EXPECT_EQ(subset.joints(), jointsOnPathsToRoot(model, frames));
  // Topological: every joint's parent is in the subset, before it.
  const std::vector<int>& joints = subset.joints();
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const int parent = model.parents()[static_cast<std::size_t>(joints[k])];
    if (parent < 0) continue;
    const auto it = std::find(joints.begin(), joints.end(), parent);
    EXPECT_TRUE(it != joints.end() && it < joints.begin() + static_cast<std::ptrdiff_t>(k))
        << "joint " << joints[k] << " before its parent " << parent;
  }
}

TEST(KinematicSubset, OfTheWholeModelHasEveryJointAndFrame) {
  for (const wbik::Model& model : {wbik_test::asimo(), MimicModel::build()}) {
    const wbik::KinematicSubset subset(model);
    EXPECT_EQ(subset.joints(), allIndices(model.numJoints()));
    EXPECT_EQ(subset.frames(), allIndices(model.numFrames()));
  }
}

TEST(KinematicSubset, HasTheFramesAndExactlyTheJointsOnTheirPathsToTheRoot) {
  const wbik::Model& model = wbik_test::asimo();
  const int bottle = model.frameIndex("bottle_tip"), glass = model.frameIndex("glass_orifice");
  const wbik::KinematicSubset pouring(model, {glass, bottle});
  EXPECT_EQ(pouring.frames(), (std::vector<int>{std::min(bottle, glass), std::max(bottle, glass)}));
  for (const char* arm_joint : {"l_shoulder_pitch", "l_elbow", "l_wrist", "r_shoulder_pitch",
                                "r_elbow", "r_wrist", "ub_pan", "heel_x"})
    EXPECT_TRUE(contains(pouring.joints(), model.jointIndex(arm_joint))) << arm_joint;
  for (const char* head_joint : {"head_pan", "head_tilt"})
    EXPECT_FALSE(contains(pouring.joints(), model.jointIndex(head_joint))) << head_joint;

  // Duplicates, the world (-1), unsorted lists; frames attached to the world; nothing at all.
  expectValidSubset(model, {bottle, glass});
  expectValidSubset(model, {glass, -1, bottle, bottle, -1, glass, glass});
  expectValidSubset(model, {model.frameIndex("head_camera")});
  expectValidSubset(model, {model.frameIndex(model.rootName())});
  expectValidSubset(model, {});
  expectValidSubset(model, {-1, -1});
  for (int f = 0; f < model.numFrames(); ++f)
    expectValidSubset(model, {f});
  expectValidSubset(model, allIndices(model.numFrames()));
  const wbik::KinematicSubset everything(model, allIndices(model.numFrames()));
  EXPECT_EQ(everything.joints(), allIndices(model.numJoints()))
      << "every joint of ASIMO moves some frame";

  std::mt19937 rng(201);
  std::uniform_int_distribution<int> count(0, 7), frame(-2, model.numFrames() - 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<int> frames(static_cast<std::size_t>(count(rng)));
    for (int& f : frames)
      f = frame(rng);
    expectValidSubset(model, frames);
  }

  const wbik::Model mimic = MimicModel::build();
  expectValidSubset(mimic, {mimic.frameIndex("a_tip")});
  expectValidSubset(mimic, {mimic.frameIndex("b_tip"), mimic.frameIndex("base")});
}

TEST(KinematicSubset, AFrameIndexPastTheModelThrows) {
  const wbik::Model& model = wbik_test::asimo();
  const int n = model.numFrames();
  EXPECT_THROW(wbik::KinematicSubset(model, {n}), std::out_of_range);
  EXPECT_THROW(wbik::KinematicSubset(model, {0, 1, n + 7}), std::out_of_range);
  EXPECT_THROW(wbik::KinematicSubset(model, {std::numeric_limits<int>::max()}), std::out_of_range);
  EXPECT_NO_THROW(wbik::KinematicSubset(model, {n - 1}));
}

/// Forward kinematics over the subset of `frames` into NaN-filled Data, at many random
/// configurations, against the full pass: the subset's poses and axes bit for bit, everything
/// else untouched, the joint positions complete.
void expectSubsetForwardKinematicsMatchesFullPass(const wbik::Model& model,
                                                  const std::vector<int>& frames, unsigned seed) {
  const wbik::KinematicSubset subset(model, frames);
  wbik::Data full(model), partial(model);
  wbik_test::fillWithNaN(partial);
  std::mt19937 rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, full, q);
    wbik::forwardKinematics(model, partial, q, subset);
    EXPECT_EQ(partial.joint_position, full.joint_position);
    for (int j = 0; j < model.numJoints(); ++j) {
      const std::size_t u = static_cast<std::size_t>(j);
      const bool revolute = model.jointTypes()[u] == wbik::ElementaryJointType::Revolute;
      EXPECT_EQ(contains(subset.revoluteJoints(), j), revolute && contains(subset.joints(), j));
      if (contains(subset.revoluteJoints(), j)) {
        EXPECT_EQ(partial.joint_sin[j], full.joint_sin[j]) << model.jointNames()[u];
        EXPECT_EQ(partial.joint_cos[j], full.joint_cos[j]) << model.jointNames()[u];
      } else {
        EXPECT_TRUE(std::isnan(partial.joint_sin[j]) && std::isnan(partial.joint_cos[j]))
            << model.jointNames()[u] << ": sine or cosine written";
      }
      if (contains(subset.joints(), j)) {
        ASSERT_TRUE(full.joint_pose[u].matrix().allFinite());
        EXPECT_EQ(partial.joint_pose[u].matrix(), full.joint_pose[u].matrix())
            << model.jointNames()[u];
        EXPECT_EQ(partial.joint_axis[u], full.joint_axis[u]) << model.jointNames()[u];
      } else {
        EXPECT_TRUE(isAllNaN(partial.joint_pose[u])) << model.jointNames()[u] << " was written";
        EXPECT_TRUE(partial.joint_axis[u].array().isNaN().all())
            << model.jointNames()[u] << " was written";
      }
    }
    for (int f = 0; f < model.numFrames(); ++f) {
      const std::size_t u = static_cast<std::size_t>(f);
      if (contains(subset.frames(), f)) {
        ASSERT_TRUE(full.frame_pose[u].matrix().allFinite());
        EXPECT_EQ(partial.frame_pose[u].matrix(), full.frame_pose[u].matrix())
            << model.frame(f).name;
      } else {
        EXPECT_TRUE(isAllNaN(partial.frame_pose[u])) << model.frame(f).name << " was written";
      }
    }
  }
}

TEST(ForwardKinematicsOnASubset, MatchesTheFullPassBitForBitOnAsimo) {
  const wbik::Model& model = wbik_test::asimo();
  const int bottle = model.frameIndex("bottle_tip"), glass = model.frameIndex("glass_orifice");
  expectSubsetForwardKinematicsMatchesFullPass(model, {bottle, glass}, 211);
  expectSubsetForwardKinematicsMatchesFullPass(model, {bottle}, 212);
  expectSubsetForwardKinematicsMatchesFullPass(
      model, {model.frameIndex("head_camera"), model.frameIndex("upper_body")}, 213);
  expectSubsetForwardKinematicsMatchesFullPass(model, {model.frameIndex(model.rootName())}, 214);
  expectSubsetForwardKinematicsMatchesFullPass(model, {}, 215);
  expectSubsetForwardKinematicsMatchesFullPass(model, allIndices(model.numFrames()), 216);
}

TEST(ForwardKinematicsOnASubset, MatchesTheFullPassWithMimicJointsInOtherBranches) {
  // The master of the mimics in branch b is in branch a: with only a_tip's joints updated, the
  // positions of b's mimic joints are still complete.
  const wbik::Model model = MimicModel::build();
  expectSubsetForwardKinematicsMatchesFullPass(model, {model.frameIndex("a_tip")}, 221);
  expectSubsetForwardKinematicsMatchesFullPass(model, {model.frameIndex("b_tip")}, 222);
}

TEST(ForwardKinematicsOnASubset, OfTheWholeModelIsTheFullPass) {
  const wbik::Model& model = wbik_test::asimo();
  const wbik::KinematicSubset subset(model);
  wbik::Data full(model), partial(model);
  wbik_test::fillWithNaN(partial);
  std::mt19937 rng(231);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, full, q);
    wbik::forwardKinematics(model, partial, q, subset);
    EXPECT_EQ(partial.joint_position, full.joint_position);
    for (std::size_t j = 0; j < full.joint_pose.size(); ++j) {
      EXPECT_EQ(partial.joint_pose[j].matrix(), full.joint_pose[j].matrix());
      EXPECT_EQ(partial.joint_axis[j], full.joint_axis[j]);
    }
    for (std::size_t f = 0; f < full.frame_pose.size(); ++f)
      EXPECT_EQ(partial.frame_pose[f].matrix(), full.frame_pose[f].matrix());
  }
}

TEST(ForwardKinematics, SinesAndCosinesAreThoseOfTheRevoluteJointsOnly) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::Data data(model);
  std::mt19937 rng(241);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::forwardKinematics(model, data, q);
    for (int j = 0; j < model.numJoints(); ++j) {
      if (model.jointTypes()[static_cast<std::size_t>(j)] == wbik::ElementaryJointType::Revolute) {
        EXPECT_NEAR(data.joint_sin[j], std::sin(data.joint_position[j]), 4.5e-16) << j;
        EXPECT_NEAR(data.joint_cos[j], std::cos(data.joint_position[j]), 4.5e-16) << j;
      } else {
        EXPECT_EQ(data.joint_sin[j], 0.0) << j;  // as Data was built: prismatic joints need none
        EXPECT_EQ(data.joint_cos[j], 1.0) << j;
      }
    }
  }
}

TEST(Kinematics, AModelWithoutCoordinatesHasEmptyJacobians) {
  // Blocks of a 6 x 0 Jacobian would offset a null pointer (found by fuzz_urdf under UBSan).
  wbik::ModelBuilder builder;
  builder.addLink({"base"});
  builder.addFrame("tool", "base", Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.0, 0.0)));
  const wbik::Model model = builder.build();
  ASSERT_EQ(model.nv(), 0);
  wbik::Data data(model);
  ASSERT_TRUE(wbik::forwardKinematics(model, data, Eigen::VectorXd(0)));
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 0);
  for (int f = -1; f < model.numFrames(); ++f)
    EXPECT_TRUE(wbik::frameJacobian(model, data, f, J)) << "frame " << f;
  EXPECT_FALSE(wbik::frameJacobian(model, data, model.numFrames(), J));
}

}  // namespace
