#include "wbik/random_configuration.hpp"

#include <gtest/gtest.h>

#include "support/test_support.hpp"
#include "wbik/model_builder.hpp"

namespace {

TEST(RandomConfiguration, StaysInsideTheLimitsWithTheMargin) {
  const wbik::Model& model = wbik_test::asimo();
  std::mt19937 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng, 0.1);
    for (int i = 0; i < model.nq(); ++i) {
      const double range = model.upperLimits()[i] - model.lowerLimits()[i];
      ASSERT_GE(q[i], model.lowerLimits()[i] + 0.1 * range);
      ASSERT_LE(q[i], model.upperLimits()[i] - 0.1 * range);
    }
  }
}

TEST(RandomConfiguration, UnboundedCoordinatesAreAnglesAndTheDrawIsRepeatable) {
  wbik::ModelBuilder b;
  b.addLink({"base"}).addLink({"wheel"});
  wbik::JointSpec j;
  j.name = "spin";
  j.type = wbik::JointType::Continuous;
  j.parent = "base";
  j.child = "wheel";
  b.addJoint(j);
  const wbik::Model model = b.build();
  std::mt19937 a(7), c(7);
  double lowest = 10.0, highest = -10.0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, a);
    ASSERT_EQ(q, wbik::randomConfiguration(model, c));
    lowest = std::min(lowest, q[0]);
    highest = std::max(highest, q[0]);
  }
  EXPECT_GE(lowest, -3.1415927);
  EXPECT_LE(highest, 3.1415927);
  EXPECT_LT(lowest, -3.0);  // the whole circle is covered
  EXPECT_GT(highest, 3.0);
}

}  // namespace
