#include "wbik/tasks/orientation_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"

namespace wbik {

bool OrientationTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_, reference_frame_});
  return true;
}

bool OrientationTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

void OrientationTask::resetCommand() {
  previous_command_ = command_;
  command_ = reference_;
}

std::string OrientationTask::makeName(std::string_view frame, std::string_view expressed_in) {
  std::string name = "orientation(" + std::string(frame.empty() ? "world" : frame);
  if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
  return name + ")";
}

OrientationTask::OrientationTask(const Model& model, std::string_view frame,
                                 std::string_view expressed_in)
    : Task(makeName(frame, expressed_in), 3),
      frame_(frameOrWorld(model, frame)),
      reference_frame_(expressed_in.empty() ? -1 : model.frameIndex(expressed_in)),
      rotation_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      reference_rotation_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())) {
  setModel(model);
  if (reference_frame_ == frame_ || (frame.empty() && expressed_in.empty()))
    throw std::invalid_argument("task '" + name() +
                                "': a frame's orientation in itself is constant");
}

void OrientationTask::setReference(const Eigen::Matrix3d& rotation) {
  if (rotation.allFinite()) {
    if (!rotation.isUnitary(1e-6) || rotation.determinant() < 0.0)
      throw std::invalid_argument("task '" + name() + "': the reference is not a rotation matrix");
    // Re-orthonormalise so that the log map sees an exact rotation.
    reference_ = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
  } else {
    reference_ = rotation;
  }
}

void OrientationTask::setReference(const Eigen::Quaterniond& rotation) {
  if (!rotation.coeffs().allFinite()) {
    reference_.setConstant(std::nan(""));
    return;
  }
  if (rotation.norm() < 1e-12)
    throw std::invalid_argument("task '" + name() + "': the reference quaternion is zero");
  reference_ = rotation.normalized().toRotationMatrix();
}

void OrientationTask::update(const Model& model, const Data& data,
                             Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Matrix3d R_f = data.frame_pose[static_cast<std::size_t>(frame_)].linear();
  rotationJacobian(model, data, frame_, rotation_jacobian_);
  if (reference_frame_ < 0) {
    value_ = R_f;
    jacobian = rotation_jacobian_;
    return;
  }
  const Eigen::Matrix3d R_r = data.frame_pose[static_cast<std::size_t>(reference_frame_)].linear();
  value_.noalias() = R_r.transpose() * R_f;
  // d/dt (R_r^T R_f) = [R_r^T (w_f - w_r)]x (R_r^T R_f): the relative angular velocity in r.
  rotationJacobian(model, data, reference_frame_, reference_rotation_jacobian_);
  rotation_jacobian_ -= reference_rotation_jacobian_;
  jacobian.noalias() = R_r.transpose() * rotation_jacobian_;
}

void OrientationTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  // The quaternion route of AngleAxis stays accurate near 0 and pi, where acos of the trace fails.
  const Eigen::AngleAxisd e(Eigen::Matrix3d(command_ * value_.transpose()));
  error = e.angle() * e.axis();
}

}  // namespace wbik
