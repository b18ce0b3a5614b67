#include "wbik/tasks/pose_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

bool PoseTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_, reference_frame_});
  return true;
}

bool PoseTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

bool PoseTask::referenceIsValid() const {
  return VectorTask::referenceIsValid() && rotation_reference_.allFinite();
}

void PoseTask::resetCommand() {
  VectorTask::resetCommand();
  rotation_command_ = rotation_reference_;
}

std::string PoseTask::makeName(std::string_view frame, std::string_view expressed_in,
                               Axes position_axes, Axes rotation_axes) {
  std::string name = "pose(" + std::string(frame.empty() ? "world" : frame);
  if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
  if (position_axes != Axes::all() || rotation_axes != Axes::all())
    name += ", position " + position_axes.toString() + ", rotation " + rotation_axes.toString();
  return name + ")";
}

PoseTask::PoseTask(const Model& model, std::string_view frame,
                   const Eigen::Vector3d& point_in_frame, std::string_view expressed_in,
                   Axes position_axes, Axes rotation_axes)
    : VectorTask(makeName(frame, expressed_in, position_axes, rotation_axes),
                 position_axes.count() + rotation_axes.count(), position_axes.count()),
      frame_(frameOrWorld(model, frame)),
      reference_frame_(expressed_in.empty() ? -1 : model.frameIndex(expressed_in)),
      point_(point_in_frame),
      position_axes_(position_axes),
      rotation_axes_(rotation_axes),
      position_rows_(position_axes.indices()),
      rotation_rows_(rotation_axes.indices()),
      point_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      rotation_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      reference_rotation_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())) {
  setModel(model);
  if (!point_in_frame.allFinite())
    throw std::invalid_argument("task '" + name() + "': the point must be finite");
  if (reference_frame_ == frame_ || (frame.empty() && expressed_in.empty()))
    throw std::invalid_argument("task '" + name() + "': a pose expressed in its own frame is " +
                                "constant");
}

void PoseTask::storeRotationReference(const Eigen::Matrix3d& rotation) {
  if (rotation.allFinite()) {
    if (!rotation.isUnitary(1e-6) || rotation.determinant() < 0.0)
      throw std::invalid_argument("task '" + name() + "': the reference is not a rotation matrix");
    // Re-orthonormalised so that the log map sees an exact rotation.
    rotation_reference_ = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
  } else {
    rotation_reference_ = rotation;
  }
}

void PoseTask::setRotationReference(const Eigen::Matrix3d& rotation) {
  storeRotationReference(rotation);
}

void PoseTask::setRotationReference(const Eigen::Quaterniond& rotation) {
  if (!rotation.coeffs().allFinite()) {
    rotation_reference_.setConstant(std::nan(""));
    return;
  }
  if (rotation.norm() < 1e-12)
    throw std::invalid_argument("task '" + name() + "': the reference quaternion is zero");
  rotation_reference_ = rotation.normalized().toRotationMatrix();
}

void PoseTask::setReference(const Eigen::Isometry3d& pose) {
  storeRotationReference(pose.linear());
  const Eigen::Vector3d p = pose * point_;
  for (int k = 0; k < positionRows(); ++k)
    reference_[k] = p[position_rows_[static_cast<std::size_t>(k)]];
}

void PoseTask::update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Isometry3d& T_f = data.frame_pose[static_cast<std::size_t>(frame_)];
  const Eigen::Vector3d p = T_f * point_;
  pointJacobian(model, data, frame_, point_, point_jacobian_);
  rotationJacobian(model, data, frame_, rotation_jacobian_);
  position_ = p;
  rotation_ = T_f.linear();
  if (reference_frame_ >= 0) {
    const Eigen::Isometry3d& T_r = data.frame_pose[static_cast<std::size_t>(reference_frame_)];
    position_.noalias() = T_r.linear().transpose() * (p - T_r.translation());
    rotation_.noalias() = T_r.linear().transpose() * T_f.linear();
    // As in PositionTask: minus the Jacobian of p taken as a point fixed to r, in r's axes.
    addPointJacobian(model, data, reference_frame_, position_, -1.0, point_jacobian_);
    expressInFrame(T_r.linear(), point_jacobian_);
    // d/dt (R_r^T R_f) = (R_r^T R_f) [R_f^T (w_f - w_r)]x: the relative angular velocity in f.
    rotationJacobian(model, data, reference_frame_, reference_rotation_jacobian_);
    rotation_jacobian_ -= reference_rotation_jacobian_;
  }
  expressInFrame(T_f.linear(), rotation_jacobian_);
  const int n = positionRows();
  for (int k = 0; k < n; ++k) {
    const int axis = position_rows_[static_cast<std::size_t>(k)];
    value_[k] = position_[axis];
    jacobian.row(k) = point_jacobian_.row(axis);
  }
  for (int k = 0; k < rotation_axes_.count(); ++k)
    jacobian.row(n + k) = rotation_jacobian_.row(rotation_rows_[static_cast<std::size_t>(k)]);
}

void PoseTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  const int n = positionRows();
  error.head(n) = command_ - value_;
  // The quaternion route of AngleAxis stays accurate near 0 and pi, where acos of the trace fails.
  const Eigen::AngleAxisd e(Eigen::Matrix3d(rotation_.transpose() * rotation_command_));
  const Eigen::Vector3d rotation_error = e.angle() * e.axis();
  for (int k = 0; k < rotation_axes_.count(); ++k)
    error[n + k] = rotation_error[rotation_rows_[static_cast<std::size_t>(k)]];
}

}  // namespace wbik
