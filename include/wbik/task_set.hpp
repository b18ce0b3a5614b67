#pragma once
// Several tasks stacked into one task vector and one Jacobian (the pouring task: 3 + 1 + 2 rows),
// each optionally with a displacement interval. Tasks write straight into the stacked storage.

#include <memory>
#include <stdexcept>
#include <vector>

#include "wbik/interval.hpp"
#include "wbik/task.hpp"

namespace wbik {

class TaskSet {
 public:
  TaskSet() = default;

  /// Constructs a task of type T in place; the reference stays valid for the set's lifetime.
  template <class T, class... Args>
  T& add(Args&&... args) {
    auto task = std::make_unique<T>(std::forward<Args>(args)...);
    T& ref = *task;
    entries_.push_back(Entry{std::move(task), nullptr, 0});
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
  /// First row of task i in the stacked vector (valid for active tasks after update()).
  int rowOffset(int i) const { return entries_[static_cast<std::size_t>(i)].row; }

  /// Appends the frames the tasks read (Task::framesRead); false when one of them may read any.
  bool framesRead(std::vector<int>& frames) const {
    bool known = true;
    for (const Entry& e : entries_)
      known = e.task->framesRead(frames) && known;
    return known;
  }

  /// Appends the columns the tasks write (Task::columnsWritten), inactive ones included since
  /// they may be switched on later; false when one of them may write any.
  bool columnsWritten(const Model& model, std::vector<int>& columns) const {
    bool known = true;
    for (const Entry& e : entries_)
      known = e.task->columnsWritten(model, columns) && known;
    return known;
  }

  // ---- hot path, used by the solver; none of these allocate ----

  bool referencesValid() const {
    for (const Entry& e : entries_)
      if (e.task->active() && !e.task->referenceIsValid()) return false;
    return true;
  }
  /// command := reference for every task (before intervals displace some of them).
  void resetCommands() {
    for (Entry& e : entries_)
      e.task->resetCommand();
  }
  /// Evaluates every active task into the top activeDim() rows of `jacobian`; returns activeDim().
  int update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) {
    int row = 0;
    for (Entry& e : entries_) {
      e.row = row;
      if (!e.task->active()) continue;
      e.task->update(model, data, jacobian.middleRows(row, e.task->dim()));
      row += e.task->dim();
    }
    active_dim_ = row;
    return row;
  }
  /// Stacked errors of the active tasks (activeDim() entries).
  void error(Eigen::Ref<Eigen::VectorXd> error) const {
    for (const Entry& e : entries_)
      if (e.task->active()) e.task->error(error.segment(e.row, e.task->dim()));
  }
  void rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const {
    for (const Entry& e : entries_)
      if (e.task->active()) e.task->rowSoftness(softness.segment(e.row, e.task->dim()));
  }
  bool hasIntervals() const {
    for (const Entry& e : entries_)
      if (e.task->active() && e.interval) return true;
    return false;
  }
  /// Hands each active task's interval its slice of dH/dx (eq. 9) and lets it move the command.
  void applyIntervals(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) {
    for (Entry& e : entries_)
      if (e.task->active() && e.interval)
        e.interval->apply(task_gradient.segment(e.row, e.task->dim()));
  }

 private:
  struct Entry {
    std::unique_ptr<Task> task;
    std::unique_ptr<Interval> interval;
    int row;
  };
  Entry& find(const Task& task) {
    for (Entry& e : entries_)
      if (e.task.get() == &task) return e;
    throw std::invalid_argument("task '" + task.name() + "' does not belong to this task set");
  }
  const Entry& find(const Task& task) const { return const_cast<TaskSet*>(this)->find(task); }

  std::vector<Entry> entries_;
  int max_dim_ = 0;
  int active_dim_ = 0;
};

}  // namespace wbik
