// The URDF loader: every joint type, limits, inertials, the root-joint option, every error case,
// and the real-robot corpus in ../shared/urdf.

#include <gtest/gtest.h>

#include <console_bridge/console.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define WBIK_TEST_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define WBIK_TEST_LSAN 1
#endif
#endif
#ifndef WBIK_TEST_LSAN
#define WBIK_TEST_LSAN 0
#endif
#if WBIK_TEST_LSAN
#include <sanitizer/lsan_interface.h>
#endif

#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/urdf.hpp"

namespace {

// Allocations made while one lives are not reported as leaks by LeakSanitizer.
struct LeakCheckPause {
  LeakCheckPause() {
#if WBIK_TEST_LSAN
    __lsan_disable();
#endif
  }
  ~LeakCheckPause() {
#if WBIK_TEST_LSAN
    __lsan_enable();
#endif
  }
  LeakCheckPause(const LeakCheckPause&) = delete;
  LeakCheckPause& operator=(const LeakCheckPause&) = delete;
};

constexpr double kPi = 3.14159265358979323846;
const double kInf = std::numeric_limits<double>::infinity();

std::string robot(const std::string& body) {
  return "<robot name=\"test\">" + body + "</robot>";
}

std::string link(const std::string& name) {
  return "<link name=\"" + name + "\"/>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& inner = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/>" + inner + "</joint>";
}

std::string limit(double lower, double upper, double velocity) {
  return "<limit lower=\"" + std::to_string(lower) + "\" upper=\"" + std::to_string(upper) +
         "\" effort=\"10\" velocity=\"" + std::to_string(velocity) + "\"/>";
}

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>";

// Links a, b and one joint a -> b.
std::string oneJoint(const std::string& type, const std::string& inner) {
  return robot(link("a") + link("b") + joint("j", type, "a", "b", inner));
}

// URDF rpy: extrinsic roll about x, pitch about y, yaw about z.
Eigen::Matrix3d rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d pose(const Eigen::Vector3d& t, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

// The message of the ModelError that `f` throws; a test failure if it throws nothing or
// anything else.
std::string modelErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const wbik::ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected wbik::ModelError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected wbik::ModelError, nothing was thrown";
  return {};
}

std::string loadError(const std::string& xml) {
  return modelErrorOf([&] { wbik::loadUrdfString(xml); });
}

std::string buildError(const wbik::ModelSpec& spec) {
  return modelErrorOf([&] { wbik::ModelBuilder(spec).build(); });
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "message: " << (text)

wbik::JointSpec& jointNamed(wbik::ModelSpec& spec, const std::string& name) {
  for (wbik::JointSpec& j : spec.joints)
    if (j.name == name) return j;
  throw std::logic_error("no joint " + name);
}

wbik::LinkSpec& linkNamed(wbik::ModelSpec& spec, const std::string& name) {
  for (wbik::LinkSpec& l : spec.links)
    if (l.name == name) return l;
  throw std::logic_error("no link " + name);
}

Eigen::Isometry3d framePose(const wbik::Model& model, const Eigen::VectorXd& q,
                            const std::string& frame) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  return data.frame_pose[static_cast<std::size_t>(model.frameIndex(frame))];
}

void expectPoseNear(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                    double tolerance) {
  EXPECT_LT((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), tolerance)
      << "actual:\n"
      << actual.matrix() << "\nexpected:\n"
      << expected.matrix();
}

// ---------------------------------------------------------------------------------------------
// Joint types

TEST(UrdfJoints, RevoluteHasLimitsVelocityMiddleZeroPointAndItsOrigin) {
  const wbik::Model model = wbik::loadUrdfString(
      oneJoint("revolute",
               "<origin xyz=\"0.1 -0.2 0.3\" rpy=\"0.4 -0.5 0.6\"/><axis xyz=\"0 0 "
               "2\"/><limit lower=\"-0.5\" upper=\"1.5\" effort=\"3\" velocity=\"2.5\"/>"));
  ASSERT_EQ(model.nq(), 1);
  ASSERT_EQ(model.nv(), 1);
  ASSERT_EQ(model.numJoints(), 1);
  EXPECT_EQ(model.dofNames(), std::vector<std::string>{"j"});
  EXPECT_EQ(model.jointNames(), std::vector<std::string>{"j"});
  EXPECT_EQ(model.jointTypes()[0], wbik::ElementaryJointType::Revolute);
  EXPECT_TRUE(model.bounded()[0]);
  EXPECT_DOUBLE_EQ(model.lowerLimits()[0], -0.5);
  EXPECT_DOUBLE_EQ(model.upperLimits()[0], 1.5);
  EXPECT_DOUBLE_EQ(model.velocityLimits()[0], 2.5);
  EXPECT_DOUBLE_EQ(model.zeroPoints()[0], 0.5);
  EXPECT_NEAR((model.axes()[0] - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_EQ(model.rootName(), "a");

  const Eigen::Isometry3d origin = pose({0.1, -0.2, 0.3}, rpy(0.4, -0.5, 0.6));
  const double q = 0.7;
  expectPoseNear(framePose(model, Eigen::VectorXd::Constant(1, q), "b"),
                 origin * Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()), 1e-14);
}

TEST(UrdfJoints, NonUnitAxesAreNormalised) {
  const wbik::Model model =
      wbik::loadUrdfString(oneJoint("revolute", "<axis xyz=\"1 1 0\"/>" + kLimit));
  const Eigen::Vector3d expected = Eigen::Vector3d(1, 1, 0) / std::sqrt(2.0);
  EXPECT_NEAR((model.axes()[0] - expected).norm(), 0.0, 1e-15);
  const double q = -0.8;
  expectPoseNear(framePose(model, Eigen::VectorXd::Constant(1, q), "b"),
                 Eigen::Isometry3d(Eigen::AngleAxisd(q, expected)), 1e-14);
}

TEST(UrdfJoints, ContinuousIsUnboundedAndIgnoresPositionLimits) {
  const wbik::Model plain = wbik::loadUrdfString(oneJoint("continuous", "<axis xyz=\"0 1 0\"/>"));
  ASSERT_EQ(plain.nq(), 1);
  EXPECT_FALSE(plain.bounded()[0]);
  EXPECT_EQ(plain.lowerLimits()[0], -kInf);
  EXPECT_EQ(plain.upperLimits()[0], kInf);
  EXPECT_EQ(plain.velocityLimits()[0], kInf);
  EXPECT_EQ(plain.zeroPoints()[0], 0.0);

  // A continuous joint with a <limit>: the velocity counts, lower/upper do not.
  const wbik::Model limited = wbik::loadUrdfString(
      oneJoint("continuous", "<limit lower=\"0.2\" upper=\"0.3\" effort=\"1\" velocity=\"4\"/>"));
  EXPECT_FALSE(limited.bounded()[0]);
  EXPECT_EQ(limited.lowerLimits()[0], -kInf);
  EXPECT_EQ(limited.upperLimits()[0], kInf);
  EXPECT_DOUBLE_EQ(limited.velocityLimits()[0], 4.0);
  EXPECT_EQ(limited.zeroPoints()[0], 0.0);
  const double q = 5.0;  // far outside the ignored [0.2, 0.3]
  expectPoseNear(framePose(limited, Eigen::VectorXd::Constant(1, q), "b"),
                 Eigen::Isometry3d(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitX())), 1e-14);
}

TEST(UrdfJoints, PrismaticMovesAlongItsNormalisedAxis) {
  const wbik::Model model = wbik::loadUrdfString(oneJoint(
      "prismatic", "<origin xyz=\"1 0 0\" rpy=\"0 0 1.5707963267948966\"/><axis xyz=\"0 3 4\"/>" +
                       limit(-0.1, 0.3, 0.5)));
  ASSERT_EQ(model.nq(), 1);
  EXPECT_EQ(model.jointTypes()[0], wbik::ElementaryJointType::Prismatic);
  EXPECT_DOUBLE_EQ(model.zeroPoints()[0], 0.1);
  EXPECT_DOUBLE_EQ(model.velocityLimits()[0], 0.5);
  EXPECT_NEAR((model.axes()[0] - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0.0, 1e-15);
  // The axis is in the joint frame, which is the origin rotated by 90 degrees about z.
  const Eigen::Isometry3d b = framePose(model, Eigen::VectorXd::Constant(1, 0.25), "b");
  EXPECT_NEAR((b.translation() - Eigen::Vector3d(1 - 0.25 * 0.6, 0, 0.25 * 0.8)).norm(), 0.0,
              1e-14);
  EXPECT_NEAR((b.linear() - rpy(0, 0, kPi / 2)).norm(), 0.0, 1e-14);
}

TEST(UrdfJoints, FixedJointsAreFoldedIntoFramePlacements) {
  const std::string xml = robot(
      link("a") + link("b") + link("c") + link("d") +
      joint("j", "revolute", "a", "b", "<origin xyz=\"0 0 1\"/><axis xyz=\"0 0 1\"/>" + kLimit) +
      joint("f1", "fixed", "b", "c", "<origin xyz=\"0.5 0 0\" rpy=\"0.1 0 0\"/>") +
      joint("f2", "fixed", "c", "d", "<origin xyz=\"0 0.2 0\"/><axis xyz=\"0 0 0\"/>"));
  const wbik::Model model = wbik::loadUrdfString(xml);
  ASSERT_EQ(model.nq(), 1);
  ASSERT_EQ(model.numJoints(), 1);
  ASSERT_EQ(model.numFrames(), 4);
  const wbik::Frame& d = model.frame(model.frameIndex("d"));
  EXPECT_EQ(d.type, wbik::FrameType::Body);
  EXPECT_EQ(d.parent_joint, 0);
  const Eigen::Isometry3d c_in_b = pose({0.5, 0, 0}, rpy(0.1, 0, 0));
  expectPoseNear(d.placement, c_in_b * pose({0, 0.2, 0}, Eigen::Matrix3d::Identity()), 1e-15);
  const double q = 0.3;
  expectPoseNear(framePose(model, Eigen::VectorXd::Constant(1, q), "d"),
                 pose({0, 0, 1}, Eigen::Matrix3d::Identity()) *
                     Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()) * d.placement,
                 1e-14);
}

TEST(UrdfJoints, FloatingIsAPositionAndAUnitQuaternionWithABodyFrameTwist) {
  const wbik::Model model = wbik::loadUrdfString(
      oneJoint("floating",
               "<origin xyz=\"0.1 0.2 0.3\" rpy=\"0.3 0.2 0.1\"/><limit effort=\"1\" "
               "velocity=\"7\"/>"));
  ASSERT_EQ(model.nq(), 7);
  ASSERT_EQ(model.nv(), 6);
  EXPECT_EQ(model.dofNames(),
            (std::vector<std::string>{"j_x", "j_y", "j_z", "j_qx", "j_qy", "j_qz", "j_qw"}));
  EXPECT_EQ(model.velocityNames(),
            (std::vector<std::string>{"j_vx", "j_vy", "j_vz", "j_wx", "j_wy", "j_wz"}));
  for (int i = 0; i < 7; ++i) {
    EXPECT_FALSE(model.bounded()[static_cast<std::size_t>(i)]);
    EXPECT_EQ(model.lowerLimits()[i], -kInf);
    EXPECT_EQ(model.upperLimits()[i], kInf);
    EXPECT_EQ(model.zeroPoints()[i], i == 6 ? 1.0 : 0.0);
  }
  for (int i = 0; i < 6; ++i)
    EXPECT_DOUBLE_EQ(model.velocityLimits()[i], 7.0);
  Eigen::VectorXd q(7);
  const Eigen::Quaterniond r(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()));
  q << 0.5, -0.4, 1.2, r.x(), r.y(), r.z(), r.w();
  const Eigen::Isometry3d origin = pose({0.1, 0.2, 0.3}, rpy(0.3, 0.2, 0.1));
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = q.head<3>();
  base.linear() = r.toRotationMatrix();
  expectPoseNear(framePose(model, q, "b"), origin * base, 1e-14);
}

TEST(UrdfJoints, PlanarExpandsToTwoTranslationsInThePlaneAndARotationAboutItsNormal) {
  for (const Eigen::Vector3d& normal :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(1, -2, 0.5)}) {
    SCOPED_TRACE(normal.transpose());
    const std::string axis = "<axis xyz=\"" + std::to_string(normal.x()) + " " +
                             std::to_string(normal.y()) + " " + std::to_string(normal.z()) + "\"/>";
    const wbik::Model model = wbik::loadUrdfString(
        oneJoint("planar", "<origin xyz=\"0 0 0.4\" rpy=\"0.2 0 0\"/>" + axis));
    ASSERT_EQ(model.nq(), 3);
    EXPECT_EQ(model.dofNames(), (std::vector<std::string>{"j_tx", "j_ty", "j_rz"}));
    for (int i = 0; i < 3; ++i)
      EXPECT_FALSE(model.bounded()[static_cast<std::size_t>(i)]);
    const Eigen::Vector3d n = normal.normalized();
    const Eigen::Vector3d& u = model.axes()[0];
    const Eigen::Vector3d& v = model.axes()[1];
    EXPECT_NEAR(u.norm(), 1.0, 1e-15);
    EXPECT_NEAR(v.norm(), 1.0, 1e-15);
    EXPECT_NEAR(u.dot(n), 0.0, 1e-15);
    EXPECT_NEAR(v.dot(n), 0.0, 1e-15);
    EXPECT_NEAR((u.cross(v) - n).norm(), 0.0, 1e-15);
    EXPECT_NEAR((model.axes()[2] - n).norm(), 0.0, 1e-15);

    const Eigen::Vector3d q(0.3, -0.6, 1.1);
    const Eigen::Isometry3d origin = pose({0, 0, 0.4}, rpy(0.2, 0, 0));
    expectPoseNear(
        framePose(model, q, "b"),
        origin * pose(q[0] * u + q[1] * v, Eigen::AngleAxisd(q[2], n).toRotationMatrix()), 1e-14);
  }
}

TEST(UrdfJoints, MimicDefaultsToMultiplierOneAndOffsetZero) {
  const std::string xml =
      robot(link("a") + link("b") + link("c") + joint("master", "prismatic", "a", "b", kLimit) +
            joint("follower", "prismatic", "a", "c", kLimit + "<mimic joint=\"master\"/>"));
  const wbik::Model model = wbik::loadUrdfString(xml);
  ASSERT_EQ(model.nq(), 1);
  ASSERT_EQ(model.numJoints(), 2);
  EXPECT_EQ(model.dofNames(), std::vector<std::string>{"master"});
  const int follower = model.jointIndex("follower");
  const int master = model.jointIndex("master");
  EXPECT_EQ(model.jointDofs()[static_cast<std::size_t>(follower)], 0);
  EXPECT_EQ(model.jointDofs()[static_cast<std::size_t>(master)], 0);
  EXPECT_EQ(model.mimicMultipliers()[static_cast<std::size_t>(follower)], 1.0);
  EXPECT_EQ(model.mimicOffsets()[static_cast<std::size_t>(follower)], 0.0);
  EXPECT_FALSE(model.hasDof("follower"));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.4);
  EXPECT_NEAR((framePose(model, q, "c").translation() - Eigen::Vector3d(0.4, 0, 0)).norm(), 0.0,
              1e-15);
}

TEST(UrdfJoints, MimicChainsComposeMultipliersAndOffsets) {
  // c = 2 a + 0.1, d = -3 c + 0.5 = -6 a + 0.2; the chain is declared out of order on purpose.
  const std::string xml =
      robot(link("base") + link("la") + link("lc") + link("ld") +
            joint("d", "revolute", "base", "ld",
                  "<limit lower=\"-9\" upper=\"9\" effort=\"1\" velocity=\"1\"/>"
                  "<mimic joint=\"c\" multiplier=\"-3\" offset=\"0.5\"/>") +
            joint("a", "revolute", "base", "la", kLimit) +
            joint("c", "revolute", "base", "lc",
                  "<limit lower=\"-9\" upper=\"9\" effort=\"1\" velocity=\"1\"/>"
                  "<mimic joint=\"a\" multiplier=\"2\" offset=\"0.1\"/>"));
  const wbik::Model model = wbik::loadUrdfString(xml);
  ASSERT_EQ(model.nq(), 1);
  EXPECT_EQ(model.dofNames(), std::vector<std::string>{"a"});
  const auto c = static_cast<std::size_t>(model.jointIndex("c"));
  const auto d = static_cast<std::size_t>(model.jointIndex("d"));
  EXPECT_DOUBLE_EQ(model.mimicMultipliers()[c], 2.0);
  EXPECT_DOUBLE_EQ(model.mimicOffsets()[c], 0.1);
  EXPECT_DOUBLE_EQ(model.mimicMultipliers()[d], -6.0);
  EXPECT_DOUBLE_EQ(model.mimicOffsets()[d], 0.2);

  wbik::Data data(model);
  const double qa = 0.35;
  wbik::forwardKinematics(model, data, Eigen::VectorXd::Constant(1, qa));
  EXPECT_NEAR(data.joint_position[static_cast<Eigen::Index>(c)], 2 * qa + 0.1, 1e-15);
  EXPECT_NEAR(data.joint_position[static_cast<Eigen::Index>(d)], -3 * (2 * qa + 0.1) + 0.5, 1e-15);
  expectPoseNear(data.frame_pose[static_cast<std::size_t>(model.frameIndex("ld"))],
                 Eigen::Isometry3d(Eigen::AngleAxisd(-6 * qa + 0.2, Eigen::Vector3d::UnitX())),
                 1e-14);
}

TEST(UrdfJoints, MimicOfAnotherJointTypeUsesTheSameLinearMap) {
  // A prismatic joint following a revolute one: metres = multiplier * radians + offset.
  const std::string xml =
      robot(link("a") + link("b") + link("c") + joint("turn", "continuous", "a", "b") +
            joint("slide", "prismatic", "a", "c",
                  "<axis xyz=\"0 0 1\"/>" + kLimit +
                      "<mimic joint=\"turn\" multiplier=\"0.01\" offset=\"-0.02\"/>"));
  const wbik::Model model = wbik::loadUrdfString(xml);
  ASSERT_EQ(model.nq(), 1);
  const double q = 3.0;
  EXPECT_NEAR((framePose(model, Eigen::VectorXd::Constant(1, q), "c").translation() -
               Eigen::Vector3d(0, 0, 0.01 * q - 0.02))
                  .norm(),
              0.0, 1e-15);
  // The follower's own limits are not the model's: it has no coordinate.
  EXPECT_FALSE(model.bounded()[0]);
}

TEST(UrdfJoints, MimicJacobianColumnsMatchFiniteDifferences) {
  const std::string xml =
      robot(link("a") + link("b") + link("c") + link("d") +
            joint("j1", "revolute", "a", "b", "<axis xyz=\"0 0 1\"/>" + kLimit) +
            joint("j2", "revolute", "b", "c",
                  "<origin xyz=\"0.4 0 0\"/><axis xyz=\"0 1 1\"/>" + kLimit +
                      "<mimic joint=\"j1\" multiplier=\"-1.5\" offset=\"0.2\"/>") +
            joint("j3", "prismatic", "c", "d", "<origin xyz=\"0.3 0 0\"/>" + kLimit));
  const wbik::Model model = wbik::loadUrdfString(xml);
  ASSERT_EQ(model.nq(), 2);
  std::mt19937 rng(7);
  const int tip = model.frameIndex("d");
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    wbik::Data data(model);
    wbik::forwardKinematics(model, data, q);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
    wbik::frameJacobian(model, data, tip, J);
    const Eigen::MatrixXd numeric = wbik_test::finiteDifferenceJacobian(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          wbik::Data d(model);
          wbik::forwardKinematics(model, d, x);
          return d.frame_pose[static_cast<std::size_t>(tip)].translation();
        },
        q);
    EXPECT_LT((J.topRows<3>() - numeric).cwiseAbs().maxCoeff(), 1e-6);
    // The rotation of d is about z by q1 then about (0,1,1)/sqrt2 by -1.5 q1 + 0.2.
    const Eigen::Vector3d w =
        Eigen::Vector3d::UnitZ() +
        -1.5 * data.joint_axis[static_cast<std::size_t>(model.jointIndex("j2"))];
    EXPECT_LT((J.col(0).tail<3>() - w).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT(J.col(1).tail<3>().norm(), 1e-15);
  }
}

TEST(UrdfJoints, VelocityZeroMeansNoVelocityLimit) {
  const wbik::Model model = wbik::loadUrdfString(
      oneJoint("revolute", "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/>"));
  EXPECT_EQ(model.velocityLimits()[0], kInf);
}

// ---------------------------------------------------------------------------------------------
// Links, inertials, options

TEST(UrdfLinks, InertialsAreExpressedInTheLinkFrame) {
  const double r = 0.3, p = -0.7, y = 1.1;
  const std::string xml = robot(
      "<link name=\"a\"><inertial><origin xyz=\"0.1 0.2 -0.3\" rpy=\"" + std::to_string(r) + " " +
      std::to_string(p) + " " + std::to_string(y) +
      "\"/><mass value=\"2.5\"/>"
      "<inertia ixx=\"1\" ixy=\"0.1\" ixz=\"-0.2\" iyy=\"2\" iyz=\"0.3\" izz=\"3\"/></inertial>"
      "</link>" +
      "<link name=\"b\"><inertial><mass value=\"1.5\"/>"
      "<inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.2\" iyz=\"0\" izz=\"0.3\"/></inertial>"
      "</link>" +
      link("c") + joint("j", "fixed", "a", "b") + joint("k", "fixed", "a", "c"));
  const wbik::Model model = wbik::loadUrdfString(xml);
  const wbik::Frame& a = model.frame(model.frameIndex("a"));
  EXPECT_DOUBLE_EQ(a.mass, 2.5);
  EXPECT_NEAR((a.center_of_mass - Eigen::Vector3d(0.1, 0.2, -0.3)).norm(), 0.0, 1e-15);
  Eigen::Matrix3d I;
  I << 1, 0.1, -0.2, 0.1, 2, 0.3, -0.2, 0.3, 3;
  const Eigen::Matrix3d R =
      rpy(std::stod(std::to_string(r)), std::stod(std::to_string(p)), std::stod(std::to_string(y)));
  EXPECT_LT((a.inertia - R * I * R.transpose()).cwiseAbs().maxCoeff(), 1e-14);
  // A rotation keeps the principal moments.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> original(I), rotated(a.inertia);
  EXPECT_LT((original.eigenvalues() - rotated.eigenvalues()).cwiseAbs().maxCoeff(), 1e-13);

  const wbik::Frame& b = model.frame(model.frameIndex("b"));
  EXPECT_DOUBLE_EQ(b.mass, 1.5);
  EXPECT_EQ(b.center_of_mass, Eigen::Vector3d::Zero());
  EXPECT_EQ(b.inertia, Eigen::Vector3d(0.1, 0.2, 0.3).asDiagonal().toDenseMatrix());
  const wbik::Frame& c = model.frame(model.frameIndex("c"));
  EXPECT_EQ(c.mass, 0.0);
  EXPECT_EQ(c.inertia, Eigen::Matrix3d::Zero());
  EXPECT_DOUBLE_EQ(model.totalMass(), 4.0);
}

TEST(UrdfLinks, QuarterTurnSwapsPrincipalMoments) {
  const wbik::Model model = wbik::loadUrdfString(robot(
      "<link name=\"a\"><inertial><origin rpy=\"0 0 1.5707963267948966\"/><mass value=\"1\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>"));
  EXPECT_LT((model.frame(0).inertia - Eigen::Vector3d(2, 1, 3).asDiagonal().toDenseMatrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-14);
}

TEST(UrdfOptions, FloatingRootJointAddsAWorldLink) {
  const std::string xml = oneJoint("revolute", kLimit);
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Floating;
  const wbik::Model model = wbik::loadUrdfString(xml, options);
  ASSERT_EQ(model.nq(), 8);
  ASSERT_EQ(model.nv(), 7);
  EXPECT_EQ(model.rootName(), "world");
  EXPECT_EQ(model.frameIndex("world"), 0);
  EXPECT_EQ(model.dofNames(), (std::vector<std::string>{
                                  "root_joint_x", "root_joint_y", "root_joint_z", "root_joint_qx",
                                  "root_joint_qy", "root_joint_qz", "root_joint_qw", "j"}));
  EXPECT_EQ(model.velocityNames(),
            (std::vector<std::string>{"root_joint_vx", "root_joint_vy", "root_joint_vz",
                                      "root_joint_wx", "root_joint_wy", "root_joint_wz", "j"}));
  const Eigen::Quaterniond r(rpy(0.3, 0.2, 0.1));
  Eigen::VectorXd q(8);
  q << 1, 2, 3, r.x(), r.y(), r.z(), r.w(), 0;
  expectPoseNear(framePose(model, q, "a"), pose({1, 2, 3}, rpy(0.3, 0.2, 0.1)), 1e-14);
}

TEST(UrdfOptions, PlanarRootJointUsesTheGivenNormalAndName) {
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Planar;
  options.root_joint_name = "base";
  options.planar_normal = Eigen::Vector3d(0, 0, 5);
  const wbik::Model model = wbik::loadUrdfString(oneJoint("revolute", kLimit), options);
  ASSERT_EQ(model.nq(), 4);
  EXPECT_EQ(model.rootName(), "world");
  EXPECT_EQ(model.dofNames(), (std::vector<std::string>{"base_tx", "base_ty", "base_rz", "j"}));
  EXPECT_NEAR((model.axes()[2] - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
}

TEST(UrdfOptions, RootJointAvoidsAnExistingWorldLink) {
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Floating;
  const wbik::Model model = wbik::loadUrdfString(
      robot(link("world") + link("b") + joint("j", "fixed", "world", "b")), options);
  EXPECT_EQ(model.rootName(), "world_root");
  EXPECT_EQ(model.frame(model.frameIndex("world")).parent_joint, 5);
}

TEST(UrdfOptions, NoRootJointKeepsTheUrdfRoot) {
  const wbik::Model model = wbik::loadUrdfString(oneJoint("revolute", kLimit));
  EXPECT_EQ(model.rootName(), "a");
  EXPECT_FALSE(model.hasFrame("world"));
}

TEST(UrdfOptions, ZeroPointsCanBeOverriddenInsideTheLimits) {
  const std::string xml = oneJoint("revolute", kLimit);
  wbik::ModelSpec spec = wbik::parseUrdfString(xml);
  spec.zero_points.emplace_back("j", 0.75);
  EXPECT_DOUBLE_EQ(wbik::ModelBuilder(spec).build().zeroPoints()[0], 0.75);
  const wbik::Model model =
      wbik::ModelBuilder(wbik::loadUrdfString(xml)).setZeroPoint("j", -1.0).build();
  EXPECT_DOUBLE_EQ(model.zeroPoints()[0], -1.0);
}

TEST(UrdfOptions, FramesCanBeAddedToALoadedModel) {
  const wbik::Model model =
      wbik::ModelBuilder(wbik::loadUrdfString(oneJoint("revolute", kLimit)))
          .addFrame("tip", "b", pose({0, 0, 0.5}, Eigen::Matrix3d::Identity()))
          .build();
  const wbik::Frame& tip = model.frame(model.frameIndex("tip"));
  EXPECT_EQ(tip.type, wbik::FrameType::Operational);
  EXPECT_EQ(tip.parent_joint, 0);
}

TEST(UrdfLoading, IgnoresMeshesTransmissionsAndExtensionTags) {
  const std::string xml =
      "<robot name=\"r\" xmlns:drake=\"http://drake.mit.edu\">"
      "<material name=\"grey\"><color rgba=\"0.5 0.5 0.5 1\"/></material>"
      "<link name=\"a\"><visual><geometry><mesh filename=\"package://nowhere/a.dae\"/></geometry>"
      "<material name=\"grey\"/></visual><collision><geometry><box size=\"1 1 1\"/></geometry>"
      "</collision></link><link name=\"b\"/>" +
      joint("j", "revolute", "a", "b",
            kLimit +
                "<dynamics damping=\"1\"/><safety_controller k_velocity=\"1\"/>"
                "<drake:gear_ratio value=\"100\"/>") +
      "<transmission name=\"t\"><type>SimpleTransmission</type><joint name=\"j\"/></transmission>"
      "<gazebo reference=\"a\"><material>Gazebo/Grey</material></gazebo>"
      "<mujoco><compiler meshdir=\"m\"/></mujoco></robot>";
  const wbik::Model model = wbik::loadUrdfString(xml);
  EXPECT_EQ(model.nq(), 1);
  EXPECT_EQ(model.numFrames(), 2);
}

TEST(UrdfLoading, LongChainsDoNotExhaustTheStack) {
  const int n = 20000;
  std::string body = link("l0");
  for (int i = 0; i < n; ++i) {
    const std::string l = "l" + std::to_string(i + 1);
    body += link(l) + joint("j" + std::to_string(i), "revolute", "l" + std::to_string(i), l,
                            "<origin xyz=\"0 0 0.001\"/>" + kLimit);
  }
  const wbik::Model model = wbik::loadUrdfString(robot(body));
  ASSERT_EQ(model.nq(), n);
  const Eigen::Isometry3d tip = framePose(model, Eigen::VectorXd::Zero(n), "l" + std::to_string(n));
  EXPECT_NEAR(tip.translation().z(), 0.001 * n, 1e-9);
}

TEST(UrdfLoading, FileAndStringGiveTheSameModel) {
  const std::string xml = oneJoint("revolute", kLimit);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "wbik_test_urdf_same.urdf";
  std::ofstream(path) << xml;
  const wbik::Model from_file = wbik::loadUrdfFile(path.string());
  std::filesystem::remove(path);
  const wbik::Model from_string = wbik::loadUrdfString(xml);
  EXPECT_EQ(from_file.dofNames(), from_string.dofNames());
  EXPECT_EQ(from_file.frameNames(), from_string.frameNames());
  EXPECT_EQ(from_file.spec().source, path.string());
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(UrdfErrors, MissingFileOrDirectoryNamesThePath) {
  const std::string missing = "/nonexistent/dir/robot.urdf";
  const std::string message = modelErrorOf([&] { wbik::loadUrdfFile(missing); });
  EXPECT_CONTAINS(message, missing);
  EXPECT_CONTAINS(message, "no such file");
  const std::string directory = std::filesystem::temp_directory_path().string();
  const std::string dir_message = modelErrorOf([&] { wbik::loadUrdfFile(directory); });
  EXPECT_CONTAINS(dir_message, directory);
  EXPECT_CONTAINS(dir_message, "directory");
}

TEST(UrdfErrors, MalformedXmlNamesTheFile) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "wbik_test_urdf_malformed.urdf";
  std::ofstream(path) << "<robot name=\"r\"><link name=\"a\"></robot>";
  const std::string message = modelErrorOf([&] { wbik::loadUrdfFile(path.string()); });
  std::filesystem::remove(path);
  EXPECT_CONTAINS(message, path.string());
  EXPECT_CONTAINS(message, "not a valid URDF");
  EXPECT_CONTAINS(message, "end tag");  // tinyxml2's own diagnosis, passed on

  EXPECT_CONTAINS(loadError(""), "empty");
  EXPECT_CONTAINS(loadError("<robot name=\"r\"><link name=\"a\"/>"), "not a valid URDF");
  EXPECT_CONTAINS(loadError("<model><link name=\"a\"/></model>"), "'robot' element");
  EXPECT_CONTAINS(loadError(robot("")), "No link elements");
}

TEST(UrdfErrors, UrdfdomRejectionsCarryItsReason) {
  const std::string no_limits = loadError(oneJoint("revolute", ""));
  EXPECT_CONTAINS(no_limits, "<urdf string>");
  EXPECT_CONTAINS(no_limits, "[j]");
  EXPECT_CONTAINS(no_limits, "does not specify limits");
  EXPECT_CONTAINS(loadError(oneJoint("ball", "")), "no known type [ball]");
  EXPECT_CONTAINS(loadError(robot(link("a") + joint("j", "fixed", "a", "ghost"))), "ghost");
  EXPECT_CONTAINS(loadError(oneJoint(
                      "revolute", "<limit lower=\"x\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
                  "lower value (x)");
  EXPECT_CONTAINS(loadError(oneJoint("revolute", kLimit + "<axis xyz=\"1 0\"/>")), "3 expected");
}

TEST(UrdfErrors, UrdfdomMessagesGoIntoTheExceptionNotToStderr) {
  testing::internal::CaptureStderr();
  const std::string message = loadError(oneJoint("revolute", ""));
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_CONTAINS(message, "does not specify limits");
  EXPECT_EQ(printed, "");
}

// Records what reaches console_bridge's current handler.
class RecordingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
    texts.push_back(text);
  }
  std::vector<std::string> texts;
};

TEST(UrdfErrors, TheApplicationsConsoleHandlerAndLevelAreRestored) {
  console_bridge::OutputHandler* const original = console_bridge::getOutputHandler();
  const console_bridge::LogLevel original_level = console_bridge::getLogLevel();
  RecordingHandler handler;
  console_bridge::useOutputHandler(&handler);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  // Captured even though the application silenced console_bridge.
  EXPECT_CONTAINS(loadError(oneJoint("revolute", "")), "does not specify limits");
  wbik::loadUrdfString(oneJoint("revolute", kLimit));
  EXPECT_TRUE(handler.texts.empty());
  EXPECT_EQ(console_bridge::getOutputHandler(), &handler);
  EXPECT_EQ(console_bridge::getLogLevel(), console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);
  CONSOLE_BRIDGE_logError("after loading");
  ASSERT_EQ(handler.texts.size(), 1u);
  EXPECT_EQ(handler.texts[0], "after loading");

  // console_bridge's "previous handler" slot now holds the loader's handler: switching back to it
  // must be safe and print like console_bridge's default handler.
  console_bridge::restorePreviousOutputHandler();
  EXPECT_NE(console_bridge::getOutputHandler(), &handler);
  testing::internal::CaptureStderr();
  CONSOLE_BRIDGE_logError("from the previous slot");
  EXPECT_CONTAINS(testing::internal::GetCapturedStderr(), "from the previous slot");

  console_bridge::useOutputHandler(original);
  console_bridge::setLogLevel(original_level);
}

// Messages other threads log during a parse are not urdfdom's: they must neither fail the load nor
// be lost.
TEST(UrdfErrors, OtherThreadsMessagesDuringAParseGoToTheApplication) {
  console_bridge::OutputHandler* const original = console_bridge::getOutputHandler();
  // Called under console_bridge's lock, so no lock of its own is needed.
  struct CountingHandler : console_bridge::OutputHandler {
    void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
      ++(text == "elsewhere" ? expected : unexpected);
    }
    std::atomic<long> expected{0}, unexpected{0};
  } handler;
  console_bridge::useOutputHandler(&handler);

  std::string body = link("l0");
  for (int i = 0; i < 1000; ++i)
    body += link("l" + std::to_string(i + 1)) + joint("j" + std::to_string(i), "revolute",
                                                      "l" + std::to_string(i),
                                                      "l" + std::to_string(i + 1), kLimit);
  const std::string xml = robot(body);
  std::atomic<bool> done{false};
  std::thread chatter([&] {
    while (!done)
      CONSOLE_BRIDGE_logError("elsewhere");
  });
  int loaded = 0;
  for (int trial = 0; trial < 3; ++trial) {
    EXPECT_NO_THROW(loaded += wbik::loadUrdfString(xml).nq() > 0);
    // A failing parse still reports only its own problem.
    const std::string message = loadError(oneJoint("revolute", ""));
    EXPECT_EQ(message.find("elsewhere"), std::string::npos) << message;
  }
  done = true;
  chatter.join();
  EXPECT_EQ(loaded, 3);
  EXPECT_GT(handler.expected.load(), 0);
  EXPECT_EQ(handler.unexpected.load(), 0);
  console_bridge::useOutputHandler(original);
}

TEST(UrdfErrors, LowerAboveUpper) {
  const std::string message = loadError(oneJoint("prismatic", limit(0.5, -0.25, 1)));
  EXPECT_CONTAINS(message, "prismatic joint 'j'");
  EXPECT_CONTAINS(message, "lower limit 0.5 above upper limit -0.25");
}

TEST(UrdfErrors, NonFiniteNumbersInTheFile) {
  // urdfdom refuses to read "nan"/"inf" itself; the element it complains about is named.
  EXPECT_CONTAINS(loadError(oneJoint("revolute", kLimit + "<origin xyz=\"nan 0 0\"/>")), "[nan]");
  EXPECT_CONTAINS(loadError(oneJoint("revolute", kLimit + "<origin rpy=\"0 inf 0\"/>")), "[inf]");
  EXPECT_CONTAINS(loadError(oneJoint("revolute", kLimit + "<axis xyz=\"0 nan 1\"/>")),
                  "axis element for joint [j]");
  EXPECT_CONTAINS(
      loadError(
          oneJoint("revolute", "<limit lower=\"-1\" upper=\"nan\" effort=\"1\" velocity=\"1\"/>")),
      "upper value (nan)");
  EXPECT_CONTAINS(
      loadError(oneJoint("revolute",
                         "<limit lower=\"-1e999\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
      "lower value (-1e999)");
  // urdfdom reports a broken <inertial> but would still return the model without its mass.
  const std::string mass = loadError(robot(
      "<link name=\"a\"><inertial><mass value=\"nan\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"));
  EXPECT_CONTAINS(mass, "mass [nan]");
  EXPECT_CONTAINS(mass, "Link [a]");
  EXPECT_CONTAINS(loadError(robot("<link name=\"a\"><inertial><origin xyz=\"0 nan 0\"/><mass "
                                  "value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                                  "iyz=\"0\" izz=\"nan\"/></inertial></link>")),
                  "Link [a]");
  EXPECT_CONTAINS(
      loadError(robot("<link name=\"a\"><inertial><mass value=\"1\"/></inertial></link>")),
      "inertia element");
}

TEST(UrdfErrors, NonFiniteNumbersInASpec) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const wbik::ModelSpec good = wbik::parseUrdfString(oneJoint("revolute", kLimit));
  wbik::ModelSpec spec = good;
  jointNamed(spec, "j").origin.translation().x() = nan;
  EXPECT_CONTAINS(buildError(spec), "revolute joint 'j' has a non-finite origin");
  spec = good;
  jointNamed(spec, "j").axis.y() = nan;
  EXPECT_CONTAINS(buildError(spec), "revolute joint 'j' has a non-finite axis");
  spec = good;
  jointNamed(spec, "j").lower = nan;
  EXPECT_CONTAINS(buildError(spec), "revolute joint 'j' has a NaN limit");
  spec = good;
  jointNamed(spec, "j").upper = kInf;
  EXPECT_CONTAINS(buildError(spec), "needs finite position limits");
  spec = good;
  jointNamed(spec, "j").velocity = nan;
  EXPECT_CONTAINS(buildError(spec), "NaN limit");
  spec = good;
  linkNamed(spec, "b").mass = nan;
  EXPECT_CONTAINS(buildError(spec), "link 'b' has a non-finite inertial value");
  spec = good;
  linkNamed(spec, "a").inertia(1, 2) = kInf;
  EXPECT_CONTAINS(buildError(spec), "link 'a' has a non-finite inertial value");
  spec = good;
  jointNamed(spec, "j").mimic = wbik::MimicSpec{"j", nan, 0.0};
  EXPECT_CONTAINS(buildError(spec), "non-finite mimic multiplier");
  spec = good;
  spec.zero_points.emplace_back("j", nan);
  EXPECT_CONTAINS(buildError(spec), "zero point of 'j' is not finite");
  spec = good;
  spec.frames.push_back(
      wbik::FrameSpec{"tip", "b", pose({nan, 0, 0}, Eigen::Matrix3d::Identity())});
  EXPECT_CONTAINS(buildError(spec), "frame 'tip' has a placement");
}

TEST(UrdfErrors, NegativeMassOrVelocity) {
  EXPECT_CONTAINS(loadError(robot("<link name=\"a\"><inertial><mass value=\"-1\"/><inertia "
                                  "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
                                  "izz=\"1\"/></inertial></link>")),
                  "link 'a' has a negative mass");
  EXPECT_CONTAINS(loadError(oneJoint("revolute", limit(-1, 1, -2))), "negative velocity limit");
}

TEST(UrdfErrors, ZeroAxisOnAMovableJoint) {
  for (const std::string type : {"revolute", "continuous", "prismatic", "planar"}) {
    SCOPED_TRACE(type);
    const std::string message = loadError(oneJoint(type, kLimit + "<axis xyz=\"0 0 0\"/>"));
    EXPECT_CONTAINS(message, type + " joint 'j' has a zero axis");
  }
  // Fixed joints (icub writes axis="0 0 0" on all of them) and floating joints have no axis.
  EXPECT_NO_THROW(wbik::loadUrdfString(oneJoint("fixed", "<axis xyz=\"0 0 0\"/>")));
  EXPECT_NO_THROW(wbik::loadUrdfString(oneJoint("floating", "<axis xyz=\"0 0 0\"/>")));
}

TEST(UrdfErrors, DuplicateNames) {
  EXPECT_CONTAINS(loadError(robot(link("a") + link("a"))), "link 'a' is not unique");
  EXPECT_CONTAINS(loadError(robot(link("a") + link("b") + link("c") +
                                  joint("j", "fixed", "a", "b") + joint("j", "fixed", "b", "c"))),
                  "joint 'j' is not unique");
  const wbik::ModelSpec good = wbik::parseUrdfString(
      robot(link("a") + link("b") + joint("j", "revolute", "a", "b", kLimit)));
  wbik::ModelSpec spec = good;
  spec.links.push_back(wbik::LinkSpec{"b"});
  EXPECT_CONTAINS(buildError(spec), "link 'b' is defined twice");
  spec = good;
  spec.links.push_back(wbik::LinkSpec{"c"});
  spec.joints.push_back(spec.joints[0]);
  spec.joints.back().child = "c";
  EXPECT_CONTAINS(buildError(spec), "joint 'j' is defined twice");
  // A frame may not take a link's name, nor another frame's.
  EXPECT_CONTAINS(modelErrorOf([&] { wbik::ModelBuilder(good).addFrame("b", "a").build(); }),
                  "frame 'b' is defined twice");
  EXPECT_CONTAINS(
      modelErrorOf([&] { wbik::ModelBuilder(good).addFrame("t", "a").addFrame("t", "b").build(); }),
      "frame 't' is defined twice");
  // A link with two parent joints.
  spec = good;
  spec.links.push_back(wbik::LinkSpec{"c"});
  spec.joints.push_back(spec.joints[0]);
  spec.joints.back().name = "k";
  spec.joints.back().parent = "c";
  EXPECT_CONTAINS(buildError(spec), "link 'b' already has the parent joint 'j'");
}

TEST(UrdfErrors, ExpandedCoordinateNamesMustNotClash) {
  // The floating joint "base" names its coordinates "base_x", ..., "base_vx", ..., all taken.
  for (const char* taken : {"base_x", "base_qw", "base_vx", "base_wz"}) {
    const std::string message =
        loadError(robot(link("a") + link("b") + link("c") + joint("base", "floating", "a", "b") +
                        joint(taken, "revolute", "b", "c", kLimit)));
    EXPECT_CONTAINS(message, std::string("'") + taken + "' is used twice");
  }
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Planar;
  options.root_joint_name = "j";
  EXPECT_CONTAINS(
      modelErrorOf([&] { wbik::loadUrdfString(oneJoint("revolute", kLimit), options); }),
      "joint 'j' is defined twice");
}

TEST(UrdfErrors, UnknownMimicMasterSuggestsTheNearestJoint) {
  const std::string xml =
      robot(link("a") + link("b") + link("c") + joint("elbow", "revolute", "a", "b", kLimit) +
            joint("finger", "revolute", "a", "c", kLimit + "<mimic joint=\"elbw\"/>"));
  const std::string message = loadError(xml);
  EXPECT_CONTAINS(message, "joint 'finger' mimics unknown single-DoF joint 'elbw'");
  EXPECT_CONTAINS(message, "did you mean 'elbow'");
}

TEST(UrdfErrors, MimicOfAFixedJointOrAMimicLoop) {
  const std::string fixed_master =
      robot(link("a") + link("b") + link("c") + joint("weld", "fixed", "a", "b") +
            joint("finger", "revolute", "a", "c", kLimit + "<mimic joint=\"weld\"/>"));
  EXPECT_CONTAINS(loadError(fixed_master), "mimics the fixed joint 'weld'");
  const std::string loop = robot(link("a") + link("b") + link("c") +
                                 joint("p", "revolute", "a", "b", kLimit + "<mimic joint=\"q\"/>") +
                                 joint("q", "revolute", "a", "c", kLimit + "<mimic joint=\"p\"/>"));
  EXPECT_CONTAINS(loadError(loop), "mimic joints form a loop");
  const std::string itself = oneJoint("revolute", kLimit + "<mimic joint=\"j\"/>");
  EXPECT_CONTAINS(loadError(itself), "mimic joints form a loop through 'j'");
  wbik::ModelSpec spec = wbik::parseUrdfString(oneJoint("fixed", ""));
  spec.joints[0].mimic = wbik::MimicSpec{"x"};
  EXPECT_CONTAINS(buildError(spec), "fixed joint 'j' cannot mimic");
}

TEST(UrdfErrors, UnknownNamesInLookUpsSuggestTheNearest) {
  const wbik::Model model =
      wbik::loadUrdfString(robot(link("torso") + link("left_hand") + link("right_hand") +
                                 joint("left_wrist", "revolute", "torso", "left_hand", kLimit) +
                                 joint("right_wrist", "revolute", "torso", "right_hand", kLimit)));
  const std::string frame = modelErrorOf([&] { model.frameIndex("left_hnd"); });
  EXPECT_CONTAINS(frame, "unknown frame 'left_hnd'");
  EXPECT_CONTAINS(frame, "did you mean 'left_hand'");
  const std::string dof = modelErrorOf([&] { model.dofIndex("rigth_wrist"); });
  EXPECT_CONTAINS(dof, "'rigth_wrist'");
  EXPECT_CONTAINS(dof, "did you mean 'right_wrist'");
  const std::string joint_name = modelErrorOf([&] { model.jointIndex("Left_Wrist"); });
  EXPECT_CONTAINS(joint_name, "did you mean 'left_wrist'");
  const std::string parent =
      modelErrorOf([&] { wbik::ModelBuilder(model).addFrame("tip", "torsoo").build(); });
  EXPECT_CONTAINS(parent, "frame 'tip': parent unknown frame 'torsoo'; did you mean 'torso'");
  const std::string limits =
      modelErrorOf([&] { wbik::ModelBuilder(model).setPositionLimits("left_wirst", 0, 1); });
  EXPECT_CONTAINS(limits, "did you mean 'left_wrist'");
  const std::string zero =
      modelErrorOf([&] { wbik::ModelBuilder(model).setZeroPoint("left_wris", 0).build(); });
  EXPECT_CONTAINS(zero, "unknown joint coordinate 'left_wris'; did you mean 'left_wrist'");

  wbik::ModelSpec spec = model.spec();
  jointNamed(spec, "left_wrist").parent = "torsso";
  EXPECT_CONTAINS(buildError(spec), "parent unknown link 'torsso'; did you mean 'torso'");
}

TEST(UrdfErrors, ZeroPointOutsideTheLimits) {
  const wbik::Model model = wbik::loadUrdfString(oneJoint("revolute", kLimit));
  const std::string message =
      modelErrorOf([&] { wbik::ModelBuilder(model).setZeroPoint("j", 1.5).build(); });
  EXPECT_CONTAINS(message, "zero point 1.5 of 'j' lies outside its limits [-1, 1]");
}

TEST(UrdfErrors, TwoRootsOrALoop) {
  EXPECT_CONTAINS(loadError(robot(link("a") + link("b"))), "Two root links found");
  {
    // urdfdom leaks the links of a cyclic file: they own each other through shared pointers.
    const LeakCheckPause pause;
    EXPECT_CONTAINS(loadError(robot(link("a") + link("b") + joint("j", "fixed", "a", "b") +
                                    joint("k", "fixed", "b", "a"))),
                    "No root link found");
  }
  wbik::ModelSpec spec;
  spec.links = {wbik::LinkSpec{"a"}, wbik::LinkSpec{"b"}, wbik::LinkSpec{"c"}};
  wbik::JointSpec j;
  j.name = "j";
  j.type = wbik::JointType::Fixed;
  j.parent = "a";
  j.child = "b";
  spec.joints = {j};
  EXPECT_CONTAINS(buildError(spec), "the model has 2 root links ('a', 'c'");
  // A loop b -> c -> b beside the root a: every link but a has a parent, yet b, c hang free.
  wbik::JointSpec k = j;
  k.name = "k";
  k.parent = "c";
  k.child = "b";
  j.parent = "b";
  j.child = "c";
  spec.joints = {j, k};
  EXPECT_CONTAINS(buildError(spec), "not connected to the root");
}

TEST(UrdfErrors, AFailedLoadLeavesTheOldModelIntact) {
  wbik::Model model = wbik::loadUrdfString(oneJoint("floating", ""));
  EXPECT_THROW(model = wbik::loadUrdfString(oneJoint("revolute", limit(1, -1, 1))),
               wbik::ModelError);
  EXPECT_EQ(model.nq(), 7);
  EXPECT_EQ(model.dofNames()[0], "j_x");
}

// Cuts and corrupts a valid URDF at many places: each must load or give a ModelError, never crash
// or leak another exception type.
TEST(UrdfErrors, DamagedFilesNeverCrash) {
  const std::string xml = robot(
      "<link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" "
      "iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>" +
      link("b") + link("c") + link("d") +
      joint("j", "revolute", "a", "b", "<origin xyz=\"0 0 1\" rpy=\"0 1 0\"/>" + kLimit) +
      joint("k", "prismatic", "b", "c", "<axis xyz=\"0 1 0\"/>" + kLimit + "<mimic joint=\"j\"/>") +
      joint("f", "floating", "c", "d"));
  ASSERT_NO_THROW(wbik::loadUrdfString(xml));
  std::mt19937 rng(42);
  const std::vector<std::string> junk = {"",  "\"",    "<",  ">",        "nan", "-",
                                         "0", "1e400", "/>", "</joint>", "x",   " "};
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string damaged = xml;
    const std::size_t at = std::uniform_int_distribution<std::size_t>(0, xml.size())(rng);
    if (trial % 2 == 0) {
      damaged.resize(at);
    } else {
      const std::size_t length = std::uniform_int_distribution<std::size_t>(0, 6)(rng);
      damaged.replace(at, length, junk[trial / 2 % junk.size()]);
    }
    try {
      const wbik::Model model = wbik::loadUrdfString(damaged);
      ++loaded;
      wbik::Data data(model);
      wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
    } catch (const wbik::ModelError& e) {
      ++rejected;
      EXPECT_CONTAINS(e.what(), "<urdf string>");
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception " << e.what() << " for\n" << damaged;
    }
  }
  EXPECT_GT(rejected, 200);  // every truncation is invalid XML
  EXPECT_GT(loaded, 0);
}

// ---------------------------------------------------------------------------------------------
// The corpus of real robot files

struct CorpusEntry {
  int links;
  int dof;              // velocity coordinates, floating = 6, mimic joints included
  int independent_dof;  // mimic joints not counted
  const char* root;
};

// From ../shared/urdf/SOURCES.md.
const std::map<std::string, CorpusEntry>& corpus() {
  static const std::map<std::string, CorpusEntry> table = {
      {"talos_full_v2.urdf", {60, 44, 32, "base_link"}},
      {"romeo.urdf", {82, 55, 33, "base_link"}},
      {"icub.urdf", {56, 32, 32, "base_link"}},
      {"unitree_h1.urdf", {25, 19, 19, "pelvis"}},
      {"baxter.urdf", {57, 19, 17, "base"}},
      {"pr2.urdf", {82, 30, 20, "base_footprint"}},
      {"panda.urdf", {13, 9, 8, "panda_link0"}},
      {"ur5_robot.urdf", {11, 6, 6, "world"}},
      {"kuka_iiwa14_no_collision.urdf", {11, 7, 7, "base"}},
      {"unitree_as2_floating.urdf", {18, 18, 18, "world"}},
  };
  return table;
}

TEST(UrdfCorpus, EveryFileLoadsWithTheDofCountOfSourcesMd) {
  if (!wbik_test::haveSharedUrdfs())
    GTEST_SKIP() << "no URDF corpus at " << wbik_test::sharedUrdfDir();
  for (const auto& [file, expected] : corpus()) {
    SCOPED_TRACE(file);
    const std::string path = wbik_test::sharedUrdfDir() + "/" + file;
    testing::internal::CaptureStderr();
    const wbik::Model model = wbik::loadUrdfFile(path);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
    // A floating joint has one position coordinate more than velocity coordinates.
    const int floating = file == "unitree_as2_floating.urdf" ? 1 : 0;
    EXPECT_EQ(model.nq(), expected.independent_dof + floating);
    EXPECT_EQ(model.nv(), expected.independent_dof);
    EXPECT_EQ(model.numJoints(), expected.dof);
    EXPECT_EQ(model.numFrames(), expected.links);
    EXPECT_EQ(model.rootName(), expected.root);
    for (int i = 0; i < model.nq(); ++i) {
      if (model.bounded()[static_cast<std::size_t>(i)]) {
        EXPECT_LE(model.lowerLimits()[i], model.zeroPoints()[i]);
        EXPECT_LE(model.zeroPoints()[i], model.upperLimits()[i]);
      }
    }
    for (const Eigen::Vector3d& axis : model.axes())
      EXPECT_NEAR(axis.norm(), 1.0, 1e-15);
  }
}

TEST(UrdfCorpus, UnitreeAs2FloatingHasNqEqualToNvPlusOne) {
  if (!wbik_test::haveSharedUrdfs())
    GTEST_SKIP() << "no URDF corpus at " << wbik_test::sharedUrdfDir();
  const wbik::Model model =
      wbik::loadUrdfFile(wbik_test::sharedUrdfDir() + "/unitree_as2_floating.urdf");
  // 12 revolute joints and the floating base (SOURCES.md): 12 + 7 positions, 12 + 6 velocities.
  EXPECT_EQ(model.nq(), 19);
  EXPECT_EQ(model.nv(), 18);
  EXPECT_EQ(model.floatingJoints().size(), 1u);
  EXPECT_EQ(model.dofNames()[6], "floating_base_joint_qw");
  EXPECT_EQ(model.velocityNames()[5], "floating_base_joint_wz");
}

TEST(UrdfCorpus, EveryUrdfInTheFolderIsInTheTable) {
  if (!wbik_test::haveSharedUrdfs())
    GTEST_SKIP() << "no URDF corpus at " << wbik_test::sharedUrdfDir();
  for (const auto& entry : std::filesystem::directory_iterator(wbik_test::sharedUrdfDir())) {
    if (entry.path().extension() == ".urdf") {
      EXPECT_TRUE(corpus().count(entry.path().filename().string()))
          << entry.path() << " is not listed; add its counts from SOURCES.md";
    }
  }
}

}  // namespace
