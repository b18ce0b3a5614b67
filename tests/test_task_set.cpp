#include "wbik/task_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/command_tasks.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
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
  void rollback() override {}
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
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0)
      << "the counter must count, or a zero proves nothing";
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
  ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  expectNoAllocation(wbik_test::asimo(), {"bottle_tip", "glass_orifice", "upper_body"});
}

}  // namespace

// ---- Task::framesRead: forward kinematics of only the frames a task reads is enough ----

namespace {

using TaskFactory = std::function<std::unique_ptr<wbik::Task>()>;

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

/// Two tasks made alike by `make`, updated in lockstep along `configurations`: one on Data after
/// the full forward kinematics, one on NaN-filled Data after forward kinematics of the subset of
/// the frames it declares. Jacobian, error and row softness must be identical. Returns the frames.
std::vector<int> expectSubsetSuffices(const wbik::Model& model, const TaskFactory& make,
                                      const std::vector<Eigen::VectorXd>& configurations) {
  const std::unique_ptr<wbik::Task> on_full = make(), on_subset = make();
  std::vector<int> frames;
  EXPECT_TRUE(on_subset->framesRead(frames)) << on_subset->name();
  const wbik::KinematicSubset subset(model, frames);
  wbik::Data full(model), partial(model);
  wbik_test::fillWithNaN(partial);
  // The columns it declares (Task::columnsWritten) hold every non-zero entry of its Jacobian.
  std::vector<int> columns;
  EXPECT_TRUE(on_full->columnsWritten(model, columns)) << on_full->name();
  const int dim = on_full->dim();
  Eigen::MatrixXd J_full(dim, model.nv()), J_subset(dim, model.nv());
  Eigen::VectorXd e_full(dim), e_subset(dim), s_full(dim), s_subset(dim);
  for (const Eigen::VectorXd& q : configurations) {
    wbik::forwardKinematics(model, full, q);
    wbik::forwardKinematics(model, partial, q, subset);
    on_full->update(model, full, J_full);
    on_subset->update(model, partial, J_subset);
    on_full->error(e_full);
    on_subset->error(e_subset);
    on_full->rowSoftness(s_full);
    on_subset->rowSoftness(s_subset);
    if (!J_full.allFinite() || !e_full.allFinite()) {
      ADD_FAILURE() << on_full->name() << ": not finite after the full forward kinematics";
      return frames;
    }
    EXPECT_EQ(J_subset, J_full) << on_full->name();
    for (int c = 0; c < model.nv(); ++c) {
      if (!contains(columns, c)) {
        EXPECT_TRUE((J_full.col(c).array() == 0.0).all())
            << on_full->name() << ": column " << c << " is not declared";
      }
    }
    EXPECT_EQ(e_subset, e_full) << on_full->name();
    EXPECT_EQ(s_subset, s_full) << on_full->name();
  }
  return frames;
}

std::vector<Eigen::VectorXd> randomConfigurations(const wbik::Model& model, unsigned seed,
                                                  int count = 100) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < count; ++k)
    qs.push_back(wbik_test::randomConfiguration(model, rng));
  return qs;
}

/// q0 and then small random steps from it (a short trajectory that stays near q0).
std::vector<Eigen::VectorXd> walkFrom(const Eigen::VectorXd& q0, unsigned seed, double step) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, step);
  std::vector<Eigen::VectorXd> qs{q0};
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q = qs.back();
    for (Eigen::Index i = 0; i < q.size(); ++i)
      q[i] += noise(rng);
    qs.push_back(q);
  }
  return qs;
}

Eigen::Matrix3d frameRotation(const wbik::Model& model, const Eigen::VectorXd& q,
                              const std::string& frame) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  return data.frame_pose[static_cast<std::size_t>(model.frameIndex(frame))].linear();
}

template <class T, class... Args>
TaskFactory factory(Args... args) {
  return [=]() -> std::unique_ptr<wbik::Task> { return std::make_unique<T>(args...); };
}

class FramesReadOnAsimo : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(wbik_test::haveAsimo()) << "models/asimo21.urdf is part of the repository";
  }
  const wbik::Model& model() const { return wbik_test::asimo(); }
  int frame(const char* name) const { return model().frameIndex(name); }
  // The pouring frames are on the arms; the head joints move only head_camera.
  const Eigen::Vector3d p{0.01, -0.02, 0.03};
  const Eigen::Vector3d p2{-0.03, 0.01, 0.02};
};

TEST_F(FramesReadOnAsimo, PositionTask) {
  const wbik::Model& m = model();
  auto frames = expectSubsetSuffices(
      m, factory<wbik::PositionTask>(std::cref(m), "bottle_tip", p, "", Axes()),
      randomConfigurations(m, 301));
  EXPECT_TRUE(contains(frames, frame("bottle_tip")));
  frames = expectSubsetSuffices(m,
                                factory<wbik::PositionTask>(std::cref(m), "bottle_tip", p,
                                                            "head_camera", Axes{Axis::X, Axis::Z}),
                                randomConfigurations(m, 302));
  EXPECT_TRUE(contains(frames, frame("head_camera")));
  expectSubsetSuffices(
      m, factory<wbik::PositionTask>(std::cref(m), "glass_orifice", p, "bottle_tip", Axes()),
      randomConfigurations(m, 303));
}

TEST_F(FramesReadOnAsimo, RelativePositionTask) {
  const wbik::Model& m = model();
  expectSubsetSuffices(m,
                       factory<wbik::RelativePositionTask>(std::cref(m), "bottle_tip", p,
                                                           "glass_orifice", p2, "", Axes()),
                       randomConfigurations(m, 311));
  const auto frames = expectSubsetSuffices(
      m,
      factory<wbik::RelativePositionTask>(std::cref(m), "bottle_tip", p, "glass_orifice", p2,
                                          "head_camera", Axes{Axis::Y, Axis::Z}),
      randomConfigurations(m, 312));
  for (const char* name : {"bottle_tip", "glass_orifice", "head_camera"})
    EXPECT_TRUE(contains(frames, frame(name))) << name;
  expectSubsetSuffices(
      m,
      factory<wbik::RelativePositionTask>(std::cref(m), "bottle_tip", p, "glass_orifice", p2,
                                          "glass_orifice", Axes()),
      randomConfigurations(m, 313));
}

TEST_F(FramesReadOnAsimo, OrientationTask) {
  const wbik::Model& m = model();
  expectSubsetSuffices(m, factory<wbik::OrientationTask>(std::cref(m), "bottle_tip", ""),
                       randomConfigurations(m, 321));
  const auto frames = expectSubsetSuffices(
      m, factory<wbik::OrientationTask>(std::cref(m), "bottle_tip", "head_camera"),
      randomConfigurations(m, 322));
  EXPECT_TRUE(contains(frames, frame("head_camera")));
}

TEST_F(FramesReadOnAsimo, JointTaskReadsNoFrame) {
  const wbik::Model& m = model();
  const auto frames =
      expectSubsetSuffices(m, factory<wbik::JointTask>(std::cref(m)), randomConfigurations(m, 331));
  EXPECT_TRUE(frames.empty());
  expectSubsetSuffices(
      m, factory<wbik::JointTask>(std::cref(m), std::vector<std::string>{"head_pan", "l_elbow"}),
      randomConfigurations(m, 332));
}

TEST_F(FramesReadOnAsimo, Attitude1DTaskWithAFrameAttachedReferenceAndTiltAxis) {
  const wbik::Model& m = model();
  const Eigen::Vector3d body_axis = Eigen::Vector3d(0.2, -0.3, 1.0).normalized();
  wbik::Attitude1DOptions options;
  options.initial_tilt_axis = wbik::FrameAxis{"head_camera", Eigen::Vector3d(1.0, 0.3, -0.2)};
  const wbik::FrameAxis reference{"glass_orifice", Eigen::Vector3d(0.1, 0.0, 1.0)};
  // Defaults (world reference, tilt axis on the task frame), then every frame argument.
  expectSubsetSuffices(m,
                       factory<wbik::Attitude1DTask>(std::cref(m), "bottle_tip", body_axis,
                                                     wbik::FrameAxis{}, wbik::Attitude1DOptions{}),
                       randomConfigurations(m, 341));
  const auto frames = expectSubsetSuffices(
      m, factory<wbik::Attitude1DTask>(std::cref(m), "bottle_tip", body_axis, reference, options),
      randomConfigurations(m, 342));
  for (const char* name : {"bottle_tip", "glass_orifice", "head_camera"})
    EXPECT_TRUE(contains(frames, frame(name))) << name;

  // Starting at a pole (phi = 0 and phi = pi), where the initial tilt axis is read, then walking
  // through the pole zone with the held axis. The body axis is chosen at q0 to lie on +-e.
  std::mt19937 rng(343);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q0 = wbik_test::randomConfiguration(m, rng);
    const Eigen::Vector3d e_world =
        frameRotation(m, q0, "glass_orifice") * reference.axis.normalized();
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d at_pole =
        sign * (frameRotation(m, q0, "bottle_tip").transpose() * e_world);
    const auto make = [&m, at_pole, reference, options]() -> std::unique_ptr<wbik::Task> {
      auto task =
          std::make_unique<wbik::Attitude1DTask>(m, "bottle_tip", at_pole, reference, options);
      task->setReference(Eigen::VectorXd::Constant(1, 0.3));
      return task;
    };
    {
      // The start is indeed inside the pole zone.
      auto probe = make();
      wbik::Data data(m);
      Eigen::MatrixXd J(2, m.nv());
      wbik::forwardKinematics(m, data, q0);
      probe->update(m, data, J);
      ASSERT_EQ(static_cast<wbik::Attitude1DTask&>(*probe).poleWeight(), 1.0);
    }
    expectSubsetSuffices(m, make, walkFrom(q0, 344 + trial, 0.003));
  }
}

TEST_F(FramesReadOnAsimo, Attitude2DTaskWithAFallbackAxis) {
  const wbik::Model& m = model();
  const Eigen::Vector3d body_axis = Eigen::Vector3d(0.0, 0.4, 1.0).normalized();
  wbik::Attitude2DOptions options;
  options.fallback_axis = wbik::FrameAxis{"head_camera", Eigen::Vector3d(0.3, 1.0, 0.1)};
  std::mt19937 rng(351);
  const auto make = [&m, body_axis](const wbik::Attitude2DOptions& o,
                                    const Eigen::Vector3d& target) {
    return [&m, body_axis, o, target]() -> std::unique_ptr<wbik::Task> {
      auto task = std::make_unique<wbik::Attitude2DTask>(m, "bottle_tip", body_axis, o);
      task->setReferenceAxis(target);
      task->resetCommand();
      return task;
    };
  };
  expectSubsetSuffices(m, make(wbik::Attitude2DOptions{}, Eigen::Vector3d(1.0, 0.2, 0.4)),
                       randomConfigurations(m, 352));
  const auto frames = expectSubsetSuffices(m, make(options, Eigen::Vector3d(-0.3, 0.5, 0.8)),
                                           randomConfigurations(m, 353));
  for (const char* name : {"bottle_tip", "head_camera"})
    EXPECT_TRUE(contains(frames, frame(name))) << name;

  // At phi = pi, where the fallback axis is read: the target is the opposite of the body axis at
  // q0.
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q0 = wbik_test::randomConfiguration(m, rng);
    const Eigen::Vector3d opposite = -(frameRotation(m, q0, "bottle_tip") * body_axis);
    const TaskFactory factory_at_pi = make(options, opposite);
    {
      auto probe = factory_at_pi();
      wbik::Data data(m);
      Eigen::MatrixXd J(2, m.nv());
      wbik::forwardKinematics(m, data, q0);
      probe->update(m, data, J);
      ASSERT_EQ(static_cast<wbik::Attitude2DTask&>(*probe).alignment(),
                wbik::AxisAlignment::Opposite);
    }
    expectSubsetSuffices(m, factory_at_pi, {q0});
  }
}

TEST_F(FramesReadOnAsimo, CenterOfMassAndTasksWithoutAListMayReadAnyFrame) {
  const wbik::Model& m = model();
  std::vector<int> frames, columns;
  EXPECT_FALSE(wbik::CenterOfMassTask(m).framesRead(frames));
  EXPECT_FALSE(wbik::CenterOfMassTask(m, Axes::horizontal()).framesRead(frames));
  EXPECT_FALSE(wbik_test::AnyFrameTask().framesRead(frames));
  EXPECT_FALSE(wbik::CenterOfMassTask(m).columnsWritten(m, columns));
  EXPECT_FALSE(wbik_test::AnyFrameTask().columnsWritten(m, columns));
}

/// Adds one task of every kind that declares its frames.
void addTasksWithFrameLists(const wbik::Model& m, wbik::TaskSet& set) {
  const Eigen::Vector3d p(0.01, 0.02, 0.03);
  set.add<wbik::PositionTask>(m, "bottle_tip", p, "upper_body", Axes{Axis::X});
  set.add<wbik::RelativePositionTask>(m, "bottle_tip", p, "glass_orifice", p, "r_forearm");
  set.add<wbik::OrientationTask>(m, "glass_orifice", "l_forearm");
  set.add<wbik::Attitude1DTask>(m, "bottle_tip", Eigen::Vector3d::UnitZ(),
                                wbik::FrameAxis{"glass_orifice", Eigen::Vector3d::UnitZ()});
  wbik::Attitude2DOptions options;
  options.fallback_axis = wbik::FrameAxis{"r_upper_arm", Eigen::Vector3d::UnitX()};
  set.add<wbik::Attitude2DTask>(m, "glass_orifice", Eigen::Vector3d::UnitZ(), options);
  set.add<wbik::JointTask>(m);
}

TEST_F(FramesReadOnAsimo, TaskSetKnowsItsFramesUnlessOneTaskMayReadAny) {
  const wbik::Model& m = model();
  {
    wbik::TaskSet set;
    addTasksWithFrameLists(m, set);
    std::vector<int> frames;
    EXPECT_TRUE(set.framesRead(frames));
    const std::set<int> unique(frames.begin(), frames.end());
    for (const char* name :
         {"bottle_tip", "glass_orifice", "upper_body", "r_forearm", "l_forearm", "r_upper_arm"})
      EXPECT_TRUE(unique.count(frame(name))) << name;
    EXPECT_FALSE(unique.count(frame("head_camera")));
    // Every listed frame set together is enough for every task of the set.
    const wbik::KinematicSubset subset(m, frames);
    wbik::Data full(m), partial(m);
    wbik_test::fillWithNaN(partial);
    Eigen::MatrixXd J_full(set.maxDim(), m.nv()), J_subset(set.maxDim(), m.nv());
    for (const Eigen::VectorXd& q : randomConfigurations(m, 361, 20)) {
      wbik::forwardKinematics(m, full, q);
      wbik::forwardKinematics(m, partial, q, subset);
      set.update(m, full, J_full);
      const Eigen::MatrixXd expected = J_full;
      set.update(m, partial, J_subset);
      ASSERT_TRUE(expected.allFinite());
      EXPECT_EQ(J_subset, expected);
    }
  }
  {
    wbik::TaskSet set;
    set.add<wbik::CenterOfMassTask>(m);
    std::vector<int> frames;
    EXPECT_FALSE(set.framesRead(frames));
  }
  {
    wbik::TaskSet set;
    addTasksWithFrameLists(m, set);
    set.add<wbik::CenterOfMassTask>(m, Axes::horizontal());
    std::vector<int> frames;
    EXPECT_FALSE(set.framesRead(frames));
  }
  {
    wbik::TaskSet set;
    set.add<wbik::CenterOfMassTask>(m);
    addTasksWithFrameLists(m, set);
    std::vector<int> frames;
    EXPECT_FALSE(set.framesRead(frames)) << "the position of the task in the set does not matter";
  }
  {
    wbik::TaskSet empty;
    std::vector<int> frames;
    EXPECT_TRUE(empty.framesRead(frames));
    EXPECT_TRUE(frames.empty());
  }
}

TEST_F(FramesReadOnAsimo, ColumnsWrittenAreThoseOfTheJointsMovingTheFramesRead) {
  const wbik::Model& m = model();
  std::vector<int> columns;
  ASSERT_TRUE(wbik::Attitude2DTask(m, "glass_orifice").columnsWritten(m, columns));
  const std::set<int> glass(columns.begin(), columns.end());
  for (const char* dof : {"heel_x", "ub_z", "ub_pan", "r_shoulder_pitch", "r_wrist"})
    EXPECT_TRUE(glass.count(m.dofIndex(dof))) << dof;
  for (const char* dof : {"head_pan", "head_tilt", "l_shoulder_pitch", "l_wrist"})
    EXPECT_FALSE(glass.count(m.dofIndex(dof))) << dof;
  columns.clear();
  ASSERT_TRUE(wbik::JointTask(m, {"l_elbow", "head_pan"}).columnsWritten(m, columns));
  EXPECT_EQ(columns, (std::vector<int>{m.dofIndex("l_elbow"), m.dofIndex("head_pan")}));

  wbik::TaskSet set;
  addTasksWithFrameLists(m, set);  // ends in a JointTask of every coordinate
  columns.clear();
  EXPECT_TRUE(set.columnsWritten(m, columns));
  EXPECT_EQ(std::set<int>(columns.begin(), columns.end()).size(), static_cast<std::size_t>(m.nv()));
  set.add<wbik::CenterOfMassTask>(m).setActive(false);  // inactive tasks count: they may return
  EXPECT_FALSE(set.columnsWritten(m, columns));
}

TEST_F(FramesReadOnAsimo, SolverUpdatesOnlyTheJointsThePouringTasksRead) {
  const wbik::Model& m = model();
  const int bottle = frame("bottle_tip"), glass = frame("glass_orifice");
  // The joints on the paths of the two frames, walked by hand.
  std::set<int> on_paths;
  for (int f : {bottle, glass})
    for (int j = m.frame(f).parent_joint; j >= 0; j = m.parents()[static_cast<std::size_t>(j)])
      on_paths.insert(j);
  const wbik::JointLimitCost cost(m);
  {
    wbik::TaskSet set;
    set.add<wbik::RelativePositionTask>(m, "bottle_tip", "glass_orifice");
    set.add<wbik::Attitude1DTask>(m, "bottle_tip");
    const wbik::Solver solver(m, set, &cost);
    const std::vector<int>& joints = solver.kinematicSubset().joints();
    EXPECT_FALSE(contains(joints, m.jointIndex("head_pan")));
    EXPECT_FALSE(contains(joints, m.jointIndex("head_tilt")));
    EXPECT_EQ(std::set<int>(joints.begin(), joints.end()), on_paths);
    EXPECT_TRUE(contains(solver.kinematicSubset().frames(), bottle));
    EXPECT_TRUE(contains(solver.kinematicSubset().frames(), glass));
    EXPECT_LT(static_cast<int>(joints.size()), m.numJoints());
  }
  {
    wbik::TaskSet set;
    set.add<wbik::RelativePositionTask>(m, "bottle_tip", "glass_orifice");
    set.add<wbik::Attitude1DTask>(m, "bottle_tip");
    set.add<wbik::CenterOfMassTask>(m, Axes::horizontal());
    const wbik::Solver solver(m, set, &cost);
    std::vector<int> all_joints, all_frames;
    for (int j = 0; j < m.numJoints(); ++j)
      all_joints.push_back(j);
    for (int f = 0; f < m.numFrames(); ++f)
      all_frames.push_back(f);
    EXPECT_EQ(solver.kinematicSubset().joints(), all_joints);
    EXPECT_EQ(solver.kinematicSubset().frames(), all_frames);
  }
}

}  // namespace
