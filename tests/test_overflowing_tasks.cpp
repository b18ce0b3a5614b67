// Tasks at finite but overflowing configurations (a prismatic coordinate at DBL_MAX, a world
// point at -1e308): the task's value overflows to infinity. The step must be rejected with
// nothing changed, and the task must keep the columns it does not declare exactly zero: d x 0
// or NaN * 0 there used to write NaN, which the checked builds' columnsWritten() contract check
// (rightly) aborted on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cstring>
#include <vector>

#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/look_at_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"

namespace {

// base -- slide (prismatic x) -- carriage -- arm (continuous y) -- hand
//      -- neck (continuous z) -- head
//      -- other (continuous x) -- elsewhere: on no path the tasks below read.
wbik::Model branchedModel() {
  wbik::ModelBuilder b;
  b.addLink({"base"});
  auto joint = [&](const char* name, wbik::JointType type, const char* parent, const char* child,
                   const Eigen::Vector3d& axis, const Eigen::Vector3d& offset) {
    b.addLink({child, 1.0, Eigen::Vector3d(0.05, 0, 0), Eigen::Matrix3d::Identity() * 0.01});
    wbik::JointSpec j;
    j.name = name;
    j.type = type;
    j.parent = parent;
    j.child = child;
    j.axis = axis;
    j.origin = Eigen::Isometry3d(Eigen::Translation3d(offset));
    if (type == wbik::JointType::Prismatic) {  // a rail as long as a double allows
      j.lower = -DBL_MAX;
      j.upper = DBL_MAX;
    }
    b.addJoint(j);
  };
  joint("slide", wbik::JointType::Prismatic, "base", "carriage", Eigen::Vector3d::UnitX(),
        Eigen::Vector3d::Zero());
  joint("arm", wbik::JointType::Continuous, "carriage", "hand", Eigen::Vector3d::UnitY(),
        Eigen::Vector3d(0, 0, 0.3));
  joint("neck", wbik::JointType::Continuous, "base", "head", Eigen::Vector3d::UnitZ(),
        Eigen::Vector3d(0, 0, 1.0));
  joint("other", wbik::JointType::Continuous, "base", "elsewhere", Eigen::Vector3d::UnitX(),
        Eigen::Vector3d(0, 0.5, 0));
  return b.build();
}

bool bitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Every column the task does not declare is exactly zero after update().
void expectUndeclaredColumnsZero(const wbik::Model& model, wbik::Task& task,
                                 const Eigen::VectorXd& q) {
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(task.dim(), model.nv());
  task.resetCommand();
  task.update(model, data, J);
  std::vector<int> declared;
  ASSERT_TRUE(task.columnsWritten(model, declared));
  for (int c = 0; c < model.nv(); ++c) {
    if (std::find(declared.begin(), declared.end(), c) != declared.end()) continue;
    for (int r = 0; r < task.dim(); ++r)
      EXPECT_EQ(J(r, c), 0.0) << task.name() << ", row " << r << ", column " << c;
  }
}

void expectRejectedUnchanged(const wbik::Model& model, wbik::TaskSet& tasks,
                             const Eigen::VectorXd& q0) {
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  Eigen::VectorXd q = q0;
  const wbik::SolverStatus status = solver.step(data, q, 0.002);
  EXPECT_EQ(status.code, wbik::StepCode::NumericalFailure);
  EXPECT_TRUE(bitwiseEqual(q, q0));
}

Eigen::VectorXd slideAtDblMax(const wbik::Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv());
  q[model.dofIndex("slide")] = DBL_MAX;
  return q;
}

TEST(OverflowingTasks, RelativePositionInAMovingFrameKeepsUndeclaredColumnsZero) {
  const wbik::Model model = branchedModel();
  const Eigen::VectorXd q = slideAtDblMax(model);
  wbik::TaskSet tasks;
  // hand - (-1e308, 0, 0): DBL_MAX + 1e308 overflows; projected into the turning head.
  auto& task = tasks.add<wbik::RelativePositionTask>(model, "hand", Eigen::Vector3d::Zero(), "",
                                                     Eigen::Vector3d(-1e308, 0, 0), "head");
  task.setReference(Eigen::Vector3d::Zero());
  expectUndeclaredColumnsZero(model, task, q);
  expectRejectedUnchanged(model, tasks, q);
}

TEST(OverflowingTasks, LookAtFromAnEyeAtInfinityKeepsUndeclaredColumnsZeroAndIsRejected) {
  const wbik::Model model = branchedModel();
  const Eigen::VectorXd q = slideAtDblMax(model);
  wbik::TaskSet tasks;
  auto& task = tasks.add<wbik::LookAtTask>(model, "hand", Eigen::Vector3d::UnitX());
  task.setReference(Eigen::Vector3d(-1e308, 0, 0));
  expectUndeclaredColumnsZero(model, task, q);
  expectRejectedUnchanged(model, tasks, q);
}

TEST(OverflowingTasks, LookAtATargetBeyondTheRangeOfTheDistanceIsRejected) {
  // Eye and target finite, their distance is not: a line of sight of (0, 0, 0) once made the
  // step Ok with a meaningless zero error.
  const wbik::Model model = branchedModel();
  wbik::TaskSet tasks;
  tasks.add<wbik::LookAtTask>(model, "head", Eigen::Vector3d::UnitX())
      .setReference(Eigen::Vector3d(-DBL_MAX, 0, 0));
  expectRejectedUnchanged(model, tasks, Eigen::VectorXd::Zero(model.nv()));
}

TEST(OverflowingTasks, AMimicJointOverflowedByAFiniteCoordinateIsAnInvalidConfiguration) {
  // base -- leader (continuous z) -- upper -- follower (continuous y, 1e300 x leader) -- lower.
  // q = 1e10 is finite, the follower's angle is not: its NaN sine and cosine made a NaN rotation,
  // which a task projecting into the follower's frame spread into columns it does not declare.
  wbik::ModelBuilder b;
  b.addLink({"base"});
  for (const char* link : {"upper", "lower"})
    b.addLink({link, 1.0, Eigen::Vector3d(0.05, 0, 0), Eigen::Matrix3d::Identity() * 0.01});
  wbik::JointSpec leader;
  leader.name = "leader";
  leader.type = wbik::JointType::Continuous;
  leader.parent = "base";
  leader.child = "upper";
  leader.axis = Eigen::Vector3d::UnitZ();
  b.addJoint(leader);
  wbik::JointSpec follower = leader;
  follower.name = "follower";
  follower.parent = "upper";
  follower.child = "lower";
  follower.axis = Eigen::Vector3d::UnitY();
  follower.origin = Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0));
  follower.mimic = wbik::MimicSpec{"leader", 1e300, 0.0};
  b.addJoint(follower);
  const wbik::Model model = b.build();

  wbik::TaskSet tasks;
  tasks
      .add<wbik::RelativePositionTask>(model, "lower", Eigen::Vector3d(0.1, 0, 0), "lower",
                                       Eigen::Vector3d::Zero(), "lower")
      .setReference(Eigen::Vector3d(0.1, 0, 0));
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(model.nv(), 1e10);
  Eigen::VectorXd q = q0;
  EXPECT_EQ(solver.step(data, q, 0.002).code, wbik::StepCode::InvalidConfiguration);
  EXPECT_TRUE(bitwiseEqual(q, q0));
  // Within range the same set-up steps.
  q.setConstant(1e-301);
  EXPECT_TRUE(solver.step(data, q, 0.002).ok());
}

}  // namespace
