#pragma once
// The displacement cone of Fig. 6 for the 2-D attitude task (eq. 8): the commanded axis a_cmd
// may move on the unit sphere within the angle phi_max of the reference axis a_ref. The cost
// gradient about the auxiliary x and y axes turns a_cmd (eq. 11); an axis that leaves the cone
// is put back on its rim (eq. 12-13). Both updates are exact rotations, so a_cmd stays unit.

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/displacement_interval.hpp"
#include "wbik/intervals/unit_sphere.hpp"
#include "wbik/task.hpp"

namespace wbik {

class ConeInterval : public DisplacementInterval {
 public:
  /// Half-angle `max_angle` in [0, pi] (0: exact tracking, pi: the whole sphere); alpha of
  /// eq. 11 = rate * dt (`rate` per second, `dt` the control period in s).
  ConeInterval(double max_angle, double rate, double dt)
      : DisplacementInterval("ConeInterval", rate, dt) {
    setMaxAngle(max_angle);
  }

  /// Throws std::invalid_argument unless `task` is an AxisTask. Starts at a_cmd = a_ref.
  void bind(Task& task) override {
    auto* axis_task = dynamic_cast<AxisTask*>(&task);
    if (axis_task == nullptr)
      throw std::invalid_argument("ConeInterval needs an axis task (AxisTask); '" + task.name() +
                                  "' has a vector command (use BoxInterval or ScalarInterval)");
    task_ = axis_task;
    reference_ = command_ = axis_task->referenceAxis();
  }

  /// One step of eq. 11-13 with `task_gradient` = (dH/dw_x, dH/dw_y). Follows a moved reference
  /// first. A non-finite gradient, or one with fewer than two entries, moves nothing. Does
  /// nothing before bind(). No allocation.
  void apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) override {
    if (task_ == nullptr) return;
    previous_reference_ = reference_;
    previous_command_ = command_;
    followReference();
    if (max_angle_ == 0.0) {
      command_ = reference_;
    } else if (task_gradient.size() >= 2) {
      // Eq. 11: (dH/dw_x, dH/dw_y, 0) lives in the auxiliary frame; its rows x, y are the world
      // directions of the task's rows.
      const Eigen::Matrix3d& aux = task_->auxiliaryRotation();
      const Eigen::Vector3d rotation = -stepWidth() * (task_gradient[0] * aux.row(0).transpose() +
                                                       task_gradient[1] * aux.row(1).transpose());
      Eigen::Vector3d step = rotation.cross(command_);  // eq. 11, tangent to the sphere at a_cmd
      if (!step.allFinite()) step.setZero();
      if (slowDownBand() > 0.0) slowDown(step);
      capStep(step);  // radians: |step| is the angle of the great-circle motion
      const Eigen::Vector3d previous = command_;
      command_ = unit_sphere::greatCircleStep(command_, step);
      clip(previous, step);
    }
    task_->setCommandAxis(command_);
  }

  /// The angle cache needs no undoing: it is keyed by the axes it was measured for.
  void rollback() override {
    reference_ = previous_reference_;
    command_ = previous_command_;
  }

  /// a_cmd = a_ref again; the task's command is its reference.
  void reset() override {
    if (task_ == nullptr) return;
    reference_ = command_ = task_->referenceAxis();
    task_->setCommandAxis(command_);
  }

  double maxAngle() const { return max_angle_; }
  /// Throws std::invalid_argument, keeping the previous cone, unless `max_angle` is in [0, pi].
  /// A narrower cone puts the command axis on its rim at once.
  void setMaxAngle(double max_angle) {
    if (!(max_angle >= 0.0 && max_angle <= unit_sphere::kPi))
      throw std::invalid_argument("ConeInterval: max angle must be in [0, pi], got " +
                                  std::to_string(max_angle));
    max_angle_ = max_angle;
    setWidth(max_angle > 0.0 ? 2.0 * max_angle : std::numeric_limits<double>::infinity());
    detail::sinCosScalar(max_angle, sin_max_angle_, cos_max_angle_);
    if (task_ != nullptr) clip(command_, Eigen::Vector3d::Zero());
  }

  /// a_cmd after the last apply(): the axis the task is driven toward.
  const Eigen::Vector3d& commandAxis() const { return command_; }
  /// The reference axis the command was last related to.
  const Eigen::Vector3d& referenceAxis() const { return reference_; }
  /// Angle between a_cmd and a_ref, in [0, maxAngle()].
  double displacementAngle() const { return unit_sphere::angleBetween(reference_, command_); }

 private:
  /// A moved reference takes the command along by the smallest rotation between the two
  /// references; an undisplaced command stays exactly on the reference.
  void followReference() {
    const Eigen::Vector3d& reference = task_->referenceAxis();
    if (reference == reference_ || !reference.allFinite()) return;
    command_ = command_ == reference_
                   ? reference
                   : unit_sphere::rotateMinimally(reference_, reference, command_).normalized();
    reference_ = reference;
  }

  /// Slows steps that open the angle to a_ref (step . a_ref < 0) inside the band at the rim.
  void slowDown(Eigen::Vector3d& step) {
    if (max_angle_ >= unit_sphere::kPi || step.dot(reference_) >= 0.0) return;
    const double remaining = max_angle_ - angleToReference();
    step *= slowDownFactor(remaining, slowDownBand() * max_angle_);
  }

  /// Eq. 12-13, exact: an axis outside the cone becomes a_ref rotated by exactly phi_max about
  /// a_rot = a_ref x a_cmd, the point of the rim closest to it. When a_cmd is (nearly) opposite
  /// to a_ref, a_rot has no direction; the side of the previous axis, then that of the motion,
  /// then any side is taken.
  void clip(const Eigen::Vector3d& previous, const Eigen::Vector3d& motion) {
    if (max_angle_ >= unit_sphere::kPi) return;
    // Inside when cos(angle) >= cos(phi_max), cos falling on [0, pi]: no atan2. The cosine's
    // rounding (1e-16) moves the rim by 1e-16 / sin(phi_max), far below any cone in use.
    if (max_angle_ > 0.0 && command_.dot(reference_) >= cos_max_angle_) return;
    if (max_angle_ == 0.0) {
      command_ = reference_;
      return;
    }
    constexpr double kDegenerate = 1e-9;
    Eigen::Vector3d rotation_axis = reference_.cross(command_);  // eq. 12
    const double length = rotation_axis.norm();
    if (!(length > kDegenerate || (length > 0.0 && command_.dot(reference_) > 0.0))) {
      rotation_axis = reference_.cross(previous);
      if (!(rotation_axis.norm() > kDegenerate)) {
        rotation_axis = reference_.cross(motion);
        if (!(rotation_axis.norm() > kDegenerate * motion.norm() && motion.norm() > 0.0))
          rotation_axis = unit_sphere::anyPerpendicular(reference_);
      }
    }
    // Rounding leaves a_rot slightly off perpendicular to a_ref, which would shorten the angle.
    rotation_axis -= rotation_axis.dot(reference_) * reference_;
    command_ = unit_sphere::renormalized(unit_sphere::rotateAbout(
        rotation_axis.normalized(), sin_max_angle_, cos_max_angle_, reference_));
    // On the rim by construction: the next slow-down reads its angle without another atan2.
    angle_ = max_angle_;
    angle_command_ = command_;
    angle_reference_ = reference_;
  }

  /// The angle between a_ref and a_cmd, measured once per pair of axes: the clip of one step and
  /// the slow-down of the next ask for the same one.
  double angleToReference() {
    if (command_ != angle_command_ || reference_ != angle_reference_) {
      angle_ = unit_sphere::angleBetween(reference_, command_);
      angle_command_ = command_;
      angle_reference_ = reference_;
    }
    return angle_;
  }

  AxisTask* task_ = nullptr;
  double max_angle_ = 0.0, sin_max_angle_ = 0.0, cos_max_angle_ = 1.0;
  double angle_ = 0.0;
  Eigen::Vector3d angle_command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d angle_reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d previous_reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d previous_command_ = Eigen::Vector3d::UnitZ();
};

}  // namespace wbik
