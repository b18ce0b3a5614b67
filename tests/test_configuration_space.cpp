// The configuration space of a floating base: integrate (the SE(3) exponential), difference (the
// logarithm), normalize, and their identities, each against an independent computation.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/configuration_space.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Twist = Eigen::Matrix<double, 6, 1>;
constexpr double kPi = 3.14159265358979323846;

// A floating base with an arm (revolute, prismatic) and a second floating body on it.
wbik::Model twoFloatingJoints() {
  wbik::ModelBuilder b;
  for (const char* name : {"world", "base", "arm", "slider", "object"})
    b.addLink({name});
  auto joint = [&](const char* name, wbik::JointType type, const char* parent, const char* child,
                   const Vector3d& offset) {
    wbik::JointSpec j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.origin = Isometry3d::Identity();
    j.origin.translation() = offset;
    j.origin.linear() = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    j.axis = Vector3d(0.2, 1.0, -0.4);
    j.lower = -1.0;
    j.upper = 1.5;
    b.addJoint(j);
  };
  joint("root", wbik::JointType::Floating, "world", "base", Vector3d(0.1, 0.0, 0.9));
  joint("shoulder", wbik::JointType::Revolute, "base", "arm", Vector3d(0.0, 0.2, 0.3));
  joint("rail", wbik::JointType::Prismatic, "arm", "slider", Vector3d(0.3, 0.0, 0.0));
  joint("held", wbik::JointType::Floating, "slider", "object", Vector3d(0.0, 0.1, 0.0));
  return b.build();
}

Isometry3d poseOf(const wbik::Model& model, const Eigen::VectorXd& q, const char* frame) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  return data.frame_pose[static_cast<std::size_t>(model.frameIndex(frame))];
}

Matrix3d hat(const Vector3d& w) {
  Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}

// exp of the 4 x 4 twist matrix by its power series (independent of Rodrigues' closed form).
Isometry3d seriesExp(const Twist& xi) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = hat(xi.tail<3>());
  X.topRightCorner<3, 1>() = xi.head<3>();
  Eigen::Matrix4d sum = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 60; ++k) {
    term = term * X / k;
    sum += term;
  }
  Isometry3d T;
  T.matrix() = sum;
  return T;
}

Twist randomTwist(std::mt19937& rng, double angle) {
  std::normal_distribution<double> normal;
  Twist xi;
  for (int i = 0; i < 6; ++i)
    xi[i] = normal(rng);
  xi.tail<3>() *= angle / xi.tail<3>().norm();
  return xi;
}

TEST(ConfigurationSpace, CountsAndNamesOfAFloatingJoint) {
  const wbik::Model model = twoFloatingJoints();
  EXPECT_EQ(model.nq(), 7 + 1 + 1 + 7);
  EXPECT_EQ(model.nv(), 6 + 1 + 1 + 6);
  EXPECT_EQ(model.dofNames(),
            (std::vector<std::string>{"root_x", "root_y", "root_z", "root_qx", "root_qy", "root_qz",
                                      "root_qw", "shoulder", "rail", "held_x", "held_y", "held_z",
                                      "held_qx", "held_qy", "held_qz", "held_qw"}));
  EXPECT_EQ(model.velocityNames(),
            (std::vector<std::string>{"root_vx", "root_vy", "root_vz", "root_wx", "root_wy",
                                      "root_wz", "shoulder", "rail", "held_vx", "held_vy",
                                      "held_vz", "held_wx", "held_wy", "held_wz"}));
  EXPECT_EQ(model.dofIndex("shoulder"), 7);
  EXPECT_EQ(model.velocityIndex("shoulder"), 6);
  EXPECT_EQ(model.velocityIndex("held_wz"), 13);
  EXPECT_EQ(model.positionIndexOfVelocity()[7], 8);
  EXPECT_EQ(model.velocityIndexOfPosition()[8], 7);
  EXPECT_EQ(model.positionIndexOfVelocity()[0], -1);
  EXPECT_THROW((void)model.velocityIndex("root_qw"), wbik::ModelError);
  EXPECT_FALSE(model.bounded()[3]);
  EXPECT_TRUE(model.bounded()[7]);
  EXPECT_FALSE(model.velocityBounded(3));
  EXPECT_TRUE(model.velocityBounded(6));
  EXPECT_EQ(model.zeroPoints()[6], 1.0) << "the identity rotation";
  EXPECT_EQ(model.velocityLimits().size(), model.nv());
}

TEST(ConfigurationSpace, ExpAndLogOfSo3AndSe3AreInverseAndMatchThePowerSeries) {
  std::mt19937 rng(1);
  for (double angle : {0.0, 1e-12, 1e-7, 1e-4, 1e-3, 0.5, 2.0, kPi - 1e-6, kPi - 1e-9}) {
    for (int k = 0; k < 20; ++k) {
      Twist xi = randomTwist(rng, angle);
      if (angle == 0.0) xi.tail<3>().setZero();
      Vector3d p;
      Quaterniond r;
      wbik::se3Exp(xi, p, r);
      EXPECT_NEAR(r.norm(), 1.0, 1e-15);
      const Isometry3d series = seriesExp(xi);
      EXPECT_LT((r.toRotationMatrix() - series.linear()).cwiseAbs().maxCoeff(), 1e-12) << angle;
      EXPECT_LT((p - series.translation()).cwiseAbs().maxCoeff(), 1e-12) << angle;
      const Twist back = wbik::se3Log(p, r);
      EXPECT_LT((back - xi).cwiseAbs().maxCoeff(), angle > 3.0 ? 1e-6 : 1e-11) << angle;
      EXPECT_LT((wbik::so3Log(Quaterniond(-r.coeffs())) - xi.tail<3>()).norm(),
                angle > 3.0 ? 1e-6 : 1e-11)
          << "q and -q are the same rotation";
    }
  }
  // Exactly pi: the rotation vector's direction up to its sign.
  const Vector3d axis = Vector3d(1, -2, 0.5).normalized();
  const Vector3d w = wbik::so3Log(Quaterniond(Eigen::AngleAxisd(kPi, axis)));
  EXPECT_NEAR(w.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-12);
}

TEST(ConfigurationSpace, IntegrateMovesTheBaseByTheExponentialOfItsBodyTwist) {
  // M(q (+) v dt) = M(q) exp(dt v^) for the base, independently through the power series; the
  // other coordinates move by dt v.
  const wbik::Model model = twoFloatingJoints();
  std::mt19937 rng(2);
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    Eigen::VectorXd v = Eigen::VectorXd::Random(model.nv()) * 2.0;
    const double dt = 0.37;
    Eigen::VectorXd q1(model.nq());
    ASSERT_TRUE(wbik::integrate(model, q, v, dt, q1));
    for (int f : model.floatingJoints()) {
      const int qi = model.jointPositionIndices()[static_cast<std::size_t>(f)];
      const int vi = model.jointDofs()[static_cast<std::size_t>(f)];
      Isometry3d M0 = Isometry3d::Identity(), M1 = Isometry3d::Identity();
      M0.translation() = q.segment<3>(qi);
      M0.linear() = Quaterniond(q[qi + 6], q[qi + 3], q[qi + 4], q[qi + 5]).toRotationMatrix();
      M1.translation() = q1.segment<3>(qi);
      M1.linear() = Quaterniond(q1[qi + 6], q1[qi + 3], q1[qi + 4], q1[qi + 5]).toRotationMatrix();
      const Isometry3d expected = M0 * seriesExp(dt * Twist(v.segment<6>(vi)));
      EXPECT_LT((M1.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_NEAR(q1.segment<4>(qi + 3).norm(), 1.0, 1e-15);
    }
    EXPECT_DOUBLE_EQ(q1[model.dofIndex("shoulder")],
                     q[model.dofIndex("shoulder")] + dt * v[model.velocityIndex("shoulder")]);
    EXPECT_DOUBLE_EQ(q1[model.dofIndex("rail")],
                     q[model.dofIndex("rail")] + dt * v[model.velocityIndex("rail")]);
    // In place gives the same.
    Eigen::VectorXd in_place = q;
    ASSERT_TRUE(wbik::integrate(model, in_place, v, dt, in_place));
    EXPECT_EQ(in_place, q1);
  }
}

TEST(ConfigurationSpace, TheBaseVelocityIsTheTwistInTheBaseFrame) {
  // d/dt of the base link's world pose at t = 0 along integrate(q, v, t): linear velocity R v_lin,
  // angular velocity R w (world), by central differences of forward kinematics.
  const wbik::Model model = twoFloatingJoints();
  std::mt19937 rng(3);
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    const Eigen::VectorXd v = Eigen::VectorXd::Random(model.nv());
    Eigen::VectorXd qp(model.nq()), qm(model.nq());
    wbik::integrate(model, q, v, h, qp);
    wbik::integrate(model, q, v, -h, qm);
    const Isometry3d T = poseOf(model, q, "base"), Tp = poseOf(model, qp, "base"),
                     Tm = poseOf(model, qm, "base");
    const Vector3d linear = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::AngleAxisd turn(Tp.linear() * Tm.linear().transpose());
    const Vector3d angular = turn.angle() * turn.axis() / (2 * h);
    EXPECT_LT((linear - T.linear() * v.head<3>()).norm(), 1e-7);
    EXPECT_LT((angular - T.linear() * v.segment<3>(3)).norm(), 1e-7);
  }
}

TEST(ConfigurationSpace, DifferenceInvertsIntegrateAndIsZeroOnTheSameConfiguration) {
  const wbik::Model model = twoFloatingJoints();
  std::mt19937 rng(4);
  Eigen::VectorXd v(model.nv()), back(model.nv()), q1(model.nq());
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    ASSERT_TRUE(wbik::difference(model, q, q, back));
    EXPECT_LT(back.cwiseAbs().maxCoeff(), 1e-15);
    // Rotations below pi (the logarithm's principal branch): difference(q, q (+) v) = v.
    for (int i = 0; i < model.nv(); ++i)
      v[i] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    ASSERT_TRUE(wbik::integrate(model, q, v, 1.0, q1));
    ASSERT_TRUE(wbik::difference(model, q, q1, back));
    EXPECT_LT((back - v).cwiseAbs().maxCoeff(), 1e-12);
    // And the other way round: q (+) (q1 (-) q) = q1 for any two configurations.
    const Eigen::VectorXd q2 = wbik::randomConfiguration(model, rng);
    ASSERT_TRUE(wbik::difference(model, q, q2, back));
    ASSERT_TRUE(wbik::integrate(model, q, back, 1.0, q1));
    EXPECT_LT((poseOf(model, q1, "object").matrix() - poseOf(model, q2, "object").matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-11);
  }
}

TEST(ConfigurationSpace, TheQuaternionStaysUnitOverAMillionSteps) {
  const wbik::Model model = twoFloatingJoints();
  Eigen::VectorXd q = wbik::neutralConfiguration(model);
  Eigen::VectorXd v(model.nv());
  v << 0.3, -0.2, 0.1, 1.7, -2.3, 0.9, 0.0, 0.0, 0.1, 0.2, 0.3, -3.1, 0.4, 2.2;
  double worst = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    wbik::integrate(model, q, v, 1e-3, q);
    for (int f : model.floatingJoints()) {
      const int qi = model.jointPositionIndices()[static_cast<std::size_t>(f)];
      worst = std::max(worst, std::abs(q.segment<4>(qi + 3).norm() - 1.0));
    }
  }
  EXPECT_LT(worst, 4e-16);
  // A constant twist for 1000 s: exp(1000 v^), whose rotation is periodic; compare with one step.
  Eigen::VectorXd once(model.nq());
  wbik::integrate(model, wbik::neutralConfiguration(model), v, 1000.0, once);
  EXPECT_LT((poseOf(model, q, "base").matrix() - poseOf(model, once, "base").matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-8);
}

TEST(ConfigurationSpace, NormalizeRescalesQuaternionsAndRefusesAZeroOne) {
  const wbik::Model model = twoFloatingJoints();
  std::mt19937 rng(5);
  Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
  const Eigen::VectorXd unit = q;
  q.segment<4>(3) *= 2.5;
  q.segment<4>(12) *= 0.1;
  ASSERT_TRUE(wbik::normalize(model, q));
  EXPECT_LT((q - unit).cwiseAbs().maxCoeff(), 1e-15);
  q.segment<4>(12).setZero();
  const Eigen::VectorXd zero = q;
  EXPECT_FALSE(wbik::normalize(model, q));
  EXPECT_EQ(q, zero) << "left unchanged";
}

TEST(ConfigurationSpace, WrongSizesAreRefusedAndNothingIsWritten) {
  const wbik::Model model = twoFloatingJoints();
  const Eigen::VectorXd q = wbik::neutralConfiguration(model);
  Eigen::VectorXd out = Eigen::VectorXd::Constant(model.nq(), 7.0);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(model.nv(), 7.0);
  EXPECT_FALSE(wbik::integrate(model, q, Eigen::VectorXd::Zero(model.nq()), 1.0, out));
  EXPECT_FALSE(wbik::integrate(model, q.head(model.nv()), v, 1.0, out));
  EXPECT_FALSE(wbik::difference(model, q, q.head(model.nv()), v));
  EXPECT_FALSE(wbik::normalize(model, out.head(3)));
  EXPECT_TRUE((out.array() == 7.0).all());
  EXPECT_TRUE((v.array() == 7.0).all());
}

TEST(ConfigurationSpace, RandomRotationsAreUniformOnSo3) {
  // For a uniform rotation, the angle's density is (1 - cos t) / pi on [0, pi]: its mean is
  // pi / 2 + 2 / pi and P(t < pi / 2) = (pi / 2 - 1) / pi.
  const wbik::Model model = twoFloatingJoints();
  std::mt19937 rng(6);
  const int n = 200000;
  double sum = 0.0;
  int below = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q = wbik::randomConfiguration(model, rng);
    ASSERT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-12);
    const double t = wbik::so3Log(Quaterniond(q[6], q[3], q[4], q[5])).norm();
    sum += t;
    below += t < kPi / 2;
  }
  EXPECT_NEAR(sum / n, kPi / 2 + 2 / kPi, 0.01);
  EXPECT_NEAR(static_cast<double>(below) / n, (kPi / 2 - 1) / kPi, 0.005);
}

}  // namespace
