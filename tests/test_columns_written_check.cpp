// In checked builds (no NDEBUG, or WBIK_CHECKED=1) the solver verifies Task::columnsWritten
// against what update() wrote: a task that declares too few columns would otherwise make the
// solver silently wrong, since it leaves undeclared columns out of its products.
#include <gtest/gtest.h>

#include <vector>

#include "support/arm_model.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

// The tip position, declaring only the first two of the joints that move it.
class UnderDeclaredTask : public wbik::PositionTask {
 public:
  using PositionTask::PositionTask;
  bool columnsWritten(const wbik::Model&, std::vector<int>& columns) const override {
    columns.insert(columns.end(), {0, 1});
    return true;
  }
};

TEST(ColumnsWrittenCheck, ATaskWritingAnUndeclaredColumnFailsLoudly) {
#if !WBIK_CHECKED
  GTEST_SKIP() << "the check is compiled in builds without NDEBUG (Debug, sanitizers) only";
#else
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const wbik::Model model = wbik_test::makeArm(5);
  wbik::TaskSet tasks;
  tasks.add<UnderDeclaredTask>(model, "tip").setReference(Eigen::Vector3d(0.5, 0.2, 0.1));
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.3);
  EXPECT_DEATH(solver.step(data, q, 0.01),
               "task 'position\\(tip\\)' wrote .* into column 2 .* columnsWritten");
#endif
}

TEST(ColumnsWrittenCheck, HonestTasksPass) {
  const wbik::Model model = wbik_test::makeArm(5);
  wbik::TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.5, 0.2, 0.1));
  wbik::Solver solver(model, tasks, nullptr);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.3);
  for (int k = 0; k < 10; ++k)
    EXPECT_TRUE(solver.step(data, q, 0.01).ok());
}

}  // namespace
