// The Model's structure and look-ups: name -> index with suggestions, frames added to a built
// model, zero points, topological order and the parent-index array, masses.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/trajectory.hpp"
#include "wbik/urdf.hpp"

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using wbik::JointSpec;
using wbik::JointType;

Isometry3d pose(const Vector3d& xyz, double yaw = 0.0) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = xyz;
  return T;
}

JointSpec joint(const std::string& name, JointType type, const std::string& parent,
                const std::string& child, const Isometry3d& origin, const Vector3d& axis,
                double lower = -std::numeric_limits<double>::infinity(),
                double upper = std::numeric_limits<double>::infinity()) {
  JointSpec j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.child = child;
  j.origin = origin;
  j.axis = axis;
  j.lower = lower;
  j.upper = upper;
  return j;
}

wbik::LinkSpec link(const std::string& name, double mass) {
  wbik::LinkSpec l;
  l.name = name;
  l.mass = mass;
  l.inertia = Eigen::Matrix3d::Identity() * 0.01 * mass;
  return l;
}

const Isometry3d kCameraMount = pose(Vector3d(0.05, 0.0, 0.1), 0.4);
const Isometry3d kEyeInCamera = pose(Vector3d(0.02, 0.01, 0.0), -0.2);

// A small humanoid: floating pelvis, waist, neck (continuous) with a camera on a fixed joint,
// two shoulders of which the right one mimics the left. Joints and links are listed out of
// topological order on purpose.
wbik::ModelSpec humanoidSpec() {
  wbik::ModelSpec spec;
  spec.name = "humanoid";
  spec.links = {link("r_arm", 1.5), link("camera", 0.0), link("head", 0.75), link("torso", 2.25),
                link("l_arm", 1.5), link("world", 0.0),  link("pelvis", 3.5)};
  JointSpec mimic = joint("r_shoulder", JointType::Revolute, "torso", "r_arm",
                          pose(Vector3d(0, -0.2, 0.3)), Vector3d::UnitY(), -2.0, 2.0);
  mimic.mimic = wbik::MimicSpec{"l_shoulder", -1.0, 0.3};
  spec.joints = {
      mimic,
      joint("camera_mount", JointType::Fixed, "head", "camera", kCameraMount, Vector3d::UnitX()),
      joint("neck", JointType::Continuous, "torso", "head", pose(Vector3d(0, 0, 0.4)),
            Vector3d(0, 0, 2)),
      joint("l_shoulder", JointType::Revolute, "torso", "l_arm", pose(Vector3d(0, 0.2, 0.3)),
            Vector3d(0, 1, 1), -2.0, 0.5),
      joint("waist", JointType::Revolute, "pelvis", "torso", pose(Vector3d(0, 0, 0.2)),
            Vector3d::UnitZ(), -1.0, 1.5),
      joint("base", JointType::Floating, "world", "pelvis", pose(Vector3d(0, 0, 0.9)),
            Vector3d::UnitX()),
  };
  spec.frames = {{"l_hand", "l_arm", pose(Vector3d(0.3, 0, 0))},
                 {"l_tip", "l_hand", pose(Vector3d(0.05, 0, 0))},
                 {"eye", "camera", kEyeInCamera}};
  return spec;
}

wbik::Model humanoid() {
  return wbik::ModelBuilder(humanoidSpec()).build();
}

std::string errorMessage(const std::function<void()>& action) {
  try {
    action();
  } catch (const wbik::ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ModelError";
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Model, CountsCoordinatesJointsAndFrames) {
  const wbik::Model model = humanoid();
  // Floating 7 (6 velocities) + waist + neck + left shoulder; the mimic and the fixed joint are
  // no coordinates.
  EXPECT_EQ(model.nq(), 10);
  EXPECT_EQ(model.nv(), 9);
  // Elementary joints: the floating joint's 6, waist, neck, both shoulders; the fixed one folded.
  EXPECT_EQ(model.numJoints(), 10);
  EXPECT_EQ(model.numFrames(), 7 + 3);
  EXPECT_EQ(model.rootName(), "world");
}

TEST(Model, LooksUpFramesCoordinatesAndJointsByName) {
  const wbik::Model model = humanoid();
  for (const char* name :
       {"world", "pelvis", "torso", "head", "camera", "l_arm", "r_arm", "l_hand", "l_tip", "eye"}) {
    ASSERT_TRUE(model.hasFrame(name)) << name;
    const int i = model.frameIndex(name);
    EXPECT_EQ(model.frame(i).name, name);
    EXPECT_EQ(model.frameNames()[static_cast<std::size_t>(i)], name);
  }
  for (const char* name : {"l_hand", "l_tip", "eye"})
    EXPECT_EQ(model.frame(model.frameIndex(name)).type, wbik::FrameType::Operational) << name;
  for (const char* name : {"pelvis", "camera"})
    EXPECT_EQ(model.frame(model.frameIndex(name)).type, wbik::FrameType::Body) << name;

  std::vector<bool> seen(static_cast<std::size_t>(model.nq()), false);
  for (const char* name : {"base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw",
                           "waist", "neck", "l_shoulder"}) {
    ASSERT_TRUE(model.hasDof(name)) << name;
    const int i = model.dofIndex(name);
    EXPECT_EQ(model.dofNames()[static_cast<std::size_t>(i)], name);
    EXPECT_FALSE(seen[static_cast<std::size_t>(i)]) << name << " shares an index";
    seen[static_cast<std::size_t>(i)] = true;
  }
  EXPECT_FALSE(model.hasDof("r_shoulder")) << "a mimic joint is not a coordinate";
  EXPECT_FALSE(model.hasDof("camera_mount"));

  // One elementary joint per velocity coordinate, named like it.
  const std::vector<std::string> velocities = {"base_vx", "base_vy", "base_vz",
                                               "base_wx", "base_wy", "base_wz",
                                               "waist",   "neck",    "l_shoulder"};
  EXPECT_EQ(model.velocityNames(), velocities);
  for (const std::string& name : velocities)
    EXPECT_EQ(model.jointNames()[static_cast<std::size_t>(model.jointIndex(name))], name);
  EXPECT_EQ(model.jointNames()[static_cast<std::size_t>(model.jointIndex("r_shoulder"))],
            "r_shoulder");
  EXPECT_THROW(model.jointIndex("camera_mount"), wbik::ModelError) << "fixed joints are folded";
}

TEST(Model, UnknownNamesThrowWithTheNearestNames) {
  const wbik::Model model = humanoid();
  std::string message = errorMessage([&] { model.frameIndex("l_hnad"); });
  EXPECT_TRUE(contains(message, "'l_hnad'")) << message;
  EXPECT_TRUE(contains(message, "'l_hand'")) << message;
  EXPECT_TRUE(contains(message, "frame")) << message;

  message = errorMessage([&] { model.dofIndex("wiast"); });
  EXPECT_TRUE(contains(message, "'waist'")) << message;

  message = errorMessage([&] { model.jointIndex("neckk"); });
  EXPECT_TRUE(contains(message, "'neck'")) << message;

  // A mimic joint has no coordinate of its own: the message says whose mimic it is.
  message = errorMessage([&] { model.dofIndex("r_shoulder"); });
  EXPECT_TRUE(contains(message, "'r_shoulder' is a mimic of 'l_shoulder'")) << message;
  EXPECT_TRUE(contains(message, "r_shoulder = -1 * l_shoulder + 0.3")) << message;

  // Nothing near: a long list is counted and its 8 nearest names shown; a short one in full.
  message = errorMessage([&] { model.frameIndex("zzzzzzzzzzzzzzzz"); });
  EXPECT_TRUE(contains(message, "the model has 10; the closest: '") &&
              !contains(message, "did you mean"))
      << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\''), 2 + 2 * 8) << message;
  wbik::ModelBuilder small;
  small.addLink({"base"}).addLink({"arm"});
  small.addJoint(joint("hinge", JointType::Continuous, "base", "arm", Isometry3d::Identity(),
                       Vector3d::UnitZ()));
  const wbik::Model two = small.build();
  message = errorMessage([&] { two.frameIndex("zzzzzzzzzzzzzzzz"); });
  EXPECT_TRUE(contains(message, "'base'") && contains(message, "'arm'")) << message;
}

TEST(Model, UnknownNamesSuggestNamesThatContainThem) {
  // "hand" is far in spelling from "arm_hand" and "arm_hand_tcp" but a part of both.
  wbik::ModelBuilder builder;
  builder.addLink({"base"});
  std::string parent = "base";
  for (int i = 1; i <= 9; ++i) {
    const std::string link = "arm_link" + std::to_string(i);
    builder.addLink({link});
    builder.addJoint(joint(("arm_joint" + std::to_string(i)).c_str(), JointType::Continuous,
                           parent.c_str(), link.c_str(), Isometry3d::Identity(),
                           Vector3d::UnitZ()));
    parent = link;
  }
  builder.addFrame("arm_hand", parent).addFrame("arm_hand_tcp", "arm_hand");
  const wbik::Model model = builder.build();
  const std::string message = errorMessage([&] { model.frameIndex("hand"); });
  EXPECT_TRUE(contains(message, "unknown frame 'hand'; did you mean 'arm_hand', 'arm_hand_tcp'?"))
      << message;
  // Contained the other way round, and up to 8 names.
  const std::string joints = errorMessage([&] { model.dofIndex("my_arm_joint"); });
  EXPECT_TRUE(contains(joints, "did you mean")) << joints;
  EXPECT_EQ(std::count(joints.begin(), joints.end(), '\''), 2 + 2 * 8) << joints;
}

TEST(Model, ParentIndicesAreTopologicalAndFollowTheTree) {
  const wbik::Model model = humanoid();
  const std::vector<int>& parents = model.parents();
  ASSERT_EQ(static_cast<int>(parents.size()), model.numJoints());
  for (int j = 0; j < model.numJoints(); ++j) {
    EXPECT_GE(parents[static_cast<std::size_t>(j)], -1);
    EXPECT_LT(parents[static_cast<std::size_t>(j)], j)
        << model.jointNames()[static_cast<std::size_t>(j)];
  }
  auto parentOf = [&](const std::string& name) {
    const int p = parents[static_cast<std::size_t>(model.jointIndex(name))];
    return p < 0 ? std::string("<world>") : model.jointNames()[static_cast<std::size_t>(p)];
  };
  EXPECT_EQ(parentOf("base_vx"), "<world>");
  EXPECT_EQ(parentOf("base_vy"), "base_vx");
  EXPECT_EQ(parentOf("base_vz"), "base_vy");
  EXPECT_EQ(parentOf("base_wx"), "base_vz");
  EXPECT_EQ(parentOf("base_wy"), "base_wx");
  EXPECT_EQ(parentOf("base_wz"), "base_wy");
  EXPECT_EQ(parentOf("waist"), "base_wz");
  EXPECT_EQ(parentOf("neck"), "waist");
  EXPECT_EQ(parentOf("l_shoulder"), "waist");
  EXPECT_EQ(parentOf("r_shoulder"), "waist");

  auto frameJoint = [&](const std::string& name) {
    const int p = model.frame(model.frameIndex(name)).parent_joint;
    return p < 0 ? std::string("<world>") : model.jointNames()[static_cast<std::size_t>(p)];
  };
  EXPECT_EQ(frameJoint("world"), "<world>");
  EXPECT_EQ(frameJoint("pelvis"), "base_wz");
  EXPECT_EQ(frameJoint("torso"), "waist");
  EXPECT_EQ(frameJoint("camera"), "neck") << "the fixed joint folds the camera onto the neck";
  EXPECT_EQ(frameJoint("eye"), "neck");
  EXPECT_EQ(frameJoint("l_tip"), "l_shoulder");
  EXPECT_EQ(frameJoint("r_arm"), "r_shoulder");

  // Folded placements compose the fixed origins.
  const Isometry3d camera = model.frame(model.frameIndex("camera")).placement;
  const Isometry3d eye = model.frame(model.frameIndex("eye")).placement;
  EXPECT_TRUE(camera.isApprox(kCameraMount, 1e-15));
  EXPECT_TRUE(eye.isApprox(kCameraMount * kEyeInCamera, 1e-15));
}

TEST(Model, MimicJointsShareTheirMastersCoordinate) {
  const wbik::Model model = humanoid();
  const std::size_t mimic = static_cast<std::size_t>(model.jointIndex("r_shoulder"));
  const std::size_t master = static_cast<std::size_t>(model.jointIndex("l_shoulder"));
  EXPECT_EQ(model.jointDofs()[mimic], model.velocityIndex("l_shoulder"));
  EXPECT_EQ(model.jointDofs()[master], model.velocityIndex("l_shoulder"));
  EXPECT_EQ(model.jointPositionIndices()[mimic], model.dofIndex("l_shoulder"));
  EXPECT_EQ(model.jointPositionIndices()[master], model.dofIndex("l_shoulder"));
  EXPECT_EQ(model.mimicMultipliers()[mimic], -1.0);
  EXPECT_EQ(model.mimicOffsets()[mimic], 0.3);
  EXPECT_EQ(model.mimicMultipliers()[master], 1.0);
  EXPECT_EQ(model.mimicOffsets()[master], 0.0);
}

TEST(Model, AxesAreUnitVectorsAlongTheGivenDirections) {
  const wbik::Model model = humanoid();
  const Vector3d neck = model.axes()[static_cast<std::size_t>(model.jointIndex("neck"))];
  const Vector3d shoulder = model.axes()[static_cast<std::size_t>(model.jointIndex("l_shoulder"))];
  EXPECT_NEAR((neck - Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((shoulder - Vector3d(0, 1, 1) / std::sqrt(2.0)).norm(), 0.0, 1e-15);
  for (const Vector3d& axis : model.axes())
    EXPECT_NEAR(axis.norm(), 1.0, 1e-15);
}

TEST(Model, LimitsAndBoundedness) {
  const wbik::Model model = humanoid();
  const int waist = model.dofIndex("waist"), shoulder = model.dofIndex("l_shoulder");
  EXPECT_EQ(model.lowerLimits()[waist], -1.0);
  EXPECT_EQ(model.upperLimits()[waist], 1.5);
  EXPECT_EQ(model.lowerLimits()[shoulder], -2.0);
  EXPECT_EQ(model.upperLimits()[shoulder], 0.5);
  EXPECT_TRUE(model.bounded()[static_cast<std::size_t>(waist)]);
  EXPECT_TRUE(model.bounded()[static_cast<std::size_t>(shoulder)]);
  for (const char* name : {"neck", "base_x", "base_qz"}) {
    const int i = model.dofIndex(name);
    EXPECT_FALSE(model.bounded()[static_cast<std::size_t>(i)]) << name;
    EXPECT_TRUE(std::isinf(model.lowerLimits()[i]) && model.lowerLimits()[i] < 0) << name;
    EXPECT_TRUE(std::isinf(model.upperLimits()[i]) && model.upperLimits()[i] > 0) << name;
  }
}

TEST(Model, ZeroPointsDefaultToTheMiddleOfTheRange) {
  const wbik::Model model = humanoid();
  for (int i = 0; i < model.nq(); ++i) {
    const double expected = model.bounded()[static_cast<std::size_t>(i)]
                                ? 0.5 * (model.lowerLimits()[i] + model.upperLimits()[i])
                            : model.dofNames()[static_cast<std::size_t>(i)] == "base_qw" ? 1.0
                                                                                         : 0.0;
    EXPECT_EQ(model.zeroPoints()[i], expected) << model.dofNames()[static_cast<std::size_t>(i)];
  }
  EXPECT_EQ(model.zeroPoints()[model.dofIndex("waist")], 0.25);
  EXPECT_EQ(model.zeroPoints()[model.dofIndex("l_shoulder")], -0.75);
}

TEST(Model, SetZeroPointOverridesOneCoordinate) {
  const wbik::Model model = humanoid();
  const wbik::Model changed =
      wbik::ModelBuilder(model).setZeroPoint("waist", 1.2).setZeroPoint("neck", 4.0).build();
  for (int i = 0; i < model.nq(); ++i) {
    const std::string& name = model.dofNames()[static_cast<std::size_t>(i)];
    const double expected = name == "waist" ? 1.2 : name == "neck" ? 4.0 : model.zeroPoints()[i];
    EXPECT_EQ(changed.zeroPoints()[i], expected) << name;
  }
  EXPECT_EQ(model.zeroPoints()[model.dofIndex("waist")], 0.25) << "the original is immutable";
  // The limits themselves are admissible zero points.
  EXPECT_NO_THROW(wbik::ModelBuilder(model).setZeroPoint("waist", 1.5).build());
  EXPECT_NO_THROW(wbik::ModelBuilder(model).setZeroPoint("waist", -1.0).build());

  std::string message =
      errorMessage([&] { wbik::ModelBuilder(model).setZeroPoint("waist", 1.6).build(); });
  EXPECT_TRUE(contains(message, "waist") && contains(message, "limits")) << message;
  message = errorMessage([&] { wbik::ModelBuilder(model).setZeroPoint("wasit", 0.0).build(); });
  EXPECT_TRUE(contains(message, "'waist'")) << message;
  message = errorMessage([&] {
    wbik::ModelBuilder(model)
        .setZeroPoint("neck", std::numeric_limits<double>::quiet_NaN())
        .build();
  });
  EXPECT_TRUE(contains(message, "neck")) << message;
  EXPECT_THROW(wbik::ModelBuilder(model).setZeroPoint("r_shoulder", 0.0).build(), wbik::ModelError)
      << "a mimic joint has no zero point of its own";
}

TEST(Model, AddFrameToABuiltModel) {
  const wbik::Model model = humanoid();
  const Isometry3d grip = pose(Vector3d(0.25, -0.01, 0.02), 0.7);
  const Isometry3d nail = pose(Vector3d(0.0, 0.03, 0.0), -1.1);
  const wbik::Model extended = wbik::ModelBuilder(model)
                                   .addFrame("r_grip", "r_arm", grip)
                                   .addFrame("r_nail", "r_grip", nail)
                                   .build();
  EXPECT_FALSE(model.hasFrame("r_grip")) << "the original is immutable";
  ASSERT_EQ(extended.numFrames(), model.numFrames() + 2);
  for (int i = 0; i < model.numFrames(); ++i)
    EXPECT_EQ(extended.frame(i).name, model.frame(i).name) << "existing indices are kept";
  EXPECT_EQ(extended.nq(), model.nq());
  EXPECT_EQ(extended.frame(extended.frameIndex("r_grip")).type, wbik::FrameType::Operational);

  wbik::Data data(extended);
  std::mt19937 rng(5);
  for (int k = 0; k < 20; ++k) {
    wbik::forwardKinematics(extended, data, wbik_test::randomConfiguration(extended, rng));
    const Isometry3d arm = data.frame_pose[static_cast<std::size_t>(extended.frameIndex("r_arm"))];
    const Isometry3d r_grip =
        data.frame_pose[static_cast<std::size_t>(extended.frameIndex("r_grip"))];
    const Isometry3d r_nail =
        data.frame_pose[static_cast<std::size_t>(extended.frameIndex("r_nail"))];
    EXPECT_TRUE(r_grip.isApprox(arm * grip, 1e-12));
    EXPECT_TRUE(r_nail.isApprox(arm * grip * nail, 1e-12));
  }

  std::string message =
      errorMessage([&] { wbik::ModelBuilder(model).addFrame("r_grip", "r_amr", grip).build(); });
  EXPECT_TRUE(contains(message, "'r_arm'")) << message;
  message =
      errorMessage([&] { wbik::ModelBuilder(model).addFrame("torso", "r_arm", grip).build(); });
  EXPECT_TRUE(contains(message, "torso")) << message;
  message =
      errorMessage([&] { wbik::ModelBuilder(model).addFrame("l_hand", "r_arm", grip).build(); });
  EXPECT_TRUE(contains(message, "l_hand")) << message;
  Isometry3d sheared = grip;
  sheared.linear()(0, 1) += 0.1;
  EXPECT_THROW(wbik::ModelBuilder(model).addFrame("bad", "r_arm", sheared).build(),
               wbik::ModelError);
}

TEST(Model, TotalMassSumsTheBodies) {
  const wbik::Model model = humanoid();
  EXPECT_DOUBLE_EQ(model.totalMass(), 1.5 + 0.0 + 0.75 + 2.25 + 1.5 + 0.0 + 3.5);
  EXPECT_EQ(model.frame(model.frameIndex("pelvis")).mass, 3.5);
  EXPECT_EQ(model.frame(model.frameIndex("l_hand")).mass, 0.0);
  const wbik::Model extended = wbik::ModelBuilder(model).addFrame("x", "head").build();
  EXPECT_DOUBLE_EQ(extended.totalMass(), model.totalMass()) << "frames carry no mass";
}

TEST(Model, AsimoModelIsConsistentWithItsDescription) {
  const wbik::Model& model = wbik_test::asimo();
  EXPECT_EQ(model.nq(), 21);
  double mass = 0.0;
  for (const wbik::LinkSpec& l : model.spec().links)
    mass += l.mass;
  EXPECT_DOUBLE_EQ(model.totalMass(), mass);
  EXPECT_GT(model.totalMass(), 0.0);
  for (int j = 0; j < model.numJoints(); ++j)
    EXPECT_LT(model.parents()[static_cast<std::size_t>(j)], j);
  for (const char* frame : {"l_hand_ref", "r_hand_ref", "bottle_tip", "glass_orifice"})
    EXPECT_TRUE(model.hasFrame(frame)) << frame;
  for (int i = 0; i < model.nq(); ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    EXPECT_TRUE(model.bounded()[u]) << model.dofNames()[u] << ": every ASIMO joint is limited";
    EXPECT_LE(model.lowerLimits()[i], model.zeroPoints()[i]);
    EXPECT_LE(model.zeroPoints()[i], model.upperLimits()[i]);
  }
}

TEST(Model, RevoluteJointsAreExactlyTheRevoluteElementaryJoints) {
  // Those that need a sine and cosine: not a floating joint's rotations (its pose comes from the
  // quaternion).
  for (const wbik::Model& model : {humanoid(), wbik_test::asimo()}) {
    std::vector<int> expected;
    for (int j = 0; j < model.numJoints(); ++j)
      if (model.jointTypes()[static_cast<std::size_t>(j)] == wbik::ElementaryJointType::Revolute &&
          model.jointShortcuts()[static_cast<std::size_t>(j)].floating_axis < 0)
        expected.push_back(j);
    EXPECT_EQ(model.revoluteJoints(), expected);
  }
  // ASIMO: 21 coordinates, 5 of them prismatic (heel x, y and the upper body's x, y, z).
  EXPECT_EQ(wbik_test::asimo().revoluteJoints().size(), 16u);
  // The humanoid: waist, neck, both shoulders; its base's three rotations are not among them.
  EXPECT_EQ(humanoid().revoluteJoints(), (std::vector<int>{6, 7, 8, 9}));
}

}  // namespace

namespace {

// docs/getting-started.md, "A first program": the same code, and the output printed there
// (6 significant digits; the Jacobian's prediction of a 1e-4 rad motion to within 1 %).
TEST(Model, FirstProgramOfGettingStartedPrintsWhatTheDocsShow) {
  const wbik::Model model = wbik::loadUrdfFile(wbik_test::modelPath("asimo21.urdf"));
  wbik::Data data(model);
  EXPECT_EQ(model.nq(), 21);
  EXPECT_EQ(model.numFrames(), 29);
  const Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  const int hand = model.frameIndex("l_hand_ref");
  const Eigen::Vector3d p = wbik::framePoint(data, hand, Eigen::Vector3d::Zero());
  std::cout << "left hand at " << p.transpose() << " m\n";
  EXPECT_NEAR(p.x(), 0.335672, 5e-7);
  EXPECT_NEAR(p.y(), 0.490396, 5e-7);
  EXPECT_NEAR(p.z(), 1.08653, 5e-6);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
  wbik::frameJacobian(model, data, hand, J);
  const Eigen::VectorXd dq = Eigen::VectorXd::Constant(model.nv(), 1e-4);
  wbik::forwardKinematics(model, data, q + dq);
  const Eigen::Vector3d moved = wbik::framePoint(data, hand, Eigen::Vector3d::Zero());
  const Eigen::Vector3d predicted = J.topRows<3>() * dq;
  std::cout << "predicted hand motion " << predicted.transpose() << "\n"
            << "actual hand motion    " << (moved - p).transpose() << "\n";
  EXPECT_LT((predicted - (moved - p)).norm(), 0.01 * (moved - p).norm());
  wbik::LowPassTrajectory<3> reference(0.1, 0.5);
  for (int i = 0; i < 1000; ++i)
    reference.step(1.0, 0.004);
  EXPECT_NEAR(reference.value(), 1.0, 5e-7);
}

}  // namespace
