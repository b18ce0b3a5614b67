// The joint limits inside Solver::step (docs/limits.md): no position, velocity or acceleration
// limit is ever exceeded, the task scale is the largest feasible (brute force on the panda arm
// and on planar chains),
// steps inside the limits are eq. 2 as it stands, and a start outside the limits is driven back.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "support/brute_force_scale.hpp"
#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace {

constexpr double kTolerance = 1e-12;

// The bodies furthest from the root: the tips a user would reach with.
std::vector<std::string> tipFrames(const wbik::Model& model, int count) {
  std::vector<int> depth(static_cast<std::size_t>(model.numFrames()), 0);
  std::vector<std::pair<int, int>> tips;
  for (int f = 1; f < model.numFrames(); ++f) {
    const wbik::Frame& frame = model.frame(f);
    if (frame.type != wbik::FrameType::Body || frame.parent_joint < 0) continue;
    int d = 0;
    for (int j = frame.parent_joint; j >= 0; j = model.parents()[static_cast<std::size_t>(j)])
      ++d;
    tips.push_back({-d, f});
  }
  std::sort(tips.begin(), tips.end());
  std::vector<std::string> names;
  for (const auto& t : tips) {
    const std::string& name = model.frame(t.second).name;
    if (static_cast<int>(names.size()) < count) names.push_back(name);
  }
  return names;
}

// q-dot of the last step against every limit, from the q it started at.
void expectWithinLimits(const wbik::Model& model, const wbik::Solver& solver,
                        const Eigen::VectorXd& q_before, const Eigen::VectorXd& qdot_before,
                        double dt, const wbik::SolverOptions& options, const std::string& what) {
  const Eigen::VectorXd& qdot = solver.jointVelocity();
  for (int i = 0; i < model.nv(); ++i) {
    if (solver.heldOut(i)) continue;
    const std::size_t u = static_cast<std::size_t>(i);
    ASSERT_TRUE(std::isfinite(qdot[i])) << what;
    if (model.velocityBounded(i)) {
      const int p = model.positionIndexOfVelocity()[u];
      const double next = q_before[p] + dt * qdot[i];
      ASSERT_GE(next, model.lowerLimitOfVelocity(i) + options.position_margin - kTolerance)
          << what << ", " << model.velocityNames()[u];
      ASSERT_LE(next, model.upperLimitOfVelocity(i) - options.position_margin + kTolerance)
          << what << ", " << model.velocityNames()[u];
    }
    ASSERT_LE(std::abs(qdot[i]), model.velocityLimits()[i] + kTolerance)
        << what << ", " << model.velocityNames()[u];
    if (options.acceleration_limits.size()) {
      ASSERT_LE(std::abs(qdot[i] - qdot_before[i]),
                options.acceleration_limits[i] * dt + kTolerance)
          << what << ", " << model.velocityNames()[u];
    }
  }
}

TEST(SolverLimits, NoLimitIsExceededOnTheRobotsOfTheSharedCorpus) {
  if (!wbik_test::haveSharedUrdfs()) GTEST_SKIP() << "../shared/urdf not present";
  std::mt19937 rng(1414);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int models = 0, saturated_steps = 0, scaled_steps = 0, steps = 0;
  for (const auto& entry : std::filesystem::directory_iterator(wbik_test::sharedUrdfDir())) {
    if (entry.path().extension() != ".urdf") continue;
    wbik::Model model;
    try {
      model = wbik::loadUrdfFile(entry.path().string());
    } catch (const std::exception&) {
      continue;  // test_urdf covers what loads
    }
    if (model.nv() < 3) continue;
    ++models;
    const std::string name = entry.path().filename().string();
    const std::vector<std::string> tips = tipFrames(model, 2);
    for (int trial = 0; trial < 4; ++trial) {
      wbik::TaskSet tasks;
      std::vector<wbik::PositionTask*> reach;
      for (const std::string& tip : tips)
        reach.push_back(&tasks.add<wbik::PositionTask>(model, tip));
      const wbik::JointLimitCost cost(model);
      wbik::SolverOptions options;
      options.position_margin = trial == 1 ? 0.01 : 0.0;
      if (trial >= 2) {  // tight acceleration limits on every coordinate
        options.acceleration_limits = Eigen::VectorXd::Constant(model.nv(), 5.0 + 20.0 * trial);
      }
      wbik::Solver solver(model, tasks, &cost, options);
      wbik::Data data(model);
      Eigen::VectorXd q = wbik::randomConfiguration(model, rng, 0.0);
      // Inside the margin (a start inside it is driven out at the velocity limit, tested below).
      for (int i = 0; i < model.nq(); ++i)
        if (model.bounded()[static_cast<std::size_t>(i)])
          q[i] = std::min(std::max(q[i], model.lowerLimits()[i] + options.position_margin),
                          model.upperLimits()[i] - options.position_margin);
      // Some coordinates start exactly on a limit (of the margin, when there is one).
      for (int i = 0; i < model.nq(); i += 3)
        if (model.bounded()[static_cast<std::size_t>(i)])
          q[i] = i % 2 ? model.upperLimits()[i] - options.position_margin
                       : model.lowerLimits()[i] + options.position_margin;
      wbik::forwardKinematics(model, data, q);
      for (wbik::PositionTask* task : reach) {
        const Eigen::Vector3d p =
            data.frame_pose[static_cast<std::size_t>(task->frame())].translation();
        task->setReference(p + 0.5 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
      }
      Eigen::VectorXd qdot_before = Eigen::VectorXd::Zero(model.nv());
      const double dt = trial == 3 ? 0.01 : 0.002;
      for (int k = 0; k < 150; ++k) {
        const Eigen::VectorXd q_before = q;
        const wbik::SolverStatus status = solver.step(data, q, dt);
        ASSERT_TRUE(status.ok()) << name;
        expectWithinLimits(model, solver, q_before, qdot_before, dt, options,
                           name + " trial " + std::to_string(trial) + " step " + std::to_string(k));
        for (int i = 0; i < model.nq(); ++i)
          if (model.bounded()[static_cast<std::size_t>(i)]) {
            ASSERT_GE(q[i], model.lowerLimits()[i]);
            ASSERT_LE(q[i], model.upperLimits()[i]);
          }
        ASSERT_GE(status.saturation.task_scale, 0.0);
        ASSERT_LE(status.saturation.task_scale, 1.0);
        saturated_steps += status.saturation.active();
        scaled_steps += status.saturation.task_scale < 1.0;
        ++steps;
        qdot_before = solver.jointVelocity();
      }
    }
  }
  EXPECT_GE(models, 5);
  // The limits were reached often, and the task scaled down in some steps.
  EXPECT_GT(saturated_steps, steps / 10);
  EXPECT_GT(scaled_steps, 0);
}

// A step in which no limit is reached is eq. 2 as it stands: the same q-dot as with the limits off.
TEST(SolverLimits, StepsInsideTheLimitsAreEquationTwoAsItStands) {
  const wbik::Model& model = wbik_test::asimo();
  auto make = [&](bool limits) {
    wbik::SolverOptions options;
    options.clamp_position = options.clamp_velocity = limits;
    return options;
  };
  wbik::TaskSet tasks_a, tasks_b;
  auto& a = tasks_a.add<wbik::PositionTask>(model, "r_hand_ref");
  auto& b = tasks_b.add<wbik::PositionTask>(model, "r_hand_ref");
  const wbik::JointLimitCost cost(model);
  wbik::Solver with(model, tasks_a, &cost, make(true)), without(model, tasks_b, &cost, make(false));
  wbik::Data data_a(model), data_b(model);
  std::mt19937 rng(7);
  int inside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // Near the cost's zero points, where its null-space term is slow.
    const Eigen::VectorXd random = wbik::randomConfiguration(model, rng, 0.1);
    Eigen::VectorXd q = model.zeroPoints() + 0.1 * (random - model.zeroPoints()), q_b = q;
    wbik::forwardKinematics(model, data_a, q);
    const Eigen::Vector3d p =
        data_a.frame_pose[static_cast<std::size_t>(model.frameIndex("r_hand_ref"))].translation();
    const Eigen::Vector3d target = p + Eigen::Vector3d(0.0005, -0.0003, 0.0004) * (trial % 5);
    a.setReference(target);
    b.setReference(target);
    const wbik::SolverStatus status = with.step(data_a, q, 0.002);
    ASSERT_TRUE(status.ok() && without.step(data_b, q_b, 0.002).ok());
    if (status.saturation.active()) continue;
    ++inside;
    EXPECT_EQ(status.saturation.task_scale, 1.0);
    for (int i = 0; i < model.nv(); ++i)
      ASSERT_EQ(with.jointVelocity()[i], without.jointVelocity()[i]) << trial;
  }
  EXPECT_GT(inside, 100);
}

// The panda arm against brute force: the solver's task scale is the largest feasible one for
// the box of the step, and when it is 1 the task is met exactly.
TEST(SolverLimits, TaskScaleIsTheLargestFeasibleOnThePandaArm) {
  if (!wbik_test::haveSharedUrdfs()) GTEST_SKIP() << "../shared/urdf not present";
  const wbik::Model model = wbik::loadUrdfFile(wbik_test::sharedUrdfDir() + "/panda.urdf");
  ASSERT_LE(model.nv(), 9);
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, tipFrames(model, 1).front());
  wbik::SolverOptions options;
  wbik::Solver solver(model, tasks, nullptr, options);  // no null-space term: the LP alone
  wbik::Data data(model);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dt = 0.002;
  int compared = 0, scaled = 0, full = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Eigen::VectorXd q = wbik::randomConfiguration(model, rng, 0.05);
    wbik::forwardKinematics(model, data, q);
    const Eigen::Vector3d p = data.frame_pose[static_cast<std::size_t>(tip.frame())].translation();
    tip.setReference(p + (trial % 3 == 0 ? 0.002 : 0.02) *
                             Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    const Eigen::VectorXd q_before = q;
    const wbik::SolverStatus status = solver.step(data, q, dt);
    ASSERT_TRUE(status.ok());
    if (status.damped) continue;  // brute force solves the undamped problem
    const int m = status.task_rows;
    const Eigen::MatrixXd J = solver.jacobian().topRows(m);
    const Eigen::VectorXd x = (options.gain / dt) * solver.taskError().head(m);
    const Eigen::VectorXd& lo = solver.velocityBounds().lower();
    const Eigen::VectorXd& hi = solver.velocityBounds().upper();
    const double best = wbik_test::bruteForceScale(J, x, solver.inverseWeights(), lo, hi);
    const double s = status.saturation.task_scale;
    EXPECT_NEAR(s, best, 1e-9) << "trial " << trial;
    if (s == 1.0) {
      EXPECT_LT((J * solver.jointVelocity() - x).cwiseAbs().maxCoeff(), 1e-9) << trial;
    }
    ++compared;
    scaled += best < 1.0;
    full += best == 1.0 && status.saturation.active();
  }
  EXPECT_GT(compared, 40);
  EXPECT_GT(scaled, 5);  // both regimes: limited, and saturated with the task met
  EXPECT_GT(full, 0);
}

// A start outside the position limits is not an infeasible problem: the coordinate returns at
// its velocity limit (no jump back into the range), and the status names the position limit.
// A planar chain of revolute joints about z: joint i sits at the end of link offset i-1 (the
// first at the origin), and the frame "tip" at the last offset. Position limits [lower, upper]
// and velocity limits per joint.
wbik::Model planarChain(const std::vector<Eigen::Vector2d>& offsets, const Eigen::VectorXd& lower,
                        const Eigen::VectorXd& upper, const Eigen::VectorXd& velocity) {
  const int n = static_cast<int>(lower.size());
  wbik::ModelBuilder b;
  b.addLink({"base"});
  for (int i = 0; i < n; ++i) {
    const std::string link = "link" + std::to_string(i);
    b.addLink({link, 1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.01});
    wbik::JointSpec j;
    j.name = "j" + std::to_string(i);
    j.parent = i == 0 ? "base" : "link" + std::to_string(i - 1);
    j.child = link;
    if (i > 0) j.origin.translation() << offsets[std::size_t(i - 1)], 0.0;
    j.axis = Eigen::Vector3d::UnitZ();
    j.lower = lower[i];
    j.upper = upper[i];
    j.velocity = velocity[i];
    b.addJoint(j);
  }
  Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
  tip.translation() << offsets.back(), 0.0;
  b.addFrame("tip", "link" + std::to_string(n - 1), tip);
  return b.build();
}

const wbik::Axes kPlane({wbik::Axis::X, wbik::Axis::Y});

// The counterexample to greedy saturation in the null space, as a robot: a planar 3R chain
// whose tip Jacobian at q = 0 is J = [[-0.9, -0.4, 0.4], [0.9, 0.7, 0.3]] (column i is
// z x (tip - joint i)), W = I, xdot = [0.4, -1.3] (dt = 1, gain 1) and the q-dot box
// lo = [-0.3, -1.9, -0.7], hi = [1.6, 1.0, 1.4] from the position limits. Greedy saturation
// fixes j0 first and ends at s ~ 0.83; holding j2 alone at its bound meets the task exactly.
TEST(SolverLimits, ThePlanarCounterexampleToGreedySaturationMeetsItsTask) {
  const Eigen::Vector3d lo(-0.3, -1.9, -0.7), hi(1.6, 1.0, 1.4);
  const wbik::Model model =
      planarChain({{0.2, 0.5}, {0.4, 0.8}, {0.3, -0.4}}, lo, hi, Eigen::Vector3d::Constant(100.0));
  wbik::TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip", Eigen::Vector3d::Zero(), "", kPlane);
  wbik::SolverOptions options;
  options.singular_threshold = 0.0;  // the undamped problem
  wbik::Solver solver(model, tasks, nullptr, options);
  solver.setInverseWeights(Eigen::Vector3d::Ones());
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  tip.setReference(Eigen::Vector2d(0.9 + 0.4, 0.9 - 1.3));  // the tip is at (0.9, 0.9)
  const wbik::SolverStatus status = solver.step(data, q, 1.0);
  ASSERT_TRUE(status.ok());
  Eigen::MatrixXd J(2, 3);
  J << -0.9, -0.4, 0.4, 0.9, 0.7, 0.3;
  ASSERT_LT((solver.jacobian().topRows(2) - J).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector2d x(0.4, -1.3);
  EXPECT_EQ(status.saturation.task_scale, 1.0);
  EXPECT_LT((J * solver.jointVelocity() - x).cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(status.saturation.count, 1);
  EXPECT_EQ(status.saturation.coordinates[0].dof, 2);
  EXPECT_EQ(status.saturation.coordinates[0].limit, wbik::LimitKind::Position);
  EXPECT_NEAR(wbik_test::bruteForceScale(J, x, Eigen::Vector3d::Ones(), lo, hi), 1.0, 1e-12);
  // Eq. 2 alone leaves the box (so the test is about saturation): j0 would exceed its upper one.
  EXPECT_FALSE(solver.velocityBounds().contains(
      Eigen::VectorXd(J.transpose() * (J * J.transpose()).ldlt().solve(x)).data()));
}

// Planar chains of 3 to 7 joints against brute force, one and two point tasks, tight velocity
// limits and starts on or next to a position limit: the solver's task scale is the largest
// feasible one, and when s = 1 is feasible the tasks are met to 1e-9.
// The velocity of one step with the tip's task alone, from a copy of q.
Eigen::VectorXd tipAloneVelocity(const wbik::Model& model, const wbik::PositionTask& tip,
                                 wbik::Data& data, const Eigen::VectorXd& q_before_step,
                                 double dt) {
  wbik::TaskSet alone;
  alone.add<wbik::PositionTask>(model, "tip", Eigen::Vector3d::Zero(), "", kPlane)
      .setReference(tip.reference());
  wbik::Solver solver(model, alone, nullptr);
  Eigen::VectorXd q = q_before_step;
  EXPECT_TRUE(solver.step(data, q, dt).ok());
  return solver.jointVelocity();
}

TEST(SolverLimits, TaskScaleIsTheLargestFeasibleOnPlanarChains) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), positive(0.0, 1.0);
  const double dt = 0.01;
  int compared = 0, scaled = 0, full = 0, two_tasks = 0;
  for (int n = 3; n <= 7; ++n) {
    std::vector<Eigen::Vector2d> offsets;
    Eigen::VectorXd lower(n), upper(n), velocity(n);
    for (int i = 0; i < n; ++i) {
      offsets.push_back(Eigen::Vector2d(0.1 + 0.2 * positive(rng), 0.05 * unit(rng)));
      lower[i] = -0.5 - 2.0 * positive(rng);
      upper[i] = 0.5 + 2.0 * positive(rng);
      velocity[i] = 0.3 + 2.0 * positive(rng);
    }
    const wbik::Model model = planarChain(offsets, lower, upper, velocity);
    for (const bool second : {false, true}) {
      if (second && n < 5) continue;
      wbik::TaskSet tasks;
      auto& tip = tasks.add<wbik::PositionTask>(model, "tip", Eigen::Vector3d::Zero(), "", kPlane);
      wbik::PositionTask* middle = nullptr;
      if (second)
        middle = &tasks.add<wbik::PositionTask>(model, "link" + std::to_string(n / 2 - 1),
                                                Eigen::Vector3d::Zero(), "", kPlane);
      wbik::Solver solver(model, tasks, nullptr);
      wbik::Data data(model);
      for (int trial = 0; trial < 40; ++trial) {
        Eigen::VectorXd q = wbik::randomConfiguration(model, rng, 0.0);
        for (int i = 0; i < n; ++i) {  // some coordinates on a limit, or just inside it
          const double r = positive(rng);
          if (r < 0.15) q[i] = lower[i];
          if (r > 0.85) q[i] = upper[i] - 1e-3 * positive(rng);
        }
        wbik::forwardKinematics(model, data, q);
        const double reach = trial % 4 == 0 ? 0.002 : trial % 4 == 1 ? 0.01 : 0.05;
        auto target = [&](const wbik::PositionTask& task) -> Eigen::Vector2d {
          return data.frame_pose[std::size_t(task.frame())].translation().head<2>() +
                 reach * Eigen::Vector2d(unit(rng), unit(rng));
        };
        tip.setReference(target(tip));
        if (middle) middle->setReference(target(*middle));
        const Eigen::VectorXd q_before = q;
        if (n == 7 && trial == 32) setenv("DBG", "1", 1);
        const wbik::SolverStatus status = solver.step(data, q, dt);
        unsetenv("DBG");
        ASSERT_TRUE(status.ok());
        if (status.damped) continue;  // brute force solves the undamped problem
        const int m = status.task_rows;
        const Eigen::MatrixXd J = solver.jacobian().topRows(m);
        const Eigen::VectorXd x = (solver.options().gain / dt) * solver.taskError().head(m);
        const Eigen::VectorXd& lo = solver.velocityBounds().lower();
        const Eigen::VectorXd& hi = solver.velocityBounds().upper();
        const Eigen::VectorXd& w = solver.inverseWeights();
        // The tip first: its scale is the largest feasible for its rows alone.
        const double best = wbik_test::bruteForceScale(J.topRows(2), x.head(2), w, lo, hi);
        EXPECT_NEAR(status.saturation.task_scales[0], best, 1e-9)
            << "n " << n << ", trial " << trial;
        if (best == 1.0) {
          EXPECT_LT((J.topRows(2) * solver.jointVelocity() - x.head(2)).cwiseAbs().maxCoeff(), 1e-9)
              << "n " << n << ", trial " << trial;
        }
        if (second && best == 1.0) {
          // Then the middle link, from where the tip's solve ended (the same step without it),
          // with the tip's rows held: the largest feasible scale of the stacked rows from there.
          const Eigen::VectorXd tip_only = tipAloneVelocity(model, tip, data, q_before, dt);
          const double best_middle = wbik_test::bruteForceScale(J, x, w, lo, hi, &tip_only);
          EXPECT_NEAR(status.saturation.task_scales[1], best_middle, 1e-9)
              << "n " << n << ", trial " << trial;
          if (best_middle == 1.0) {
            EXPECT_LT((J * solver.jointVelocity() - x).cwiseAbs().maxCoeff(), 1e-9)
                << "n " << n << ", trial " << trial;
          }
        }
        ++compared;
        scaled += best < 1.0;
        full += best == 1.0 && status.saturation.active();
        two_tasks += second;
      }
    }
  }
  EXPECT_GT(compared, 250);
  EXPECT_GT(scaled, 20);  // both regimes: limited, and saturated with the tasks met
  EXPECT_GT(full, 20);
  EXPECT_GT(two_tasks, 60);
  std::printf("%d steps compared, %d scaled, %d saturated with the tasks met, %d with two tasks\n",
              compared, scaled, full, two_tasks);
}

TEST(SolverLimits, AStartOutsideTheLimitsIsDrivenBackWithoutAJump) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::TaskSet tasks;
  auto& hand = tasks.add<wbik::PositionTask>(model, "r_hand_ref");
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  wbik::forwardKinematics(model, data, q);
  hand.setReference(
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("r_hand_ref"))].translation());
  const int elbow = model.dofIndex("r_elbow");
  const double upper = model.upperLimits()[elbow], v = model.velocityLimits()[elbow];
  q[elbow] = upper + 0.05;
  const double dt = 0.002;
  int steps = 0;
  while (q[elbow] > upper && steps < 1000) {
    const double before = q[elbow];
    const wbik::SolverStatus status = solver.step(data, q, dt);
    ASSERT_TRUE(status.ok());
    ASSERT_NEAR(q[elbow], before - v * dt, 1e-12) << "returns at its velocity limit";
    ASSERT_GE(status.saturation.count, 1);
    // Until the last step, only the position limit holds it (the box is the single point -v).
    const bool pinned = before - v * dt > upper;
    bool named = false;
    for (int k = 0; k < status.saturation.listed(); ++k) {
      const wbik::SaturatedCoordinate& c =
          status.saturation.coordinates[static_cast<std::size_t>(k)];
      named |= c.dof == elbow && (!pinned || c.limit == wbik::LimitKind::Position);
    }
    ASSERT_TRUE(named) << wbik::toString(status.saturation, model.velocityNames());
    ++steps;
  }
  EXPECT_NEAR(steps, std::ceil(0.05 / (v * dt)), 1.0);
  const wbik::SolverStatus status = solver.step(data, q, dt);
  EXPECT_LE(q[elbow], upper);
  EXPECT_TRUE(status.ok());
}

TEST(SolverLimits, DescribeNamesTheSaturatedCoordinates) {
  wbik::SaturationReport report;
  report.task_scale = 0.5;
  report.full_null_space = false;
  report.add(1, wbik::LimitKind::Velocity, wbik::BoundSide::Upper);
  report.add(0, wbik::LimitKind::Position, wbik::BoundSide::Lower);
  const std::vector<std::string> names = {"head_1", "head_2"};
  EXPECT_EQ(wbik::toString(report, names),
            "task scale 0.500, null space cut, 2 saturated: head_2 (velocity, upper), head_1 "
            "(position, lower)");
  char tiny[8];
  EXPECT_GT(wbik::describe(report, &names, tiny, sizeof tiny), 8);
  EXPECT_EQ(std::string(tiny), "task sc");
  report.first_scaled_task = 2;
  report.rank_lost = true;
  EXPECT_EQ(wbik::toString(report, names),
            "task scale 0.500 from task 2 on, a task direction lost (damped), null space cut, 2 "
            "saturated: head_2 (velocity, upper), head_1 (position, lower)");
}

}  // namespace
