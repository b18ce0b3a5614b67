#pragma once
// Several tasks stacked into one task vector and one Jacobian (the pouring task: 3 + 1 + 2 rows),
// each optionally with a displacement interval. Tasks write straight into the stacked storage.

#include <array>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/errors.hpp"
#include "wbik/interval.hpp"
#include "wbik/task.hpp"

// WBIK_CHECKED turns on checks that cost time on the hot path and abort with a message when a
// task breaks its contract (Task::columnsWritten). On by default in builds without NDEBUG
// (Debug, the sanitizer presets); define WBIK_CHECKED=0 or 1 to choose.
#ifndef WBIK_CHECKED
#ifdef NDEBUG
#define WBIK_CHECKED 0
#else
#define WBIK_CHECKED 1
#endif
#endif

namespace wbik {

class TaskSet {
 public:
  TaskSet() = default;

  /// Constructs a task of type T in place; the reference stays valid for the set's lifetime.
  template <class T, class... Args>
  T& add(Args&&... args) {
    auto task = std::make_unique<T>(std::forward<Args>(args)...);
    T& ref = *task;
    entries_.push_back(Entry{std::move(task), nullptr, 0, {}});
    max_dim_ += ref.dim();
    return ref;
  }

  /// Attaches an interval of type I to `task` (which must belong to this set). Replaces any
  /// earlier one. Throws std::invalid_argument for a foreign task or an unsuitable interval.
  template <class I, class... Args>
  I& attachInterval(Task& task, Args&&... args) {
    Entry& entry = find(task);
    auto interval = std::make_unique<I>(std::forward<Args>(args)...);
    interval->bind(task);
    I& ref = *interval;
    entry.interval = std::move(interval);
    return ref;
  }
  /// Removes the interval of `task`: exact tracking again.
  void detachInterval(Task& task) { find(task).interval.reset(); }
  Interval* interval(const Task& task) const { return find(task).interval.get(); }

  int numTasks() const { return static_cast<int>(entries_.size()); }
  Task& task(int i) { return *entries_.at(static_cast<std::size_t>(i)).task; }
  const Task& task(int i) const { return *entries_.at(static_cast<std::size_t>(i)).task; }
  /// Rows of all tasks, active or not: the size solvers allocate for.
  int maxDim() const { return max_dim_; }
  /// Rows of the active tasks, as stacked by the last update().
  int activeDim() const { return active_dim_; }
  /// After update(): the priority levels with active rows (Task::setLevel), and one past the last
  /// row of each (ascending; update() stacks the rows level by level, in the order the tasks were
  /// added within a level). One level, ending at activeDim(), when every task is at level 0.
  static constexpr int kMaxLevels = Task::kMaxLevel + 1;
  int numLevels() const { return num_levels_; }
  int levelRowEnd(int k) const { return level_row_ends_[static_cast<std::size_t>(k)]; }
  /// First row of task i in the stacked vector (valid for active tasks after update()). Throws
  /// std::out_of_range for i outside [0, numTasks()).
  int rowOffset(int i) const;

  /// Appends the frames the tasks read (Task::framesRead); false when one of them may read any.
  bool framesRead(std::vector<int>& frames) const;

  /// Appends the columns the tasks write (Task::columnsWritten), inactive ones included since
  /// they may be switched on later; false when one of them may write any.
  bool columnsWritten(const Model& model, std::vector<int>& columns) const;

  /// Set-up check of a solver: throws ModelError naming the first task that was built for
  /// another model than `model`, or that reads a frame or writes a column `model` does not have
  /// (e.g. a frame added by ModelBuilder(model).addFrame(...) to a copy). In checked builds it
  /// also records each task's declared columns for checkColumnsWritten().
  void checkModel(const Model& model);

  /// Checked builds: aborts with a message when a task's rows from the last update() are
  /// non-zero in a column its columnsWritten() left out, which would make the solver silently
  /// wrong. Needs checkModel() first (tasks added later are skipped). Elsewhere: nothing.
  void checkColumnsWritten(const Eigen::Ref<const Eigen::MatrixXd>& jacobian) const;

  // ---- hot path, used by the solver; none of these allocate ----

  bool referencesValid() const;
  /// command := reference for every task (before intervals displace some of them). Opens the
  /// step's transaction: rollback() returns every task and interval to the state before this.
  void resetCommands();
  /// Evaluates every active task into the top activeDim() rows of `jacobian`; returns activeDim().
  int update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian);
  /// Stacked errors of the active tasks (activeDim() entries).
  void error(Eigen::Ref<Eigen::VectorXd> error) const;
  /// The rows of the active tasks with a gain of their own: velocity = gain / dt * error (the
  /// others keep the solver's gain).
  void applyOwnGains(const Eigen::Ref<const Eigen::VectorXd>& error, double dt,
                     Eigen::Ref<Eigen::VectorXd> velocity) const;
  void rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const;
  /// 1 / weight of each row of the active tasks (Task::setWeight); false, with nothing written,
  /// when every active task has weight 1.
  bool rowInverseWeights(Eigen::Ref<Eigen::VectorXd> inverse_weights) const;
  bool hasIntervals() const;
  /// Hands each active task's interval its slice of dH/dx (eq. 9) and lets it move the command.
  void applyIntervals(const Eigen::Ref<const Eigen::VectorXd>& task_gradient);
  /// The step succeeded: what resetCommands() and applyIntervals() did stays.
  void commit();
  /// The step was rejected: undoes applyIntervals() and resetCommands() of this step (Interval::
  /// rollback, Task::rollback), so that a rejected step leaves every command, displacement and
  /// held axis as it was. Nothing happens when no step is open.
  void rollback();

 private:
  int num_levels_ = 0;
  std::array<int, kMaxLevels> level_row_ends_{};

  struct Entry {
    std::unique_ptr<Task> task;
    std::unique_ptr<Interval> interval;
    int row;
    std::vector<bool> declared = {};  // checked builds: the columns columnsWritten() declares
  };
  Entry& find(const Task& task);
  const Entry& find(const Task& task) const;

  std::vector<Entry> entries_;
  int max_dim_ = 0;
  int active_dim_ = 0;
  bool commands_reset_ = false, intervals_applied_ = false;
};

}  // namespace wbik
