#include "wbik/intervals/cone_interval.hpp"

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/detail/sincos.hpp"
#include "wbik/intervals/displacement_interval.hpp"
#include "wbik/intervals/unit_sphere.hpp"
#include "wbik/task.hpp"

namespace wbik {

ConeInterval::ConeInterval(double max_angle, double rate, double dt)
    : DisplacementInterval("ConeInterval", rate, dt) {
  setMaxAngle(max_angle);
}

void ConeInterval::bind(Task& task) {
  auto* axis_task = dynamic_cast<AxisTask*>(&task);
  if (axis_task == nullptr)
    throw std::invalid_argument("ConeInterval needs an axis task (AxisTask); '" + task.name() +
                                "' has a vector command (use BoxInterval or ScalarInterval)");
  task_ = axis_task;
  reference_ = command_ = axis_task->referenceAxis();
}

void ConeInterval::apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) {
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

void ConeInterval::rollback() {
  reference_ = previous_reference_;
  command_ = previous_command_;
}

void ConeInterval::reset() {
  if (task_ == nullptr) return;
  reference_ = command_ = task_->referenceAxis();
  task_->setCommandAxis(command_);
}

void ConeInterval::setMaxAngle(double max_angle) {
  if (!(max_angle >= 0.0 && max_angle <= unit_sphere::kPi))
    throw std::invalid_argument("ConeInterval: max angle must be in [0, pi], got " +
                                std::to_string(max_angle));
  max_angle_ = max_angle;
  setWidth(max_angle > 0.0 ? 2.0 * max_angle : std::numeric_limits<double>::infinity());
  detail::sinCosScalar(max_angle, sin_max_angle_, cos_max_angle_);
  if (task_ != nullptr) clip(command_, Eigen::Vector3d::Zero());
}

void ConeInterval::followReference() {
  const Eigen::Vector3d& reference = task_->referenceAxis();
  if (reference == reference_ || !reference.allFinite()) return;
  command_ = command_ == reference_
                 ? reference
                 : unit_sphere::rotateMinimally(reference_, reference, command_).normalized();
  reference_ = reference;
}

void ConeInterval::slowDown(Eigen::Vector3d& step) {
  if (max_angle_ >= unit_sphere::kPi || step.dot(reference_) >= 0.0) return;
  const double remaining = max_angle_ - angleToReference();
  step *= slowDownFactor(remaining, slowDownBand() * max_angle_);
}

void ConeInterval::clip(const Eigen::Vector3d& previous, const Eigen::Vector3d& motion) {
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

double ConeInterval::angleToReference() {
  if (command_ != angle_command_ || reference_ != angle_reference_) {
    angle_ = unit_sphere::angleBetween(reference_, command_);
    angle_command_ = command_;
    angle_reference_ = reference_;
  }
  return angle_;
}

}  // namespace wbik
