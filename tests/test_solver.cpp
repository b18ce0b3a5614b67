#include "wbik/solver.hpp"

#include <gtest/gtest.h>

#include <random>

#include "support/arm_model.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

Eigen::VectorXd randomVector(int n, std::mt19937& rng) {
  std::normal_distribution<double> d;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i)
    v[i] = d(rng);
  return v;
}

struct SolveFixture : ::testing::Test {
  wbik::Model model = wbik_test::makeArm(9);
  wbik::TaskSet tasks;
  std::mt19937 rng{42};
  SolveFixture() {
    for (int k = 0; k < 2; ++k)
      tasks.add<wbik::PositionTask>(model, "tip");  // 6 rows of capacity
  }
};

TEST_F(SolveFixture, WeightedPseudoInverseIsARightInverseWithWeightedMinimumNorm) {
  wbik::Solver solver(model, tasks, nullptr);
  std::uniform_real_distribution<double> weight(0.2, 4.0);
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 1 + trial % 6;
    Eigen::VectorXd w(model.nv());
    for (int i = 0; i < w.size(); ++i)
      w[i] = weight(rng);
    solver.setInverseWeights(w);
    Eigen::MatrixXd J(m, model.nv());
    for (int r = 0; r < m; ++r)
      J.row(r) = randomVector(model.nv(), rng).transpose();
    Eigen::MatrixXd Jpinv(model.nv(), m);
    Eigen::VectorXd qdot(model.nv());
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
    for (int k = 0; k < m; ++k) {
      ASSERT_TRUE(solver.solve(J, Eigen::VectorXd::Unit(m, k), zero, qdot).ok());
      Jpinv.col(k) = qdot;
    }
    EXPECT_LT((J * Jpinv - Eigen::MatrixXd::Identity(m, m)).cwiseAbs().maxCoeff(), 1e-9);
    // Eq. 3 written out densely.
    const Eigen::MatrixXd Winv = w.asDiagonal();
    const Eigen::MatrixXd dense = Winv * J.transpose() * (J * Winv * J.transpose()).inverse();
    EXPECT_LT((Jpinv - dense).cwiseAbs().maxCoeff(), 1e-9);
    // Weighted minimum norm: adding any null-space motion increases qdot^T W qdot.
    const Eigen::VectorXd xdot = randomVector(m, rng);
    const Eigen::VectorXd q0 = Jpinv * xdot;
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(model.nv(), model.nv()) - Jpinv * J;
    const Eigen::VectorXd Wdiag = w.cwiseInverse();
    auto wnorm = [&](const Eigen::VectorXd& v) { return v.dot(Wdiag.cwiseProduct(v)); };
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd z = N * randomVector(model.nv(), rng);
      EXPECT_GE(wnorm(q0 + z), wnorm(q0) - 1e-12);
      EXPECT_LT((J * z).norm(), 1e-9);
    }
  }
}

TEST_F(SolveFixture, NullSpaceTermMatchesEquation2AndDoesNotDisturbTheTask) {
  wbik::SolverOptions options;
  options.null_space_step = 0.7;
  wbik::Solver solver(model, tasks, nullptr, options);
  for (int trial = 0; trial < 50; ++trial) {
    const int m = 1 + trial % 6;
    Eigen::MatrixXd J(m, model.nv());
    for (int r = 0; r < m; ++r)
      J.row(r) = randomVector(model.nv(), rng).transpose();
    const Eigen::VectorXd g = randomVector(model.nv(), rng);
    const Eigen::VectorXd xdot = randomVector(m, rng);
    Eigen::VectorXd qdot(model.nv()), qnull(model.nv());
    ASSERT_TRUE(solver.solve(J, xdot, g, qdot).ok());
    ASSERT_TRUE(solver.solve(J, Eigen::VectorXd::Zero(m), g, qnull).ok());
    EXPECT_LT((J * qnull).norm(), 1e-9);  // J N qdot0 = 0
    const Eigen::MatrixXd Winv = solver.inverseWeights().asDiagonal();
    const Eigen::MatrixXd Jpinv = Winv * J.transpose() * (J * Winv * J.transpose()).inverse();
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(model.nv(), model.nv()) - Jpinv * J;
    const Eigen::VectorXd expected = Jpinv * xdot - 0.7 * N * Winv * g;  // eq. 2
    EXPECT_LT((qdot - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(JointLimitCost, GradientIsTheExactGradientOfTheValue) {
  const wbik::Model model = wbik_test::makeArm(9);
  wbik::ModelBuilder b(model);
  b.setZeroPoint("j2", 1.9).setZeroPoint("j3", -1.5);  // strongly asymmetric sides
  const wbik::Model asym = b.build();
  const wbik::JointLimitCost cost(asym);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.5);
  Eigen::VectorXd g(asym.nv());
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(asym.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng);
    cost.gradient(q, g);
    for (int i = 0; i < q.size(); ++i) {
      const double h = 1e-6;
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      EXPECT_NEAR(g[i], (cost.value(qp) - cost.value(qm)) / (2 * h), 1e-6);
    }
  }
  // Eq. 4's sides: at the upper limit the normalised deviation is 1, at the lower limit too.
  Eigen::VectorXd q = asym.zeroPoints();
  q[2] = 2.5;
  EXPECT_NEAR(cost.value(q), 0.5, 1e-12);
  q[2] = -2.0;
  EXPECT_NEAR(cost.value(q), 0.5, 1e-12);
}

TEST(Solver, JointLimitCostStrictlyDecreasesWithoutTasks) {
  const wbik::Model model = wbik_test::makeArm(7);
  wbik::TaskSet tasks;
  const wbik::JointLimitCost cost(model);
  wbik::SolverOptions options;
  options.null_space_step = 2.0;
  wbik::Solver solver(model, tasks, &cost, options);
  wbik::Data data(model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.9, 2.4);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng);
    double previous = cost.value(q);
    for (int k = 0; k < 100; ++k) {
      ASSERT_TRUE(solver.step(data, q, 0.01).ok());
      const double now = cost.value(q);
      ASSERT_LT(now, previous);
      previous = now;
    }
  }
}

TEST(Solver, ReachesReachableTargetsAndKeepsHeldOutCoordinatesExactly) {
  const wbik::Model model = wbik_test::makeArm(7);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  const wbik::JointLimitCost cost(model);
  wbik::SolverOptions options;
  options.null_space_step = 0.5;
  wbik::Solver solver(model, tasks, &cost, options);
  solver.setHeldOut({"j1", "j4"});
  wbik::Data data(model);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(model.nv()), goal(model.nv());
    for (int i = 0; i < q.size(); ++i)
      q[i] = u(rng), goal[i] = q[i] + 0.3 * u(rng);
    goal[1] = q[1];
    goal[4] = q[4];
    wbik::forwardKinematics(model, data, goal);
    tip.setReference(
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation());
    const double held1 = q[1], held4 = q[4];
    for (int k = 0; k < 1000; ++k)
      ASSERT_TRUE(solver.step(data, q, 0.01).ok());
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d reached =
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
    EXPECT_LT((reached - tip.reference()).norm(), 1e-6);
    EXPECT_EQ(q[1], held1);
    EXPECT_EQ(q[4], held4);
  }
}

TEST(Solver, HeldOutVelocityIsAppliedAndCompensated) {
  const wbik::Model model = wbik_test::makeArm(7);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::Solver solver(model, tasks, nullptr);
  solver.setHeldOut({"j0"});
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.3);
  wbik::forwardKinematics(model, data, q);
  tip.setReference(
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation());
  Eigen::VectorXd disturbance = Eigen::VectorXd::Zero(model.nv());
  disturbance[0] = 0.5;
  const double dt = 1e-3;
  for (int k = 0; k < 200; ++k)
    ASSERT_TRUE(solver.step(data, q, dt, disturbance).ok());
  EXPECT_NEAR(q[0], 0.3 + 200 * dt * 0.5, 1e-12);
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d reached =
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation();
  EXPECT_LT((reached - tip.reference()).norm(), 1e-5);
}

TEST(Solver, SingularAndOverdeterminedTasksStayFiniteAndReportDamping) {
  const wbik::Model model = wbik_test::makeArm(4);
  wbik::TaskSet tasks;
  auto& a = tasks.add<wbik::PositionTask>(model, "tip");
  auto& b = tasks.add<wbik::PositionTask>(model, "tip");  // duplicated: 6 rows, rank 3
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  // Stretched arm (all zero) and a target beyond reach.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv());
  a.setReference(Eigen::Vector3d(2.0, 0.0, 0.0));
  b.setReference(Eigen::Vector3d(2.0, 0.0, 0.0));
  for (int k = 0; k < 100; ++k) {
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    ASSERT_TRUE(status.ok());
    EXPECT_TRUE(status.damped);
    ASSERT_TRUE(q.allFinite());
    ASSERT_TRUE(solver.jointVelocity().allFinite());
  }
  // Rows > DoFs through solve().
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(6, model.nv());
  Eigen::VectorXd qdot(model.nv());
  const wbik::SolverStatus status =
      solver.solve(J, Eigen::VectorXd::Ones(6), Eigen::VectorXd::Zero(model.nv()), qdot);
  EXPECT_TRUE(status.ok());
  EXPECT_TRUE(status.damped);
  EXPECT_TRUE(qdot.allFinite());
}

TEST(Solver, RejectsBadInputWithoutChangingTheState) {
  const wbik::Model model = wbik_test::makeArm(5);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.2);
  tip.setReference(Eigen::Vector3d(0.5, 0.2, 0.1));
  Eigen::VectorXd bad = q;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd copy = bad;
  EXPECT_EQ(solver.step(data, bad, 0.01).code, wbik::StepCode::InvalidConfiguration);
  // Bit for bit, entry by entry: the NaN stays where it was and nothing else moves.
  for (Eigen::Index i = 0; i < bad.size(); ++i) {
    if (i == 2) {
      EXPECT_TRUE(std::isnan(bad[i]));
    } else {
      EXPECT_EQ(bad[i], copy[i]) << "entry " << i;
    }
  }
  Eigen::VectorXd short_q(3);
  EXPECT_EQ(solver.step(data, short_q, 0.01).code, wbik::StepCode::InvalidConfiguration);
  EXPECT_EQ(solver.step(data, q, 0.0).code, wbik::StepCode::InvalidTimeStep);
  EXPECT_EQ(solver.step(data, q, std::nan("")).code, wbik::StepCode::InvalidTimeStep);
  tip.setReference(Eigen::Vector3d(0.5, std::numeric_limits<double>::infinity(), 0.1));
  const Eigen::VectorXd before = q;
  EXPECT_EQ(solver.step(data, q, 0.01).code, wbik::StepCode::InvalidReference);
  EXPECT_EQ(q, before);
  tip.setReference(Eigen::Vector3d(0.5, 0.2, 0.1));
  EXPECT_EQ(solver.step(data, q, 0.01, Eigen::VectorXd::Zero(2)).code,
            wbik::StepCode::InvalidVelocity);
  EXPECT_TRUE(solver.step(data, q, 0.01).ok());
  EXPECT_THROW(tip.setReference(Eigen::VectorXd::Zero(2)), std::invalid_argument);
  wbik::SolverOptions o;
  o.gain = -1;
  EXPECT_THROW(wbik::Solver(model, tasks, nullptr, o), std::invalid_argument);
  EXPECT_THROW(solver.setInverseWeights(Eigen::VectorXd::Zero(model.nv())), std::invalid_argument);
  EXPECT_THROW(solver.setHeldOut({"j9"}), wbik::ModelError);
  tasks.add<wbik::PositionTask>(model, "tip");
  EXPECT_EQ(solver.step(data, q, 0.01).code, wbik::StepCode::TaskSetChanged);
  Eigen::VectorXd qdot(model.nv());
  EXPECT_EQ(solver
                .solve(Eigen::MatrixXd::Zero(3, 2), Eigen::VectorXd::Zero(3),
                       Eigen::VectorXd::Zero(model.nv()), qdot)
                .code,
            wbik::StepCode::SizeMismatch);
}

}  // namespace
