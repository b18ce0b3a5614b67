#include "wbik/task_set.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/tasks/center_of_mass_task.hpp"
#include "wbik/tasks/joint_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"

namespace {

using wbik::Axes;
using wbik::Axis;

// Records what the set hands it; moves the command of a VectorTask by -gradient.
class RecordingInterval : public wbik::Interval {
 public:
  void bind(wbik::Task& task) override {
    task_ = dynamic_cast<wbik::VectorTask*>(&task);
    if (!task_) throw std::invalid_argument("RecordingInterval needs a VectorTask");
    last_gradient_ = Eigen::VectorXd::Zero(task.dim());
  }
  void apply(const Eigen::Ref<const Eigen::VectorXd>& gradient) override {
    last_gradient_ = gradient;
    ++calls_;
    task_->setCommand(task_->reference() - gradient);
  }
  void reset() override { task_->setCommand(task_->reference()); }
  const Eigen::VectorXd& lastGradient() const { return last_gradient_; }
  int calls() const { return calls_; }

 private:
  wbik::VectorTask* task_ = nullptr;
  Eigen::VectorXd last_gradient_;
  int calls_ = 0;
};

// One of each task kind: 3 + 2 + 2 + 1 + 3 = 11 rows.
struct Stack {
  explicit Stack(const wbik::Model& model)
      : position(set.add<wbik::PositionTask>(model, "l_tip", Eigen::Vector3d(0.01, 0, 0))),
        relative(set.add<wbik::RelativePositionTask>(model, "l_tip", "r_tip", "torso",
                                                     Axes::horizontal())),
        joints(set.add<wbik::JointTask>(model, std::vector<std::string>{"waist", "l_elbow"})),
        com(set.add<wbik::CenterOfMassTask>(model, Axes{Axis::Z})),
        orientation(set.add<wbik::OrientationTask>(model, "r_tip", "pelvis")) {}
  wbik::TaskSet set;
  wbik::PositionTask& position;
  wbik::RelativePositionTask& relative;
  wbik::JointTask& joints;
  wbik::CenterOfMassTask& com;
  wbik::OrientationTask& orientation;
};

TEST(TaskSet, StacksRowsInOrderOfAddition) {
  const wbik::Model& model = wbik_test::smallTree();
  Stack s(model);
  EXPECT_EQ(s.set.numTasks(), 5);
  EXPECT_EQ(s.set.maxDim(), 11);
  wbik::Data data(model);
  std::mt19937 rng(89);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Constant(s.set.maxDim(), model.nv(), 99.0);
  EXPECT_EQ(s.set.update(model, data, J), 11);
  EXPECT_EQ(s.set.activeDim(), 11);
  const std::vector<int> offsets{0, 3, 5, 7, 8};
  for (int i = 0; i < s.set.numTasks(); ++i) {
    wbik::Task& task = s.set.task(i);
    EXPECT_EQ(s.set.rowOffset(i), offsets[std::size_t(i)]) << task.name();
    // The stacked block is exactly what the task writes on its own.
    Eigen::MatrixXd alone(task.dim(), model.nv());
    task.update(model, data, alone);
    EXPECT_EQ(J.middleRows(offsets[std::size_t(i)], task.dim()), alone) << task.name();
  }
  s.joints.setReference(Eigen::Vector2d(0.1, -0.2));
  s.set.resetCommands();
  EXPECT_EQ(s.joints.command(), Eigen::Vector2d(0.1, -0.2));
  Eigen::VectorXd e(s.set.maxDim());
  s.set.error(e);
  Eigen::VectorXd e_joints(2);
  s.joints.error(e_joints);
  EXPECT_EQ(e.segment(5, 2), e_joints);
  Eigen::VectorXd e_orientation(3);
  s.orientation.error(e_orientation);
  EXPECT_EQ(e.segment(8, 3), e_orientation);
  Eigen::VectorXd softness = Eigen::VectorXd::Ones(s.set.maxDim());
  s.set.rowSoftness(softness);
  EXPECT_EQ(softness, Eigen::VectorXd::Zero(11));
}

TEST(TaskSet, SwitchingTasksOffAtRunTimeShrinksTheStack) {
  const wbik::Model& model = wbik_test::smallTree();
  Stack s(model);
  wbik::Data data(model);
  std::mt19937 rng(97);
  wbik::forwardKinematics(model, data, wbik_test::randomConfiguration(model, rng));
  Eigen::MatrixXd J(s.set.maxDim(), model.nv());
  Eigen::VectorXd e(s.set.maxDim());
  s.set.update(model, data, J);
  const Eigen::MatrixXd J_all = J;
  s.set.error(e);
  const Eigen::VectorXd e_all = e;

  s.relative.setActive(false);
  s.com.setActive(false);
  EXPECT_EQ(s.set.update(model, data, J), 8);
  EXPECT_EQ(s.set.activeDim(), 8);
  EXPECT_EQ(s.set.maxDim(), 11);
  EXPECT_EQ(s.set.rowOffset(2), 3);  // the joint task moves up into the relative task's rows
  EXPECT_EQ(s.set.rowOffset(4), 5);
  s.set.error(e);
  EXPECT_EQ(J.topRows(3), J_all.topRows(3));
  EXPECT_EQ(J.middleRows(3, 2), J_all.middleRows(5, 2));
  EXPECT_EQ(J.middleRows(5, 3), J_all.middleRows(8, 3));
  EXPECT_EQ(e.head(3), e_all.head(3));
  EXPECT_EQ(e.segment(3, 2), e_all.segment(5, 2));
  EXPECT_EQ(e.segment(5, 3), e_all.segment(8, 3));

  s.relative.setActive(true);
  s.com.setActive(true);
  EXPECT_EQ(s.set.update(model, data, J), 11);
  EXPECT_EQ(J, J_all);
}

TEST(TaskSet, ReferencesOfInactiveTasksDoNotInvalidateTheSet) {
  const wbik::Model& model = wbik_test::smallTree();
  Stack s(model);
  EXPECT_TRUE(s.set.referencesValid());
  s.com.setReference(Eigen::VectorXd::Constant(1, std::nan("")));
  EXPECT_FALSE(s.set.referencesValid());
  s.com.setActive(false);
  EXPECT_TRUE(s.set.referencesValid());
  s.orientation.setReference(Eigen::Quaterniond(std::nan(""), 0, 0, 0));
  EXPECT_FALSE(s.set.referencesValid());
}

TEST(TaskSet, IntervalsBelongToTasksOfTheSet) {
  const wbik::Model& model = wbik_test::smallTree();
  Stack s(model);
  wbik::PositionTask foreign(model, "head");
  EXPECT_THROW(s.set.attachInterval<RecordingInterval>(foreign), std::invalid_argument);
  EXPECT_THROW(s.set.detachInterval(foreign), std::invalid_argument);
  EXPECT_THROW(s.set.interval(foreign), std::invalid_argument);
  // An interval that refuses its task (here: not a VectorTask) is not attached.
  EXPECT_THROW(s.set.attachInterval<RecordingInterval>(s.orientation), std::invalid_argument);
  EXPECT_EQ(s.set.interval(s.orientation), nullptr);
  EXPECT_FALSE(s.set.hasIntervals());

  RecordingInterval& interval = s.set.attachInterval<RecordingInterval>(s.joints);
  EXPECT_EQ(s.set.interval(s.joints), &interval);
  EXPECT_TRUE(s.set.hasIntervals());

  // The interval sees its own task's slice of the stacked gradient.
  wbik::Data data(model);
  std::mt19937 rng(101);
  wbik::forwardKinematics(model, data, wbik_test::randomConfiguration(model, rng));
  Eigen::MatrixXd J(s.set.maxDim(), model.nv());
  s.set.update(model, data, J);
  Eigen::VectorXd gradient = Eigen::VectorXd::LinSpaced(11, 0.0, 10.0);
  s.set.resetCommands();
  s.set.applyIntervals(gradient);
  EXPECT_EQ(interval.calls(), 1);
  EXPECT_EQ(interval.lastGradient(), Eigen::Vector2d(5.0, 6.0));
  EXPECT_EQ(s.joints.command(), s.joints.reference() - Eigen::Vector2d(5.0, 6.0));

  // Inactive tasks' intervals are skipped.
  s.joints.setActive(false);
  EXPECT_FALSE(s.set.hasIntervals());
  s.set.applyIntervals(gradient);
  EXPECT_EQ(interval.calls(), 1);
  s.joints.setActive(true);

  s.set.detachInterval(s.joints);
  EXPECT_EQ(s.set.interval(s.joints), nullptr);
  EXPECT_FALSE(s.set.hasIntervals());
}

// Every task kind in every frame variant, on ASIMO when it is there.
void expectNoAllocation(const wbik::Model& model, const std::vector<std::string>& frames) {
  wbik::TaskSet set;
  const std::string& a = frames[0];
  const std::string& b = frames[1];
  const std::string& c = frames[2];
  const Eigen::Vector3d p(0.01, 0.02, 0.03);
  set.add<wbik::PositionTask>(model, a, p);
  set.add<wbik::PositionTask>(model, a, p, c, Axes{Axis::X, Axis::Z});
  set.add<wbik::RelativePositionTask>(model, a, p, b, p);
  set.add<wbik::RelativePositionTask>(model, a, p, b, p, a);
  set.add<wbik::RelativePositionTask>(model, a, p, b, p, c, Axes{Axis::Y});
  set.add<wbik::OrientationTask>(model, a);
  set.add<wbik::OrientationTask>(model, a, b);
  set.add<wbik::JointTask>(model);
  set.add<wbik::CenterOfMassTask>(model);
  set.add<wbik::CenterOfMassTask>(model, Axes::horizontal());
  wbik::Data data(model);
  std::mt19937 rng(103);
  const Eigen::VectorXd q = wbik_test::randomConfiguration(model, rng);
  Eigen::MatrixXd J(set.maxDim(), model.nv());
  Eigen::VectorXd e(set.maxDim());
  Eigen::MatrixXd J_task(set.maxDim(), model.nv());
  Eigen::VectorXd e_task(set.maxDim());
  wbik_test::AllocationScope scope;
  wbik::forwardKinematics(model, data, q);
  set.resetCommands();
  set.update(model, data, J);
  set.error(e);
  for (int i = 0; i < set.numTasks(); ++i) {
    wbik::Task& task = set.task(i);
    task.update(model, data, J_task.topRows(task.dim()));
    task.error(e_task.head(task.dim()));
  }
  EXPECT_EQ(scope.count(), 0);
}

TEST(TaskSet, UpdateAndErrorDoNotAllocate) {
  {
    // The counter sees allocations, so a zero below means something.
    wbik_test::AllocationScope scope;
    Eigen::VectorXd v(100);
    v.setZero();
    if (wbik_test::countsMalloc()) {
      EXPECT_EQ(scope.count(), 1);
    }
  }
  expectNoAllocation(wbik_test::smallTree(), {"l_tip", "r_tip", "torso"});
}

TEST(TaskSet, UpdateAndErrorDoNotAllocateOnAsimo) {
  if (!wbik_test::haveAsimo()) GTEST_SKIP() << "models/asimo21.urdf not present";
  expectNoAllocation(wbik_test::asimo(), {"bottle_tip", "glass_orifice", "upper_body"});
}

}  // namespace
