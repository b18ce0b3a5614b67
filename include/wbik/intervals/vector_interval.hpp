#pragma once
// The displacement loop of eq. 10 for tasks with a vector command (VectorTask): the interval owns
// x_disp, relative to the reference, so a moving reference drags the interval along. Each step
// x_disp += -alpha * dH/dx^T (alpha = rate * dt, the step capped at maxSpeed() * dt), then x_disp
// is clipped to the interval's shape (a derived class) and the task's command is set to x_ref +
// x_disp.

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/displacement_interval.hpp"
#include "wbik/task.hpp"

namespace wbik {

class VectorInterval : public DisplacementInterval {
 public:
  /// Throws std::invalid_argument unless `task` is a VectorTask whose command has as many
  /// entries as the interval has axes. Starts with a zero displacement.
  void bind(Task& task) override;

  /// One step of eq. 10 on the first commandSize() entries of `task_gradient`. A non-finite
  /// gradient, or one with fewer entries than the command, moves nothing. Does nothing before
  /// bind(). No allocation, no throw.
  void apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) override;

  void rollback() override;

  /// Zero displacement; the task's command is its reference again.
  void reset() override;

  /// x_disp = x_cmd - x_ref after the last apply(), in the task's coordinates (empty before bind).
  const Eigen::VectorXd& displacement() const { return displacement_; }

 protected:
  VectorInterval(const char* kind, double rate, double dt) : DisplacementInterval(kind, rate, dt) {}

  /// Number of axes of the interval's shape; a bound task must command that many values.
  virtual int shapeSize() const = 0;
  /// Shrinks the parts of `step` that move `displacement` toward the boundary inside the
  /// slow-down band (only called when the band is on). Must keep each entry's sign.
  virtual void slowDown(const Eigen::VectorXd& displacement,
                        Eigen::Ref<Eigen::VectorXd> step) const = 0;
  /// Moves `displacement` into the interval; leaves it unchanged when already inside.
  virtual void clip(Eigen::Ref<Eigen::VectorXd> displacement) const = 0;

  bool isBound() const { return task_ != nullptr; }
  /// For setters that change the shape: the displacement is inside the new shape at once.
  void clipDisplacement();

 private:
  // Straight into the bound task's command, which has the displacement's size by bind().
  void writeCommand();

  VectorTask* task_ = nullptr;
  Eigen::VectorXd displacement_, previous_displacement_, step_;
};

}  // namespace wbik
