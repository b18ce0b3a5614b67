#include "wbik/task_set.hpp"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/errors.hpp"
#include "wbik/interval.hpp"
#include "wbik/task.hpp"

namespace wbik {

int TaskSet::rowOffset(int i) const {
  if (i < 0 || i >= numTasks())
    throw std::out_of_range("TaskSet::rowOffset: task index " + std::to_string(i) +
                            " outside [0, " + std::to_string(numTasks()) + ")");
  return entries_[static_cast<std::size_t>(i)].row;
}

bool TaskSet::framesRead(std::vector<int>& frames) const {
  bool known = true;
  for (const Entry& e : entries_)
    known = e.task->framesRead(frames) && known;
  return known;
}

bool TaskSet::columnsWritten(const Model& model, std::vector<int>& columns) const {
  bool known = true;
  for (const Entry& e : entries_)
    known = e.task->columnsWritten(model, columns) && known;
  return known;
}

void TaskSet::checkModel(const Model& model) {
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
                           ", which the solver's model (with " + std::to_string(model.numFrames()) +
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

void TaskSet::checkColumnsWritten(const Eigen::Ref<const Eigen::MatrixXd>& jacobian) const {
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

bool TaskSet::referencesValid() const {
  for (const Entry& e : entries_)
    if (e.task->active() && !e.task->referenceIsValid()) return false;
  return true;
}

void TaskSet::resetCommands() {
  for (Entry& e : entries_)
    e.task->resetCommand();
  commands_reset_ = true;
  intervals_applied_ = false;
}

int TaskSet::update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  int row = 0, lowest = 0;
  for (const Entry& e : entries_)
    lowest = std::max(lowest, e.task->level());
  // The rows of level 0 first, then level 1, ...: each level's rows are contiguous. With one
  // level (lowest == 0) this is one pass in the order the tasks were added.
  num_levels_ = 0;
  for (int level = 0; level <= lowest; ++level) {
    const int first = row;
    for (Entry& e : entries_) {
      if (lowest > 0 && e.task->level() != level) continue;
      e.row = row;
      if (!e.task->active()) continue;
      e.task->update(model, data, jacobian.middleRows(row, e.task->dim()));
      row += e.task->dim();
    }
    if (row > first) level_row_ends_[static_cast<std::size_t>(num_levels_++)] = row;
  }
  active_dim_ = row;
  return row;
}

void TaskSet::error(Eigen::Ref<Eigen::VectorXd> error) const {
  for (const Entry& e : entries_)
    if (e.task->active()) e.task->error(error.segment(e.row, e.task->dim()));
}

void TaskSet::applyOwnGains(const Eigen::Ref<const Eigen::VectorXd>& error, double dt,
                            Eigen::Ref<Eigen::VectorXd> velocity) const {
  for (const Entry& e : entries_) {
    const double gain = e.task->gain();
    if (gain > 0.0 && e.task->active())
      velocity.segment(e.row, e.task->dim()) = (gain / dt) * error.segment(e.row, e.task->dim());
  }
}

void TaskSet::rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const {
  for (const Entry& e : entries_)
    if (e.task->active()) e.task->rowSoftness(softness.segment(e.row, e.task->dim()));
}

bool TaskSet::rowInverseWeights(Eigen::Ref<Eigen::VectorXd> inverse_weights) const {
  bool weighted = false;
  for (const Entry& e : entries_)
    weighted |= e.task->active() && e.task->weight() != 1.0;
  if (!weighted) return false;
  for (const Entry& e : entries_)
    if (e.task->active())
      inverse_weights.segment(e.row, e.task->dim()).setConstant(1.0 / e.task->weight());
  return true;
}

bool TaskSet::hasIntervals() const {
  for (const Entry& e : entries_)
    if (e.task->active() && e.interval) return true;
  return false;
}

void TaskSet::applyIntervals(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) {
  for (Entry& e : entries_)
    if (e.task->active() && e.interval)
      e.interval->apply(task_gradient.segment(e.row, e.task->dim()));
  intervals_applied_ = true;
}

void TaskSet::commit() {
  commands_reset_ = intervals_applied_ = false;
}

void TaskSet::rollback() {
  if (intervals_applied_)
    for (Entry& e : entries_)
      if (e.task->active() && e.interval) e.interval->rollback();
  if (commands_reset_)
    for (Entry& e : entries_)
      e.task->rollback();
  commit();
}

TaskSet::Entry& TaskSet::find(const Task& task) {
  for (Entry& e : entries_)
    if (e.task.get() == &task) return e;
  throw std::invalid_argument("task '" + task.name() + "' does not belong to this task set");
}

const TaskSet::Entry& TaskSet::find(const Task& task) const {
  return const_cast<TaskSet*>(this)->find(task);
}

}  // namespace wbik
