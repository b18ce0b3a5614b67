// No public API corrupts memory when given wrong sizes or objects of another model: each case
// below was a segfault or a heap overflow under AddressSanitizer, or a bare std::out_of_range
// from inside the standard library, and is now a clear error or a documented refusal.
#include <gtest/gtest.h>

#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/arm_model.hpp"
#include "support/command_tasks.hpp"
#include "support/per_step_units.hpp"
#include "support/test_support.hpp"
#include "wbik/errors.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/position_task.hpp"

using wbik_test::kPerStep;

namespace {

using wbik::Cost;
using wbik::Model;
using wbik::Solver;
using wbik::TaskSet;

// Classes that keep a reference refuse temporaries at compile time.
static_assert(std::is_constructible_v<Solver, const Model&, TaskSet&, const Cost*>);
static_assert(!std::is_constructible_v<Solver, Model&&, TaskSet&, const Cost*>);
static_assert(!std::is_constructible_v<Solver, const Model&, TaskSet&&, const Cost*>);
static_assert(!std::is_constructible_v<Solver, Model&&, TaskSet&&, const Cost*>);
static_assert(
    !std::is_constructible_v<wbik::pouring::Scenario, Model&&, const wbik::pouring::Intervals&,
                             const wbik::pouring::Settings&>);

template <typename T>
std::string messageOf(T&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(HostileApi, ModelsHaveDistinctIdsCopiesShareThemMovesHandThemOver) {
  const Model a = wbik_test::makeArm(3), b = wbik_test::makeArm(3);
  EXPECT_NE(a.id(), 0u);
  EXPECT_NE(a.id(), b.id());
  const Model copy = a;
  EXPECT_EQ(copy.id(), a.id());
  Model source = wbik_test::makeArm(4);
  const std::uint64_t id = source.id();
  const Model target = std::move(source);
  EXPECT_EQ(target.id(), id);
  EXPECT_NE(source.id(), id);  // NOLINT(bugprone-use-after-move): the documented state
  EXPECT_EQ(source.nv(), 0);
  EXPECT_EQ(source.numFrames(), 1);
  EXPECT_EQ(source.rootName(), "world");
  EXPECT_EQ(target.nv(), 4);
}

TEST(HostileApi, StepRefusesADataOfAnotherModel) {
  const Model model = wbik_test::makeArm(6), other = wbik_test::makeArm(9);
  TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.5, 0.3, 0.2));
  const wbik::JointLimitCost cost(model);
  Solver solver(model, tasks, &cost);
  wbik::Data foreign(other), smaller(wbik_test::makeArm(2));
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.1);
  const Eigen::VectorXd before = q;
  EXPECT_EQ(solver.step(foreign, q, 0.01).code, wbik::StepCode::ForeignData);
  EXPECT_EQ(solver.step(smaller, q, 0.01).code, wbik::StepCode::ForeignData);
  EXPECT_EQ(q, before);
  // A Data of a copy of the model is the same model's.
  const Model copy = model;
  wbik::Data of_copy(copy);
  EXPECT_TRUE(solver.step(of_copy, q, 0.01).ok());
}

TEST(HostileApi, TheSolverRefusesTasksAndCostsOfAnotherModel) {
  const Model model = wbik_test::makeArm(6), other = wbik_test::makeArm(6);
  {
    TaskSet tasks;
    tasks.add<wbik::PositionTask>(other, "tip");
    const std::string message = messageOf([&] { Solver solver(model, tasks, nullptr); });
    EXPECT_NE(message.find("position(tip)"), std::string::npos) << message;
    EXPECT_NE(message.find("another model"), std::string::npos) << message;
    EXPECT_THROW(Solver(model, tasks, nullptr), wbik::ModelError);
  }
  {
    TaskSet tasks;
    tasks.add<wbik::PositionTask>(model, "tip");
    const wbik::JointLimitCost foreign_cost(wbik_test::makeArm(9));
    EXPECT_THROW(Solver(model, tasks, &foreign_cost), wbik::ModelError);
  }
}

TEST(HostileApi, TheSolverRefusesAModelWithoutCoordinates) {
  // Its Jacobians have no columns; a step would offset null pointers into them.
  wbik::ModelBuilder builder;
  builder.addLink({"base"});
  builder.addFrame("tool", "base", Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.0, 0.0)));
  const Model model = builder.build();
  ASSERT_EQ(model.nv(), 0);
  TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tool");
  const std::string message = messageOf([&] { Solver solver(model, tasks, nullptr); });
  EXPECT_NE(message.find("no coordinates"), std::string::npos) << message;
  EXPECT_THROW(Solver(model, tasks, nullptr), wbik::ModelError);
}

TEST(HostileApi, TasksOnAModelWithAnAddedFrameNeedTheSolverOnThatModel) {
  // ModelBuilder(m).addFrame(...) builds a new model; tasks on it and a solver on m used to end
  // in a bare std::out_of_range from std::vector<bool>.
  const Model m = wbik_test::makeArm(5);
  const Model with_frame =
      wbik::ModelBuilder(m)
          .addFrame("pen", "link4", Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0)))
          .build();
  TaskSet tasks;
  tasks.add<wbik::PositionTask>(with_frame, "pen");
  const std::string message = messageOf([&] { Solver solver(m, tasks, nullptr); });
  EXPECT_NE(message.find("position(pen)"), std::string::npos) << message;
  EXPECT_THROW(Solver(m, tasks, nullptr), wbik::ModelError);
  Solver fine(with_frame, tasks, nullptr);  // the model the tasks were built for
}

// A task that does not say which model it belongs to, with a frame index it got elsewhere.
class ForeignIndexTask : public wbik_test::VectorCommandTask {
 public:
  explicit ForeignIndexTask(int frame) : VectorCommandTask(1), frame_(frame) {}
  bool framesRead(std::vector<int>& frames) const override {
    frames.push_back(frame_);
    return true;
  }

 private:
  int frame_;
};

TEST(HostileApi, ATaskOfUnknownModelWithAnIndexPastTheModelIsAModelError) {
  const Model model = wbik_test::makeArm(3);
  TaskSet tasks;
  tasks.add<ForeignIndexTask>(model.numFrames() + 3);
  const std::string message = messageOf([&] { Solver solver(model, tasks, nullptr); });
  EXPECT_NE(message.find("frame index"), std::string::npos) << message;
  EXPECT_THROW(Solver(model, tasks, nullptr), wbik::ModelError);
}

TEST(HostileApi, JacobianFunctionsRefuseOutputsWithTooFewColumnsAndForeignData) {
  const Model model = wbik_test::makeArm(6), other = wbik_test::makeArm(8);
  wbik::Data data(model), foreign(other);
  wbik::forwardKinematics(model, data, Eigen::VectorXd::Constant(model.nv(), 0.2));
  const int tip = model.frameIndex("tip");
  for (int cols : {0, model.nv() - 1, model.nv() + 1}) {
    Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Constant(3, cols, 7.0);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J6 =
        Eigen::Matrix<double, 6, Eigen::Dynamic>::Constant(6, cols, 7.0);
    Eigen::MatrixXd rows = Eigen::MatrixXd::Constant(2, cols, 7.0);
    const Eigen::Matrix<double, 2, 3> D = Eigen::Matrix<double, 2, 3>::Ones();
    EXPECT_FALSE(wbik::pointJacobian(model, data, tip, Eigen::Vector3d::Zero(), J));
    EXPECT_FALSE(wbik::addPointJacobian(model, data, tip, Eigen::Vector3d::Zero(), 1.0, J));
    EXPECT_FALSE(wbik::rotationJacobian(model, data, tip, J));
    EXPECT_FALSE(wbik::frameJacobian(model, data, tip, J6));
    EXPECT_FALSE(wbik::addProjectedRotationJacobian<2>(model, data, tip, D, 1.0, rows));
    EXPECT_TRUE((J.array() == 7.0).all() && (J6.array() == 7.0).all());
    EXPECT_TRUE((rows.array() == 7.0).all());
  }
  Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Constant(3, model.nv(), 7.0);
  EXPECT_FALSE(wbik::pointJacobian(model, foreign, tip, Eigen::Vector3d::Zero(), J));
  EXPECT_FALSE(wbik::rotationJacobian(model, foreign, tip, J));
  EXPECT_FALSE(wbik::pointJacobian(model, data, model.numFrames(), Eigen::Vector3d::Zero(), J));
  EXPECT_FALSE(wbik::pointJacobian(model, data, -2, Eigen::Vector3d::Zero(), J));
  EXPECT_TRUE((J.array() == 7.0).all());
  // A path of another model, or an output narrower than the path's columns.
  const wbik::JointPath path(other, other.frameIndex("tip"));
  Eigen::MatrixXd rows = Eigen::MatrixXd::Constant(2, model.nv(), 7.0);
  EXPECT_FALSE(wbik::addProjectedRotationJacobian<2>(
      data, path, Eigen::Matrix<double, 2, 3>::Ones(), 1.0, rows));
  EXPECT_TRUE((rows.array() == 7.0).all());
  // -1 is the world: a point fixed to it does not move.
  EXPECT_TRUE(wbik::pointJacobian(model, data, -1, Eigen::Vector3d(1, 2, 3), J));
  EXPECT_TRUE(J.isZero(0.0));
}

TEST(HostileApi, ForwardKinematicsRefusesWrongSizesAndForeignObjects) {
  const Model model = wbik_test::makeArm(6), other = wbik_test::makeArm(6);
  wbik::Data data(model), foreign(other);
  wbik_test::fillWithNaN(data);
  const wbik::KinematicSubset foreign_subset(other, {other.frameIndex("tip")});
  EXPECT_FALSE(wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nv() + 1)));
  EXPECT_FALSE(wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(2)));
  EXPECT_FALSE(wbik::forwardKinematics(model, foreign, Eigen::VectorXd::Zero(model.nv())));
  EXPECT_FALSE(
      wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nv()), foreign_subset));
  EXPECT_TRUE(std::isnan(data.joint_position[0]));  // nothing was written
  EXPECT_TRUE(wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nv())));
  EXPECT_FALSE(std::isnan(data.joint_position[0]));
}

TEST(HostileApi, FramePointTakesTheWorldAndRefusesOtherIndices) {
  const Model model = wbik_test::makeArm(4);
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nv()));
  TaskSet tasks;
  auto& task = tasks.add<wbik::PositionTask>(model, "tip");
  ASSERT_EQ(task.referenceFrame(), -1);
  const Eigen::Vector3d p(1.0, 2.0, 3.0);
  EXPECT_EQ(wbik::framePoint(data, task.referenceFrame(), p), p);
  EXPECT_THROW(wbik::framePoint(data, model.numFrames(), p), std::out_of_range);
  EXPECT_THROW(wbik::framePoint(data, -2, p), std::out_of_range);
  EXPECT_THROW(wbik::JointPath(model, model.numFrames()), std::out_of_range);
  EXPECT_THROW(wbik::JointPath(model, std::vector<int>{model.numJoints()}), std::out_of_range);
  EXPECT_THROW(wbik::KinematicSubset(model, {model.numFrames()}), std::out_of_range);
}

TEST(HostileApi, TaskSetIndicesAreChecked) {
  const Model model = wbik_test::makeArm(4);
  TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip");
  EXPECT_EQ(tasks.rowOffset(0), 0);
  EXPECT_THROW(tasks.rowOffset(99), std::out_of_range);
  EXPECT_THROW(tasks.rowOffset(-1), std::out_of_range);
  EXPECT_THROW(tasks.task(1), std::out_of_range);
}

TEST(HostileApi, IntervalsGivenAGradientOfTheWrongSizeMoveNothing) {
  TaskSet tasks;
  auto& vector = tasks.add<wbik_test::VectorCommandTask>(3);
  auto& box = tasks.attachInterval<wbik::BoxInterval>(vector, Eigen::Vector3d::Constant(1.0), 1.0,
                                                      kPerStep);
  vector.resetCommand();
  box.apply(Eigen::VectorXd::Ones(1));  // used to read past the end
  box.apply(Eigen::VectorXd());
  EXPECT_TRUE(box.displacement().isZero(0.0));
  box.apply(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_FALSE(box.displacement().isZero(0.0));

  auto& axis = tasks.add<wbik_test::AxisCommandTask>();
  auto& cone = tasks.attachInterval<wbik::ConeInterval>(axis, 0.5, 1.0, kPerStep);
  cone.apply(Eigen::VectorXd::Ones(1));
  EXPECT_EQ(cone.commandAxis(), Eigen::Vector3d::UnitZ());
}

TEST(HostileApi, SizeChecksOfSettersAndCosts) {
  const Model model = wbik_test::makeArm(4);
  TaskSet tasks;
  auto& tip = tasks.add<wbik::PositionTask>(model, "tip");
  EXPECT_THROW(tip.setReference(Eigen::Vector2d(1, 2)), std::invalid_argument);
  EXPECT_THROW(tip.setReference(1.0), std::invalid_argument);
  EXPECT_THROW(tip.setCommand(Eigen::VectorXd::Zero(4)), std::invalid_argument);
  EXPECT_THROW(tip.setReference(Eigen::RowVector3d(1, 2, 3)), std::invalid_argument);
  const wbik::JointLimitCost cost(model);
  Eigen::VectorXd g(model.nv() - 1);
  EXPECT_THROW(cost.gradient(Eigen::VectorXd::Zero(model.nv()), g), std::invalid_argument);
  EXPECT_THROW(cost.value(Eigen::VectorXd::Zero(model.nv() + 2)), std::invalid_argument);
}

TEST(HostileApi, InverseWeightsOutsideTheirRangeAreRefused) {
  const Model model = wbik_test::makeArm(6);
  TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.6, 0.4, 0.3));
  const wbik::JointLimitCost cost(model);
  Solver solver(model, tasks, &cost);
  const Eigen::VectorXd before = solver.inverseWeights();
  const int nv = model.nv();
  // 1e300 was accepted, and then every step failed as "Jacobian is not finite".
  for (double w : {1e300, 1e10, 1e-10, 0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    Eigen::VectorXd weights = Eigen::VectorXd::Ones(nv);
    weights[2] = w;
    EXPECT_THROW(solver.setInverseWeights(weights), std::invalid_argument) << w;
  }
  EXPECT_EQ(solver.inverseWeights(), before);
  EXPECT_THROW(solver.heldOut(nv), std::out_of_range);
  EXPECT_THROW(solver.heldOut(-1), std::out_of_range);
  wbik::Data data(model);
  // The whole accepted range steps, uniform and mixed.
  for (double w : {Solver::kMinInverseWeight, Solver::kMaxInverseWeight}) {
    solver.setInverseWeights(Eigen::VectorXd::Constant(nv, w));
    Eigen::VectorXd q = Eigen::VectorXd::Constant(nv, 0.3);
    EXPECT_TRUE(solver.step(data, q, 0.01).ok()) << w;
    EXPECT_TRUE(q.allFinite());
  }
  Eigen::VectorXd mixed = Eigen::VectorXd::Constant(nv, Solver::kMinInverseWeight);
  mixed.tail(nv / 2).setConstant(Solver::kMaxInverseWeight);
  solver.setInverseWeights(mixed);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(nv, 0.3);
  const wbik::SolverStatus status = solver.step(data, q, 0.01);
  EXPECT_TRUE(status.ok()) << wbik::toString(status.code);
  EXPECT_TRUE(q.allFinite());
}

TEST(HostileApi, EveryStepCodeHasAText) {
  for (int c = 0; c <= static_cast<int>(wbik::StepCode::ForeignData); ++c)
    EXPECT_STRNE(wbik::toString(static_cast<wbik::StepCode>(c)), "?") << c;
}

}  // namespace
