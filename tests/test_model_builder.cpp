#include <gtest/gtest.h>

#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"

namespace {

wbik::JointSpec revolute(const std::string& name, const std::string& parent,
                         const std::string& child, const Eigen::Vector3d& offset) {
  wbik::JointSpec j;
  j.name = name;
  j.type = wbik::JointType::Revolute;
  j.parent = parent;
  j.child = child;
  j.origin = Eigen::Translation3d(offset) * Eigen::Isometry3d::Identity();
  j.axis = Eigen::Vector3d::UnitZ();
  j.lower = -2.0;
  j.upper = 2.0;
  j.velocity = 1.0;
  return j;
}

TEST(ModelBuilder, PlanarTwoLinkArmMatchesHandComputedKinematics) {
  wbik::ModelBuilder b;
  b.addLink({"base"}).addLink({"upper"}).addLink({"lower"});
  b.addJoint(revolute("shoulder", "base", "upper", Eigen::Vector3d::Zero()));
  b.addJoint(revolute("elbow", "upper", "lower", Eigen::Vector3d(0.5, 0, 0)));
  b.addFrame("tip", "lower", Eigen::Translation3d(0.3, 0, 0) * Eigen::Isometry3d::Identity());
  const wbik::Model model = b.build();
  ASSERT_EQ(model.nq(), 2);
  wbik::Data data(model);
  const Eigen::Vector2d q(0.4, -1.1);
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d tip =
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
  EXPECT_NEAR(tip.x(), 0.5 * std::cos(0.4) + 0.3 * std::cos(0.4 - 1.1), 1e-14);
  EXPECT_NEAR(tip.y(), 0.5 * std::sin(0.4) + 0.3 * std::sin(0.4 - 1.1), 1e-14);
  Eigen::Matrix3Xd J(3, 2);
  wbik::pointJacobian(model, data, model.frameIndex("tip"), Eigen::Vector3d::Zero(), J);
  EXPECT_NEAR(J(0, 0), -tip.y(), 1e-14);
  EXPECT_NEAR(J(1, 1), 0.3 * std::cos(0.4 - 1.1), 1e-14);
  EXPECT_THROW(model.frameIndex("tipp"), wbik::ModelError);
}

}  // namespace
