#pragma once
// What every task descriptor provides to the solver. One class per task type under wbik/tasks/.

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/compiler.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"

namespace wbik {

/// A frame argument of a task: "" is the world, anything else a frame of the model by name
/// (unknown names throw ModelError). The world is the root link's frame, frame 0, which forward
/// kinematics keeps at the identity and which no joint moves.
int frameOrWorld(const Model& model, std::string_view name);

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

  /// The fraction of this task's error removed per step, as SolverOptions::gain is for every
  /// task without one of its own: the task's rows ask for gain * error / dt. In (0, 1]; throws
  /// std::invalid_argument, naming the task, otherwise (the old gain stays). Returns the task.
  Task& setGain(double gain);
  /// Back to the solver's gain.
  void clearGain() { gain_ = 0.0; }
  /// The task's own gain, 0 when it has none (the solver's applies).
  double gain() const { return gain_; }

  /// Smallest and largest weight setWeight() accepts.
  static constexpr double kMinWeight = 1e-6;
  static constexpr double kMaxWeight = 1e6;
  /// The weight of this task's rows where the tasks cannot all be met (they conflict, or the
  /// stack is near a singularity) and the solver damps them: row r is damped by lambda^2 / w,
  /// so that the step, repeated, converges to the weighted least-squares compromise
  /// min sum_tasks w ||error||^2 instead of the unweighted one. Where the tasks can all be met
  /// (no damping), weights change nothing. 1 by default; in [kMinWeight, kMaxWeight], else
  /// std::invalid_argument naming the task (the old weight stays). Returns the task.
  Task& setWeight(double weight);
  double weight() const { return weight_; }

  /// Largest priority level setLevel() accepts.
  static constexpr int kMaxLevel = 15;
  /// The task's priority level: 0, the default, is the highest. The solver meets level k in the
  /// null space of levels 0 .. k-1 (docs/tasks.md#priority-levels): a lower level never disturbs
  /// a higher one. Tasks of one level are solved together, as every task is when all are at
  /// level 0. In [0, kMaxLevel], else std::invalid_argument naming the task (the old level
  /// stays). Returns the task.
  Task& setLevel(int level);
  int level() const { return level_; }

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
  virtual bool framesRead(std::vector<int>& frames) const;

  /// Appends the coordinates (Jacobian columns) that update() may make non-zero and returns true,
  /// so that the solver leaves every other column out of its products; coordinates no task
  /// writes move by the null-space term alone, as eq. 2 gives for a zero column. The default,
  /// false, means "any column". Frame-based tasks return columnsOfFramesRead().
  virtual bool columnsWritten(const Model& model, std::vector<int>& columns) const;

  /// False when the user-given reference is not usable (NaN/Inf); the solver then rejects a step.
  virtual bool referenceIsValid() const = 0;

  /// Called by the solver at the start of each step, before any interval: command := reference.
  /// It opens the step's transaction: a task keeps what rollback() needs to return to the state
  /// it had before this call.
  virtual void resetCommand() = 0;

  /// Called by the solver when it rejects a step after resetCommand(): puts back every state the
  /// step changed and a later step reads (the command, a held axis), as it was before
  /// resetCommand(). The caches of update() (value, current axis) stay those of the rejected
  /// step. The default does nothing: right for a task whose command is always its reference.
  /// Must not allocate or throw.
  virtual void rollback() {}

  /// Model::id() of the model the task was built for, 0 when the task does not say (tasks of
  /// your own may call setModel() in their constructor). The solver refuses a task of another
  /// model at construction.
  std::uint64_t modelId() const { return model_id_; }

 protected:
  /// Records the model the task's indices refer to.
  void setModel(const Model& model) { model_id_ = model.id(); }

  /// For a task that depends on q only through the poses of the frames it reads: the
  /// coordinates of the joints on those frames' paths to the root (false when framesRead is).
  bool columnsOfFramesRead(const Model& model, std::vector<int>& columns) const;

 private:
  std::string name_;
  int dim_;
  bool active_ = true;
  double gain_ = 0.0;
  double weight_ = 1.0;
  int level_ = 0;
  std::uint64_t model_id_ = 0;
};

/// A task whose command is a vector `x_cmd` (positions, angles, joint values, ...): the first
/// commandSize() rows of its Jacobian are d(value)/dq, and the error there is x_cmd - x.
/// Box and scalar intervals displace `x_cmd` around `x_ref` (eq. 10).
class VectorTask : public Task {
 public:
  VectorTask(std::string name, int dim, int command_size);

  int commandSize() const { return static_cast<int>(reference_.size()); }
  /// The user's target x_ref: any Eigen vector or expression of commandSize() entries
  /// (Eigen::Vector3d, VectorXd::Constant(1, x), a block, ...), copied without a temporary, so
  /// that setting it every step does not allocate. Throws std::invalid_argument on a size
  /// mismatch; a non-finite value is stored and makes the next step report InvalidReference.
  template <typename Derived>
  void setReference(const Eigen::MatrixBase<Derived>& reference) {
    checkCommandSize(reference.rows(), reference.cols(), "reference");
    reference_ = reference;
  }
  /// For a task with a 1-D command (an angle, one joint): the same without building a vector.
  void setReference(double reference);
  const Eigen::VectorXd& reference() const { return reference_; }
  /// x_cmd = x_ref + x_disp, what the error is measured against. Intervals set it each step;
  /// setCommand() takes any vector expression of commandSize() entries (size-checked as
  /// setReference, and copied without a temporary).
  const Eigen::VectorXd& command() const { return command_; }
  template <typename Derived>
  void setCommand(const Eigen::MatrixBase<Derived>& command) {
    checkCommandSize(command.rows(), command.cols(), "command");
    command_ = command;
  }
  /// The value x cached by the last update().
  const Eigen::VectorXd& value() const { return value_; }

  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool referenceIsValid() const override;
  /// Keeps the command it replaces for rollback(); a swap of two pointers, no copy.
  void resetCommand() override;
  void rollback() override { command_.swap(previous_command_); }

 protected:
  // Inline, so that the templates above that call it let the compiler see the size check.
  void checkCommandSize(Eigen::Index rows, Eigen::Index cols, const char* what) const {
    if (cols != 1 || rows != reference_.size()) throwCommandSize(rows * cols, what);
  }

  Eigen::VectorXd reference_, command_, previous_command_, value_;

 private:
  friend class VectorInterval;  // writes the displaced command of a bound task in place

  [[noreturn]] WBIK_NOINLINE void throwCommandSize(Eigen::Index size, const char* what) const;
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

  bool referenceIsValid() const override;
  void resetCommand() override;
  void rollback() override { command_ = previous_command_; }

 protected:
  Eigen::Vector3d reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d previous_command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d current_ = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d aux_ = Eigen::Matrix3d::Identity();
};

}  // namespace wbik
