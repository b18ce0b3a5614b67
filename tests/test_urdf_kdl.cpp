// World poses and 6 x n Jacobians against orocos KDL (kdl_parser + TreeFkSolverPos_recursive +
// TreeJntToJacSolver), on models/asimo21.urdf and the real robot files in ../shared/urdf.
//
// KDL conventions compared here: TreeJntToJacSolver gives the Jacobian of the segment's tip frame
// (= the URDF link frame) with its reference point at that frame's origin, expressed in the tree's
// root frame (= the URDF root link, wbik's world); rows 0-2 are the linear and rows 3-5 the angular
// velocity, as in wbik::frameJacobian. KDL numbers its joints in its own order, so joints are
// matched by name. KDL knows no mimic joints (it gives each its own column) and turns floating and
// planar joints into fixed ones.

#include <gtest/gtest.h>

#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/configuration_space.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/urdf.hpp"

namespace {

constexpr double kTolerance = 1e-10;

bool hasMimicJoints(const wbik::Model& model) {
  for (const wbik::JointSpec& j : model.spec().joints)
    if (j.mimic) return true;
  return false;
}

bool hasFloatingOrPlanarJoints(const wbik::Model& model) {
  for (const wbik::JointSpec& j : model.spec().joints)
    if (j.type == wbik::JointType::Floating || j.type == wbik::JointType::Planar) return true;
  return false;
}

// How KDL's joint values follow from wbik's coordinates: q_kdl = M q + offset, so that the
// Jacobians relate as J_wbik = J_kdl M. Mimic joints give M entries other than 0 and 1.
struct JointMap {
  Eigen::MatrixXd M;
  Eigen::VectorXd offset;
  std::vector<bool> represented;  // per wbik coordinate: does KDL know it?
};

JointMap mapJoints(const wbik::Model& model, const KDL::Tree& tree) {
  JointMap map;
  const int nj = static_cast<int>(tree.getNrOfJoints());
  map.M.setZero(nj, model.nv());
  map.offset.setZero(nj);
  map.represented.assign(static_cast<std::size_t>(model.nv()), false);
  int mapped = 0;
  for (const auto& [name, element] : tree.getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
    if (joint.getType() == KDL::Joint::Fixed) continue;
    const int k = static_cast<int>(GetTreeElementQNr(element));
    const auto e = static_cast<std::size_t>(model.jointIndex(joint.getName()));
    const int dof = model.jointDofs()[e];
    map.M(k, dof) = model.mimicMultipliers()[e];
    map.offset[k] = model.mimicOffsets()[e];
    map.represented[static_cast<std::size_t>(dof)] = true;
    ++mapped;
  }
  EXPECT_EQ(mapped, nj);
  return map;
}

// Compares every link's world pose and frame Jacobian at `configurations` random configurations;
// the coordinates KDL cannot represent (floating and planar joints) stay at zero (identity).
void compareWithKdl(const std::string& path, int configurations, unsigned seed) {
  SCOPED_TRACE(path);
  const wbik::Model model = wbik::loadUrdfFile(path);
  KDL::Tree tree;
  // kdl_parser warns on stderr about things irrelevant here (root link inertia, floating joints).
  testing::internal::CaptureStderr();
  const bool parsed = kdl_parser::treeFromFile(path, tree);
  const std::string kdl_messages = testing::internal::GetCapturedStderr();
  ASSERT_TRUE(parsed) << "kdl_parser cannot read " << path << ": " << kdl_messages;
  ASSERT_EQ(tree.getRootSegment()->first, model.rootName());
  const JointMap map = mapJoints(model, tree);
  for (int i = 0; i < model.nv(); ++i) {
    if (!map.represented[static_cast<std::size_t>(i)]) {
      const std::string& name = model.dofNames()[static_cast<std::size_t>(i)];
      ASSERT_TRUE(hasFloatingOrPlanarJoints(model)) << name << " is unknown to KDL";
    }
  }

  KDL::TreeFkSolverPos_recursive fk(tree);
  KDL::TreeJntToJacSolver jacobian_solver(tree);
  wbik::Data data(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
  KDL::JntArray q_kdl(tree.getNrOfJoints());
  KDL::Jacobian J_kdl(tree.getNrOfJoints());
  std::mt19937 rng(seed);
  int compared_frames = 0;
  double pose_error = 0.0, jacobian_error = 0.0;
  for (int trial = 0; trial < configurations; ++trial) {
    Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    // KDL's joints are wbik's scalar coordinates, seen from the velocity side (M has nv columns);
    // the coordinates KDL does not know sit at zero, a floating base at the identity.
    Eigen::VectorXd scalar = Eigen::VectorXd::Zero(model.nv());
    for (int i = 0; i < model.nv(); ++i) {
      const int p = model.positionIndexOfVelocity()[static_cast<std::size_t>(i)];
      if (!map.represented[static_cast<std::size_t>(i)]) {
        if (p >= 0) q[p] = 0.0;
        continue;
      }
      scalar[i] = q[p];
    }
    for (int f : model.floatingJoints()) {
      const int qi = model.jointPositionIndices()[static_cast<std::size_t>(f)];
      q.segment<7>(qi) = wbik::neutralConfiguration(model).segment<7>(qi);
    }
    q_kdl.data = map.M * scalar + map.offset;
    wbik::forwardKinematics(model, data, q);

    for (int f = 0; f < model.numFrames(); ++f) {
      const wbik::Frame& frame = model.frame(f);
      if (frame.type != wbik::FrameType::Body) continue;
      KDL::Frame pose;
      ASSERT_GE(fk.JntToCart(q_kdl, pose, frame.name), 0) << frame.name;
      Eigen::Matrix4d kdl_pose = Eigen::Matrix4d::Identity();
      for (int r = 0; r < 3; ++r) {
        kdl_pose(r, 3) = pose.p(r);
        for (int c = 0; c < 3; ++c)
          kdl_pose(r, c) = pose.M(r, c);
      }
      const double pose_difference =
          (data.frame_pose[static_cast<std::size_t>(f)].matrix() - kdl_pose).cwiseAbs().maxCoeff();
      EXPECT_LT(pose_difference, kTolerance) << "pose of " << frame.name << ", trial " << trial;
      pose_error = std::max(pose_error, pose_difference);

      ASSERT_GE(jacobian_solver.JntToJac(q_kdl, J_kdl, frame.name), 0) << frame.name;
      wbik::frameJacobian(model, data, f, J);
      const Eigen::MatrixXd expected = J_kdl.data * map.M;
      for (int i = 0; i < model.nv(); ++i) {
        if (!map.represented[static_cast<std::size_t>(i)]) continue;
        const double difference = (J.col(i) - expected.col(i)).cwiseAbs().maxCoeff();
        EXPECT_LT(difference, kTolerance)
            << "Jacobian of " << frame.name << ", column "
            << model.dofNames()[static_cast<std::size_t>(i)] << ", trial " << trial << ": wbik "
            << J.col(i).transpose() << ", KDL " << expected.col(i).transpose();
        jacobian_error = std::max(jacobian_error, difference);
      }
      ++compared_frames;
    }
  }
  EXPECT_GT(compared_frames, 0);
  std::printf("[ KDL      ] %s: %d link poses and 6x%d Jacobians, max differences %.1e, %.1e\n",
              std::filesystem::path(path).filename().c_str(), compared_frames, model.nv(),
              pose_error, jacobian_error);
}

std::vector<std::string> sharedUrdfs() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(wbik_test::sharedUrdfDir()))
    if (entry.path().extension() == ".urdf") paths.push_back(entry.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(UrdfKdl, Asimo21AgreesWithKdl) {
  const std::string path = wbik_test::modelPath("asimo21.urdf");
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " is part of the repository";
  const wbik::Model model = wbik::loadUrdfFile(path);
  ASSERT_EQ(model.nq(), 21);
  ASSERT_FALSE(hasMimicJoints(model));
  compareWithKdl(path, 20, 21);
}

TEST(UrdfKdl, EveryMimicFreeSharedUrdfAgreesWithKdl) {
  if (!wbik_test::haveSharedUrdfs())
    GTEST_SKIP() << "no URDF corpus at " << wbik_test::sharedUrdfDir();
  int files = 0;
  unsigned seed = 1;
  for (const std::string& path : sharedUrdfs()) {
    if (hasMimicJoints(wbik::loadUrdfFile(path))) continue;
    compareWithKdl(path, 20, seed++);
    ++files;
  }
  EXPECT_GE(files, 1);
}

// Beyond what KDL models itself: with each mimic joint's KDL value set to multiplier * q + offset,
// wbik's Jacobian column of a master coordinate is the multiplier-weighted sum of KDL's columns.
TEST(UrdfKdl, SharedUrdfsWithMimicJointsAgreeThroughTheMimicMap) {
  if (!wbik_test::haveSharedUrdfs())
    GTEST_SKIP() << "no URDF corpus at " << wbik_test::sharedUrdfDir();
  int files = 0;
  unsigned seed = 100;
  for (const std::string& path : sharedUrdfs()) {
    if (!hasMimicJoints(wbik::loadUrdfFile(path))) continue;
    compareWithKdl(path, 20, seed++);
    ++files;
  }
  EXPECT_GE(files, 1);
}

}  // namespace
