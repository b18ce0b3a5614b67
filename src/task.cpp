#include "wbik/task.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/all_finite.hpp"
#include "wbik/detail/compiler.hpp"
#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"

namespace wbik {

int frameOrWorld(const Model& model, std::string_view name) {
  return name.empty() ? 0 : model.frameIndex(name);
}

Task& Task::setGain(double gain) {
  if (!(gain > 0.0 && gain <= 1.0))
    throw std::invalid_argument("task '" + name_ + "': gain must be in (0, 1], not " +
                                std::to_string(gain));
  gain_ = gain;
  return *this;
}

Task& Task::setWeight(double weight) {
  if (!(weight >= kMinWeight && weight <= kMaxWeight))
    throw std::invalid_argument("task '" + name_ + "': weight must be in [1e-06, 1e+06], not " +
                                std::to_string(weight));
  weight_ = weight;
  return *this;
}

Task& Task::setLevel(int level) {
  if (level < 0 || level > kMaxLevel)
    throw std::invalid_argument("task '" + name_ + "': level must be in [0, " +
                                std::to_string(kMaxLevel) + "], not " + std::to_string(level));
  level_ = level;
  return *this;
}

bool Task::framesRead(std::vector<int>& frames) const {
  (void)frames;
  return false;
}

bool Task::columnsWritten(const Model& model, std::vector<int>& columns) const {
  (void)model;
  (void)columns;
  return false;
}

bool Task::columnsOfFramesRead(const Model& model, std::vector<int>& columns) const {
  std::vector<int> frames;
  if (!framesRead(frames)) return false;
  const KinematicSubset subset(model, frames);
  for (int j : subset.joints())
    columns.push_back(model.jointDofs()[static_cast<std::size_t>(j)]);
  return true;
}

VectorTask::VectorTask(std::string name, int dim, int command_size)
    : Task(std::move(name), dim),
      reference_(Eigen::VectorXd::Zero(command_size)),
      command_(Eigen::VectorXd::Zero(command_size)),
      previous_command_(Eigen::VectorXd::Zero(command_size)),
      value_(Eigen::VectorXd::Zero(command_size)) {}

void VectorTask::setReference(double reference) {
  checkCommandSize(1, 1, "reference");
  reference_[0] = reference;
}

bool VectorTask::referenceIsValid() const {
  return detail::allFinite(reference_.data(), reference_.size());
}

void VectorTask::resetCommand() {
  previous_command_.swap(command_);
  command_ = reference_;
}

void VectorTask::throwCommandSize(Eigen::Index size, const char* what) const {
  throw std::invalid_argument("task '" + name() + "': " + what + " has " + std::to_string(size) +
                              " entries, expected " + std::to_string(reference_.size()));
}

bool AxisTask::referenceIsValid() const {
  return detail::allFinite(reference_.data(), reference_.size());
}

void AxisTask::resetCommand() {
  previous_command_ = command_;
  command_ = reference_;
}

void VectorTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  error.head(commandSize()) = command_ - value_;
  error.tail(dim() - commandSize()).setZero();
}

void AxisTask::setReferenceAxis(const Eigen::Vector3d& axis) {
  const double n = axis.norm();
  if (!axis.allFinite() || n < 1e-12)
    throw std::invalid_argument("task '" + name() +
                                "': reference axis must be finite and non-zero");
  reference_ = axis / n;
}

}  // namespace wbik
