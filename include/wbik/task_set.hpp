#pragma once
// Several tasks stacked into one task vector and one Jacobian (the pouring task: 3 + 1 + 2 rows),
// each optionally with a displacement interval. Tasks write straight into the stacked storage.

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
  /// First row of task i in the stacked vector (valid for active tasks after update()). Throws
  /// std::out_of_range for i outside [0, numTasks()).
  int rowOffset(int i) const {
    if (i < 0 || i >= numTasks())
      throw std::out_of_range("TaskSet::rowOffset: task index " + std::to_string(i) +
                              " outside [0, " + std::to_string(numTasks()) + ")");
    return entries_[static_cast<std::size_t>(i)].row;
  }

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

  /// Set-up check of a solver: throws ModelError naming the first task that was built for
  /// another model than `model`, or that reads a frame or writes a column `model` does not have
  /// (e.g. a frame added by ModelBuilder(model).addFrame(...) to a copy). In checked builds it
  /// also records each task's declared columns for checkColumnsWritten().
  void checkModel(const Model& model) {
    for (Entry& e : entries_) {
      const Task& t = *e.task;
      const std::string prefix = "task '" + t.name() + "'";
      if (t.modelId() != 0 && t.modelId() != model.id())
        throw ModelError(prefix +
                         " was built for another model than the solver's; build tasks, costs, "
                         "Data and the solver on the same Model object (or copies of it)");
      std::vector<int> frames, columns;
      if (t.framesRead(frames))
        for (int f : frames)
          if (f < -1 || f >= model.numFrames())
            throw ModelError(prefix + " reads frame index " + std::to_string(f) +
                             ", which the solver's model (with " +
                             std::to_string(model.numFrames()) +
                             " frames) does not have: it was built for another model");
      const bool known = t.columnsWritten(model, columns);
      for (int c : columns)
        if (c < 0 || c >= model.nv())
          throw ModelError(prefix + " declares column " + std::to_string(c) +
                           ", which the solver's model (nv = " + std::to_string(model.nv()) +
                           ") does not have: it was built for another model");
#if WBIK_CHECKED
      e.declared.assign(static_cast<std::size_t>(model.nv()), !known);
      for (int c : columns)
        e.declared[static_cast<std::size_t>(c)] = true;
#else
      (void)known;
#endif
    }
  }

  /// Checked builds: aborts with a message when a task's rows from the last update() are
  /// non-zero in a column its columnsWritten() left out, which would make the solver silently
  /// wrong. Needs checkModel() first (tasks added later are skipped). Elsewhere: nothing.
  void checkColumnsWritten(const Eigen::Ref<const Eigen::MatrixXd>& jacobian) const {
#if WBIK_CHECKED
    for (const Entry& e : entries_) {
      if (!e.task->active() || e.declared.empty()) continue;
      for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
        if (e.declared[static_cast<std::size_t>(c)]) continue;
        for (int r = 0; r < e.task->dim(); ++r) {
          if (jacobian(e.row + r, c) == 0.0) continue;
          std::fprintf(stderr,
                       "wbik: task '%s' wrote %g into column %ld of its row %d, a column its "
                       "columnsWritten() does not declare\n",
                       e.task->name().c_str(), jacobian(e.row + r, c), static_cast<long>(c), r);
          std::abort();
        }
      }
    }
#else
    (void)jacobian;
#endif
  }

  // ---- hot path, used by the solver; none of these allocate ----

  bool referencesValid() const {
    for (const Entry& e : entries_)
      if (e.task->active() && !e.task->referenceIsValid()) return false;
    return true;
  }
  /// command := reference for every task (before intervals displace some of them). Opens the
  /// step's transaction: rollback() returns every task and interval to the state before this.
  void resetCommands() {
    for (Entry& e : entries_)
      e.task->resetCommand();
    commands_reset_ = true;
    intervals_applied_ = false;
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
  /// The rows of the active tasks with a gain of their own: velocity = gain / dt * error (the
  /// others keep the solver's gain).
  void applyOwnGains(const Eigen::Ref<const Eigen::VectorXd>& error, double dt,
                     Eigen::Ref<Eigen::VectorXd> velocity) const {
    for (const Entry& e : entries_) {
      const double gain = e.task->gain();
      if (gain > 0.0 && e.task->active())
        velocity.segment(e.row, e.task->dim()) = (gain / dt) * error.segment(e.row, e.task->dim());
    }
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
    intervals_applied_ = true;
  }
  /// The step succeeded: what resetCommands() and applyIntervals() did stays.
  void commit() {
    commands_reset_ = intervals_applied_ = false;
  }
  /// The step was rejected: undoes applyIntervals() and resetCommands() of this step (Interval::
  /// rollback, Task::rollback), so that a rejected step leaves every command, displacement and
  /// held axis as it was. Nothing happens when no step is open.
  void rollback() {
    if (intervals_applied_)
      for (Entry& e : entries_)
        if (e.task->active() && e.interval) e.interval->rollback();
    if (commands_reset_)
      for (Entry& e : entries_)
        e.task->rollback();
    commit();
  }

 private:
  struct Entry {
    std::unique_ptr<Task> task;
    std::unique_ptr<Interval> interval;
    int row;
    std::vector<bool> declared = {};  // checked builds: the columns columnsWritten() declares
  };
  Entry& find(const Task& task) {
    for (Entry& e : entries_)
      if (e.task.get() == &task) return e;
    throw std::invalid_argument("task '" + task.name() + "' does not belong to this task set");
  }
  const Entry& find(const Task& task) const {
    return const_cast<TaskSet*>(this)->find(task);
  }

  std::vector<Entry> entries_;
  int max_dim_ = 0;
  int active_dim_ = 0;
  bool commands_reset_ = false, intervals_applied_ = false;
};

}  // namespace wbik
