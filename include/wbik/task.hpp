#pragma once
// What every task descriptor provides to the solver. One class per task type under wbik/tasks/.

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/all_finite.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"

namespace wbik {

/// A frame argument of a task: "" is the world, anything else a frame of the model by name
/// (unknown names throw ModelError). The world is the root link's frame, frame 0, which forward
/// kinematics keeps at the identity and which no joint moves.
inline int frameOrWorld(const Model& model, std::string_view name) {
  return name.empty() ? 0 : model.frameIndex(name);
}

class Task {
 public:
  Task(std::string name, int dim) : name_(std::move(name)), dim_(dim) {}
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const std::string& name() const { return name_; }
  /// Number of rows this task contributes to the stacked Jacobian (fixed at construction).
  int dim() const { return dim_; }
  bool active() const { return active_; }
  void setActive(bool active) { active_ = active; }

  /// After forwardKinematics: caches the task's current value and writes its Jacobian
  /// (dim x nv), in the task's velocity coordinates, into `jacobian`. No allocation.
  virtual void update(const Model& model, const Data& data,
                      Eigen::Ref<Eigen::MatrixXd> jacobian) = 0;

  /// The error to the current command from the value cached by update(), in the same
  /// coordinates as the Jacobian's rows: driving J qdot = k * error makes it decay.
  virtual void error(Eigen::Ref<Eigen::VectorXd> error) const = 0;

  /// Extra diagonal regularisation per row, added to J W^-1 J^T: 0 (the default) is a hard row,
  /// larger values soften it. Tasks that blend rows in and out (Attitude1DTask at its poles)
  /// use it; it is relative to the row's own diagonal entry of J W^-1 J^T.
  virtual void rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const { softness.setZero(); }

  /// Appends the frames whose poses update() reads (frame indices; -1 entries for the world are
  /// ignored) and returns true, so that the solver updates only those and the joints on their
  /// paths. The default, false, means "any pose in Data": full forward kinematics each step.
  virtual bool framesRead(std::vector<int>& frames) const {
    (void)frames;
    return false;
  }

  /// Appends the coordinates (Jacobian columns) that update() may make non-zero and returns true,
  /// so that the solver leaves every other column out of its products; coordinates no task
  /// writes move by the null-space term alone, as eq. 2 gives for a zero column. The default,
  /// false, means "any column". Frame-based tasks return columnsOfFramesRead().
  virtual bool columnsWritten(const Model& model, std::vector<int>& columns) const {
    (void)model;
    (void)columns;
    return false;
  }

  /// False when the user-given reference is not usable (NaN/Inf); the solver then rejects a step.
  virtual bool referenceIsValid() const = 0;

  /// Called by the solver at the start of each step, before any interval: command := reference.
  virtual void resetCommand() = 0;

 protected:
  /// For a task that depends on q only through the poses of the frames it reads: the
  /// coordinates of the joints on those frames' paths to the root (false when framesRead is).
  bool columnsOfFramesRead(const Model& model, std::vector<int>& columns) const {
    std::vector<int> frames;
    if (!framesRead(frames)) return false;
    const KinematicSubset subset(model, frames);
    for (int j : subset.joints())
      columns.push_back(model.jointDofs()[static_cast<std::size_t>(j)]);
    return true;
  }

 private:
  std::string name_;
  int dim_;
  bool active_ = true;
};

/// A task whose command is a vector `x_cmd` (positions, angles, joint values, ...): the first
/// commandSize() rows of its Jacobian are d(value)/dq, and the error there is x_cmd - x.
/// Box and scalar intervals displace `x_cmd` around `x_ref` (eq. 10).
class VectorTask : public Task {
 public:
  VectorTask(std::string name, int dim, int command_size)
      : Task(std::move(name), dim),
        reference_(Eigen::VectorXd::Zero(command_size)),
        command_(Eigen::VectorXd::Zero(command_size)),
        value_(Eigen::VectorXd::Zero(command_size)) {}

  int commandSize() const { return static_cast<int>(reference_.size()); }
  /// The user's target x_ref. Throws std::invalid_argument on a size mismatch; a non-finite value
  /// is stored and makes the next step report InvalidReference.
  void setReference(const Eigen::Ref<const Eigen::VectorXd>& reference);
  const Eigen::VectorXd& reference() const { return reference_; }
  /// x_cmd = x_ref + x_disp, what the error is measured against.
  const Eigen::VectorXd& command() const { return command_; }
  void setCommand(const Eigen::Ref<const Eigen::VectorXd>& command) { command_ = command; }
  /// The value x cached by the last update().
  const Eigen::VectorXd& value() const { return value_; }

  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool referenceIsValid() const override {
    return detail::allFinite(reference_.data(), reference_.size());
  }
  void resetCommand() override { command_ = reference_; }

 protected:
  Eigen::VectorXd reference_, command_, value_;
};

/// A task whose command is a unit axis (the 2-D attitude, eq. 8): rows are the x and y
/// rotations of its auxiliary frame. The cone interval turns `a_cmd` around `a_ref` (eq. 11-13).
class AxisTask : public Task {
 public:
  AxisTask(std::string name) : Task(std::move(name), 2) {}

  /// Throws std::invalid_argument for a zero or non-finite axis; normalises.
  void setReferenceAxis(const Eigen::Vector3d& axis);
  const Eigen::Vector3d& referenceAxis() const { return reference_; }
  const Eigen::Vector3d& commandAxis() const { return command_; }
  void setCommandAxis(const Eigen::Vector3d& axis) { command_ = axis; }
  /// The world direction of the body axis, cached by update().
  const Eigen::Vector3d& currentAxis() const { return current_; }
  /// Rows of A_aux-I (world -> auxiliary frame) from the last update(); row x and y are the
  /// directions of the task's two rows, so a task-space gradient (gx, gy) is the world
  /// rotation vector gx * row(0) + gy * row(1).
  const Eigen::Matrix3d& auxiliaryRotation() const { return aux_; }

  bool referenceIsValid() const override {
    return detail::allFinite(reference_.data(), reference_.size());
  }
  void resetCommand() override { command_ = reference_; }

 protected:
  Eigen::Vector3d reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d current_ = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d aux_ = Eigen::Matrix3d::Identity();
};

inline void VectorTask::setReference(const Eigen::Ref<const Eigen::VectorXd>& reference) {
  if (reference.size() != reference_.size())
    throw std::invalid_argument("task '" + name() + "': reference has " +
                                std::to_string(reference.size()) + " entries, expected " +
                                std::to_string(reference_.size()));
  reference_ = reference;
}

inline void VectorTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  error.head(commandSize()) = command_ - value_;
  error.tail(dim() - commandSize()).setZero();
}

inline void AxisTask::setReferenceAxis(const Eigen::Vector3d& axis) {
  const double n = axis.norm();
  if (!axis.allFinite() || n < 1e-12)
    throw std::invalid_argument("task '" + name() +
                                "': reference axis must be finite and non-zero");
  reference_ = axis / n;
}

}  // namespace wbik
