#include "wbik/intervals/vector_interval.hpp"

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/detail/all_finite.hpp"
#include "wbik/intervals/displacement_interval.hpp"
#include "wbik/task.hpp"

namespace wbik {

void VectorInterval::bind(Task& task) {
  auto* vector_task = dynamic_cast<VectorTask*>(&task);
  if (vector_task == nullptr)
    throw std::invalid_argument(std::string(kind()) + " needs a task with a vector command; '" +
                                task.name() +
                                "' is an axis task (use ConeInterval for axis tasks)");
  if (shapeSize() != vector_task->commandSize())
    throw std::invalid_argument(std::string(kind()) + " has " + std::to_string(shapeSize()) +
                                " axes but task '" + task.name() + "' commands " +
                                std::to_string(vector_task->commandSize()) + " values");
  task_ = vector_task;
  displacement_ = Eigen::VectorXd::Zero(shapeSize());
  previous_displacement_ = Eigen::VectorXd::Zero(shapeSize());
  step_ = Eigen::VectorXd::Zero(shapeSize());
}

void VectorInterval::apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) {
  if (task_ == nullptr) return;
  // The displacement before the step is kept for rollback(): a swap of two pointers.
  previous_displacement_.swap(displacement_);
  if (task_gradient.size() >= step_.size()) {
    step_ = -stepWidth() * task_gradient.head(step_.size());  // eq. 10
    if (!detail::allFinite(step_.data(), step_.size())) step_.setZero();
  } else {
    step_.setZero();
  }
  if (slowDownBand() > 0.0) slowDown(previous_displacement_, step_);
  capStep(step_);
  displacement_ = previous_displacement_ + step_;
  clip(displacement_);
  writeCommand();
}

void VectorInterval::rollback() {
  if (task_ != nullptr) displacement_.swap(previous_displacement_);
}

void VectorInterval::reset() {
  if (task_ == nullptr) return;
  displacement_.setZero();
  previous_displacement_.setZero();
  writeCommand();
}

void VectorInterval::clipDisplacement() {
  if (task_ != nullptr) {
    clip(displacement_);
    previous_displacement_ = displacement_;
  }
}

void VectorInterval::writeCommand() {
  const Eigen::VectorXd& reference = task_->reference();
  Eigen::VectorXd& command = task_->command_;
  // A zero entry copies the reference, so a zero-size interval reproduces it bit for bit
  // (x + 0.0 would turn a reference of -0.0 into +0.0).
  for (Eigen::Index i = 0; i < displacement_.size(); ++i)
    command[i] = displacement_[i] == 0.0 ? reference[i] : reference[i] + displacement_[i];
}

}  // namespace wbik
