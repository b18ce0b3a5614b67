#pragma once
// A displacement interval around a task's reference (Section IV): the cost gradient mapped into
// task space moves the command inside the interval, which is clipped to stay inside it.

#include <Eigen/Core>

#include "wbik/task.hpp"

namespace wbik {

class Interval {
 public:
  virtual ~Interval() = default;
  /// Binds to the task it displaces; throws std::invalid_argument when the task has the wrong
  /// kind (vector vs axis) or size. Called once by TaskSet::attachInterval().
  virtual void bind(Task& task) = 0;
  /// One step: `task_gradient` is dH/dx of the bound task's rows (eq. 9). Moves the displacement
  /// by -step_width * gradient (eq. 10 or 11), clips it (eq. 12-13) and sets the task's command.
  /// Must not allocate or throw.
  virtual void apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) = 0;
  /// Undoes the last apply(): the state is again what it was before it. The solver calls it
  /// (once, and only after an apply() of the same step) when it rejects the step, so that a
  /// rejected step moves no interval. The task's command is put back by Task::rollback().
  /// Must not allocate or throw.
  virtual void rollback() = 0;
  /// Forgets the displacement: the command is the reference again.
  virtual void reset() = 0;
};

}  // namespace wbik
