// Attitude2DTask (eq. 8): the rows against finite differences of the body axis, the error
// convention, both singular cases (phi ~ 0 and phi ~ 180 deg) and closed-loop convergence.
// Its allocation check lives in test_attitude_1d_task.cpp (one counter per binary).

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/urdf.hpp"

#include "support/arm_model.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

wbik::Model wristArm() {
  return wbik_test::wristArm("tool");
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Eigen::Vector3d worldAxis(const wbik::Model& model, const Eigen::VectorXd& q, int frame,
                          const Eigen::Vector3d& axis) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  return data.frame_pose[static_cast<std::size_t>(frame)].linear() * axis;
}

Eigen::Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

/// The test's own small loop: qdot = J^T (J J^T + lambda I)^-1 xdot.
Eigen::VectorXd ikVelocity(const Eigen::MatrixXd& J, const Eigen::VectorXd& xdot) {
  Eigen::MatrixXd A = J * J.transpose();
  A.diagonal().array() += 1e-10;
  return J.transpose() * A.ldlt().solve(xdot);
}

struct Evaluation {
  Eigen::MatrixXd J;
  Eigen::Vector2d error;
};

Evaluation evaluate(wbik::Attitude2DTask& task, const wbik::Model& model,
                    const Eigen::VectorXd& q) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Evaluation ev{Eigen::MatrixXd::Zero(2, model.nv()), Eigen::Vector2d::Zero()};
  task.update(model, data, ev.J);
  Eigen::VectorXd e(2);
  task.error(e);
  ev.error = e;
  return ev;
}

void expectProperAuxiliaryFrame(const wbik::Attitude2DTask& task) {
  const Eigen::Matrix3d& A = task.auxiliaryRotation();
  EXPECT_TRUE(A.allFinite());
  EXPECT_LT((A * A.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(A.determinant(), 1.0, 1e-12);
  EXPECT_LT((A.row(2).transpose() - task.currentAxis()).norm(), 1e-15);
}

/// Rows against finite differences: a_dot = omega x a gives omega.x = -y.a_dot and
/// omega.y = x.a_dot, and phi_dot = -omega.y.
void checkJacobians(const wbik::Model& model, const std::string& frame,
                    const Eigen::Vector3d& body_axis, unsigned seed) {
  SCOPED_TRACE(frame);
  std::mt19937 rng(seed);
  wbik::Attitude2DTask task(model, frame, body_axis);
  const int f = model.frameIndex(frame);
  const Eigen::Vector3d body = body_axis.normalized();
  double worst_rows = 0.0, worst_angle = 0.0;
  int tested = 0;
  while (tested < 120) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    const Eigen::Vector3d target = randomUnit(rng);
    const double phi = angleBetween(worldAxis(model, q, f, body), target);
    if (phi < 1.0 * kDeg || phi > 179.0 * kDeg) continue;
    ++tested;
    task.setReferenceAxis(target);
    task.resetCommand();
    const Evaluation ev = evaluate(task, model, q);
    ASSERT_EQ(task.alignment(), wbik::AxisAlignment::Regular);
    EXPECT_NEAR(task.angle(), phi, 1e-12);
    expectProperAuxiliaryFrame(task);
    // The paper's frame: y along a_g x a_cmd.
    const Eigen::Vector3d a = task.currentAxis();
    const Eigen::Vector3d x = task.auxiliaryRotation().row(0), y = task.auxiliaryRotation().row(1);
    EXPECT_LT((y - a.cross(target).normalized()).norm(), 1e-12);
    const Eigen::MatrixXd da = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return worldAxis(model, p, f, body); },
        q);
    const Eigen::MatrixXd dphi = wbik_test::manifoldFiniteDifferenceJacobian(
        model,
        [&](const Eigen::VectorXd& p) {
          return Eigen::VectorXd::Constant(1, angleBetween(worldAxis(model, p, f, body), target));
        },
        q);
    worst_rows = std::max(worst_rows, (ev.J.row(0) + y.transpose() * da).cwiseAbs().maxCoeff());
    worst_rows = std::max(worst_rows, (ev.J.row(1) - x.transpose() * da).cwiseAbs().maxCoeff());
    worst_angle = std::max(worst_angle, (ev.J.row(1) + dphi.row(0)).cwiseAbs().maxCoeff());
    // Error (0, phi): the x row must be zero.
    EXPECT_NEAR(ev.error[0], 0.0, 1e-15);
    EXPECT_NEAR(ev.error[1], phi, 1e-12);
  }
  EXPECT_LT(worst_rows, 1e-6) << "rows vs the projected finite-difference axis motion";
  EXPECT_LT(worst_angle, 1e-6) << "row y vs -d phi/dq";
}

TEST(Attitude2DTask, RowsMatchFiniteDifferencesOfTheBodyAxis) {
  checkJacobians(wristArm(), "tool", Eigen::Vector3d::UnitZ(), 1);
  checkJacobians(wristArm(), "tool", Eigen::Vector3d(0.3, -1, 0.4), 2);
  checkJacobians(wbik_test::asimo(), "glass_orifice", Eigen::Vector3d::UnitZ(), 3);
  checkJacobians(wbik_test::asimo(), "head_camera", Eigen::Vector3d(0.2, 0.1, 1), 4);
}

TEST(Attitude2DTask, ErrorConventionMakesTheAngleDecay) {
  // One small step of J qdot = k e reduces phi by k dt phi to first order.
  const wbik::Model model = wristArm();
  std::mt19937 rng(5);
  wbik::Attitude2DTask task(model, "tool");
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    task.setReferenceAxis(randomUnit(rng));
    task.resetCommand();
    const Evaluation ev = evaluate(task, model, q);
    if (task.alignment() != wbik::AxisAlignment::Regular) continue;
    const double k_dt = 1e-4;
    const Eigen::VectorXd q_next = q + ikVelocity(ev.J, k_dt * ev.error);
    const double phi_next =
        angleBetween(worldAxis(model, q_next, model.frameIndex("tool"), Eigen::Vector3d::UnitZ()),
                     task.commandAxis());
    EXPECT_NEAR(phi_next, (1.0 - k_dt) * task.angle(), 1e-7);
  }
}

TEST(Attitude2DTask, ConvergesFromRandomStartsToReachableAxes) {
  for (int model_id = 0; model_id < 2; ++model_id) {
    const wbik::Model model = model_id == 0 ? wristArm() : wbik_test::asimo();
    const std::string frame = model_id == 0 ? "tool" : "glass_orifice";
    SCOPED_TRACE(frame);
    const int f = model.frameIndex(frame);
    std::mt19937 rng(7 + model_id);
    wbik::Attitude2DTask task(model, frame);
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::VectorXd q_goal = wbik_test::randomConfiguration(model, rng);
      task.setReferenceAxis(worldAxis(model, q_goal, f, Eigen::Vector3d::UnitZ()));
      Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
      for (int k = 0; k < 200; ++k) {
        task.resetCommand();
        const Evaluation ev = evaluate(task, model, q);
        q += ikVelocity(ev.J, 0.5 * ev.error);
      }
      ASSERT_TRUE(q.allFinite());
      EXPECT_LT(angleBetween(worldAxis(model, q, f, Eigen::Vector3d::UnitZ()), task.commandAxis()),
                1e-8);
    }
  }
}

TEST(Attitude2DTask, AlignedAxisKeepsTheFrameAndCommandsNoMotion) {
  const wbik::Model model = wristArm();
  wbik::Attitude2DTask task(model, "tool");
  const int f = model.frameIndex("tool");
  // The very first update already aligned: some valid frame.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  task.setReferenceAxis(Eigen::Vector3d::UnitZ());
  task.resetCommand();
  Evaluation ev = evaluate(task, model, q);
  EXPECT_EQ(task.alignment(), wbik::AxisAlignment::Aligned);
  EXPECT_EQ(task.angle(), 0.0);
  expectProperAuxiliaryFrame(task);
  EXPECT_EQ(ev.error[0], 0.0);
  EXPECT_EQ(ev.error[1], 0.0);
  EXPECT_TRUE(ev.J.allFinite());
  EXPECT_EQ(ikVelocity(ev.J, ev.error).norm(), 0.0) << "phi_dot set to zero";

  // A regular frame, then the axis reaches the command: the frame is carried along, not rebuilt.
  q << 0.2, -0.3, 0.5, 0.1;
  const Eigen::Vector3d a0 = worldAxis(model, q, f, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d away = Eigen::AngleAxisd(0.3, a0.unitOrthogonal()) * a0;
  task.setReferenceAxis(away);
  task.resetCommand();
  evaluate(task, model, q);
  ASSERT_EQ(task.alignment(), wbik::AxisAlignment::Regular);
  const Eigen::Vector3d y0 = task.auxiliaryRotation().row(1);
  const Eigen::Vector3d z0 = task.auxiliaryRotation().row(2);
  q[3] += 0.01;  // the axis moves by 0.01 rad
  const Eigen::Vector3d a1 = worldAxis(model, q, f, Eigen::Vector3d::UnitZ());
  task.setReferenceAxis(a1);
  task.resetCommand();
  ev = evaluate(task, model, q);
  EXPECT_EQ(task.alignment(), wbik::AxisAlignment::Aligned);
  expectProperAuxiliaryFrame(task);
  const Eigen::Vector3d y1 = task.auxiliaryRotation().row(1);
  const Eigen::Vector3d carried = Eigen::Quaterniond::FromTwoVectors(z0, a1) * y0;
  EXPECT_LT((y1 - carried).norm(), 1e-12) << "minimally re-oriented previous frame";
  EXPECT_LT(angleBetween(y0, y1), 0.011);
  EXPECT_EQ(ev.error.norm(), 0.0);
}

TEST(Attitude2DTask, OppositeAxisTurnsAboutTheFallbackAxisAndLeavesTheSingularity) {
  const wbik::Model model = wristArm();
  const int f = model.frameIndex("tool");
  wbik::Attitude2DOptions options;
  options.fallback_axis = wbik::FrameAxis{"forearm", Eigen::Vector3d(1, 0.5, 0.2)};
  wbik::Attitude2DTask task(model, "tool", Eigen::Vector3d::UnitZ(), options);
  Eigen::VectorXd q(4);
  q << 0.4, 0.3, -0.2, 0.6;
  const Eigen::Vector3d a = worldAxis(model, q, f, Eigen::Vector3d::UnitZ());
  task.setReferenceAxis(-a);
  task.resetCommand();
  Evaluation ev = evaluate(task, model, q);
  EXPECT_EQ(task.alignment(), wbik::AxisAlignment::Opposite);
  EXPECT_EQ(task.angle(), kPi);
  expectProperAuxiliaryFrame(task);
  EXPECT_TRUE(ev.J.allFinite());
  // The documented fallback: the forearm axis projected onto the plane orthogonal to a_g.
  Eigen::Vector3d fallback =
      worldAxis(model, q, model.frameIndex("forearm"), Eigen::Vector3d(1, 0.5, 0.2).normalized());
  fallback = (fallback - fallback.dot(a) * a).normalized();
  EXPECT_LT((Eigen::Vector3d(task.auxiliaryRotation().row(1)) - fallback).norm(), 1e-12);
  EXPECT_EQ(ev.error[0], 0.0);
  EXPECT_EQ(ev.error[1], kPi);
  // One small step turns a_g about the fallback axis, towards aux x.
  const Eigen::Vector3d x = task.auxiliaryRotation().row(0);
  const Eigen::VectorXd q1 = q + ikVelocity(ev.J, 1e-4 * ev.error);
  const Eigen::Vector3d step = worldAxis(model, q1, f, Eigen::Vector3d::UnitZ()) - a;
  EXPECT_GT(step.dot(x), 0.9 * step.norm());
  EXPECT_LT(std::abs(step.dot(fallback)), 1e-3 * step.norm());
  // Out of the singularity and onto the command.
  for (int k = 0; k < 300; ++k) {
    task.resetCommand();
    ev = evaluate(task, model, q);
    q += ikVelocity(ev.J, 0.3 * ev.error);
    ASSERT_TRUE(q.allFinite());
  }
  EXPECT_LT(angleBetween(worldAxis(model, q, f, Eigen::Vector3d::UnitZ()), -a), 1e-8);
}

TEST(Attitude2DTask, OppositeAxisWithoutFallbackContinuesThePreviousFrame) {
  const wbik::Model model = wristArm();
  const int f = model.frameIndex("tool");
  for (int variant = 0; variant < 2; ++variant) {
    SCOPED_TRACE(variant == 0 ? "no fallback" : "fallback parallel to the axis");
    wbik::Attitude2DOptions options;
    // A fallback along the body axis itself has no part orthogonal to it: unusable.
    if (variant == 1) options.fallback_axis = wbik::FrameAxis{"tool", Eigen::Vector3d::UnitZ()};
    wbik::Attitude2DTask task(model, "tool", Eigen::Vector3d::UnitZ(), options);
    Eigen::VectorXd q(4);
    q << -0.3, 0.5, 0.7, -0.2;
    const Eigen::Vector3d a = worldAxis(model, q, f, Eigen::Vector3d::UnitZ());
    task.setReferenceAxis(Eigen::AngleAxisd(2.0, a.unitOrthogonal()) * a);
    task.resetCommand();
    evaluate(task, model, q);
    const Eigen::Vector3d y0 = task.auxiliaryRotation().row(1);
    task.setReferenceAxis(-a);
    task.resetCommand();
    Evaluation ev = evaluate(task, model, q);
    EXPECT_EQ(task.alignment(), wbik::AxisAlignment::Opposite);
    expectProperAuxiliaryFrame(task);
    EXPECT_LT((Eigen::Vector3d(task.auxiliaryRotation().row(1)) - y0).norm(), 1e-12);
    EXPECT_TRUE(ev.J.allFinite() && ev.error.allFinite());
    for (int k = 0; k < 300; ++k) {
      task.resetCommand();
      ev = evaluate(task, model, q);
      q += ikVelocity(ev.J, 0.3 * ev.error);
    }
    EXPECT_LT(angleBetween(worldAxis(model, q, f, Eigen::Vector3d::UnitZ()), -a), 1e-8);
  }
}

TEST(Attitude2DTask, ErrorFollowsACommandMovedAfterUpdate) {
  // An interval may turn the command between update() and error(): the rotation vector from a_g
  // to the new command, in the aux x and y axes.
  const wbik::Model model = wristArm();
  std::mt19937 rng(9);
  wbik::Attitude2DTask task(model, "tool");
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
    task.setReferenceAxis(randomUnit(rng));
    task.resetCommand();
    evaluate(task, model, q);
    const Eigen::Vector3d moved = randomUnit(rng);
    task.setCommandAxis(moved);
    Eigen::VectorXd e(2);
    task.error(e);
    const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(task.currentAxis(), moved);
    const Eigen::AngleAxisd r(turn);
    const Eigen::Vector3d rotation = r.angle() * r.axis();
    EXPECT_NEAR(e[0], task.auxiliaryRotation().row(0).dot(rotation), 1e-9);
    EXPECT_NEAR(e[1], task.auxiliaryRotation().row(1).dot(rotation), 1e-9);
  }
}

TEST(Attitude2DTask, NonFiniteCommandKeepsTheJacobianFinite) {
  const wbik::Model model = wristArm();
  wbik::Attitude2DTask task(model, "tool");
  task.setCommandAxis(Eigen::Vector3d(NAN, 0, 1));
  const Evaluation ev = evaluate(task, model, Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  EXPECT_TRUE(ev.J.allFinite());
  EXPECT_TRUE(task.auxiliaryRotation().allFinite());
}

TEST(Attitude2DTask, SetUpErrors) {
  const wbik::Model model = wristArm();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  wbik::Attitude2DTask task(model, "tool");
  EXPECT_EQ(task.dim(), 2);
  EXPECT_EQ(task.name(), "attitude_2d(tool)");
  EXPECT_THROW(wbik::Attitude2DTask(model, "tol"), wbik::ModelError);
  try {
    wbik::Attitude2DTask(model, "tol");
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("tool"), std::string::npos) << e.what();
  }
  wbik::Attitude2DOptions o;
  o.fallback_axis = wbik::FrameAxis{"foreram", z};
  EXPECT_THROW(wbik::Attitude2DTask(model, "tool", z, o), wbik::ModelError);
  o.fallback_axis = wbik::FrameAxis{"forearm", Eigen::Vector3d::Zero()};
  EXPECT_THROW(wbik::Attitude2DTask(model, "tool", z, o), std::invalid_argument);
  EXPECT_THROW(wbik::Attitude2DTask(model, "tool", Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(wbik::Attitude2DTask(model, "tool", Eigen::Vector3d(INFINITY, 0, 0)),
               std::invalid_argument);
  for (double bad : {-1e-3, 0.2, double(NAN)}) {
    wbik::Attitude2DOptions b;
    b.singular_angle = bad;
    EXPECT_THROW(wbik::Attitude2DTask(model, "tool", z, b), std::invalid_argument) << bad;
  }
  EXPECT_THROW(task.setReferenceAxis(Eigen::Vector3d::Zero()), std::invalid_argument);
  task.setReferenceAxis(Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(task.referenceAxis(), z);
}

TEST(Attitude2DTask, GlassTurnedUpsideDownComesBackUprightOnAsimo) {
  const wbik::Model& model = wbik_test::asimo();
  wbik::Attitude2DOptions options;
  options.fallback_axis = wbik::FrameAxis{"r_forearm", Eigen::Vector3d::UnitZ()};
  wbik::Attitude2DTask task(model, "glass_orifice", Eigen::Vector3d::UnitZ(), options);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("r_elbow")] = -kPi / 2;
  q[model.dofIndex("r_wrist")] = kPi;  // glass exactly upside down
  const int f = model.frameIndex("glass_orifice");
  ASSERT_GT(
      angleBetween(worldAxis(model, q, f, Eigen::Vector3d::UnitZ()), Eigen::Vector3d::UnitZ()),
      kPi - 1e-9);
  task.setReferenceAxis(Eigen::Vector3d::UnitZ());
  std::vector<int> arm;
  for (const char* dof :
       {"r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow", "r_wrist"})
    arm.push_back(model.dofIndex(dof));
  for (int k = 0; k < 400; ++k) {
    task.resetCommand();
    Evaluation ev = evaluate(task, model, q);
    if (k == 0) {
      EXPECT_EQ(task.alignment(), wbik::AxisAlignment::Opposite);
      // The forearm axis (world -x here) is orthogonal to the glass axis: used as it is.
      EXPECT_LT(
          (Eigen::Vector3d(task.auxiliaryRotation().row(1)) + Eigen::Vector3d::UnitX()).norm(),
          1e-12);
    }
    Eigen::MatrixXd J_arm = Eigen::MatrixXd::Zero(2, model.nv());
    for (int c : arm)
      J_arm.col(c) = ev.J.col(c);
    q += ikVelocity(J_arm, 0.2 * ev.error);
  }
  EXPECT_LT(
      angleBetween(worldAxis(model, q, f, Eigen::Vector3d::UnitZ()), Eigen::Vector3d::UnitZ()),
      1e-8);
}

TEST(Attitude2DTask, DocumentationSnippetCompilesAndDoesWhatItSays) {
  const std::string models_dir = WBIK_MODELS_DIR;
  // snippet begin: attitude-2d
  const wbik::Model model = wbik::loadUrdfFile(models_dir + "/asimo21.urdf");
  wbik::TaskSet tasks;
  // The glass axis (z of glass_orifice) is to stay upright; its spin about itself is left free.
  // If it were ever exactly upside down it would turn about the forearm's long axis (the paper).
  wbik::Attitude2DOptions options;
  options.fallback_axis = wbik::FrameAxis{"r_forearm", Eigen::Vector3d::UnitZ()};
  auto& glass =
      tasks.add<wbik::Attitude2DTask>(model, "glass_orifice", Eigen::Vector3d::UnitZ(), options);
  glass.setReferenceAxis(Eigen::Vector3d::UnitZ());  // a_ref, world coordinates

  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[model.dofIndex("r_elbow")] = -1.2;  // forearm 0.37 rad below horizontal: the glass tilts
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J(tasks.maxDim(), model.nv());
  tasks.resetCommands();
  const int rows = tasks.update(model, data, J);  // 2 rows: aux x and aux y rotations
  Eigen::VectorXd error(rows);
  tasks.error(error);  // (0, phi) with phi = angle(glass axis, vertical)
  // snippet end
  EXPECT_EQ(rows, 2);
  EXPECT_NEAR(error[0], 0.0, 1e-15);
  EXPECT_NEAR(error[1], kPi / 2 - 1.2, 1e-12);
  EXPECT_NEAR(glass.angle(), kPi / 2 - 1.2, 1e-12);
}

}  // namespace
