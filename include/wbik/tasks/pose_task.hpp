#pragma once
// A 6-D pose target in one task: the position of a point fixed to a frame and the frame's
// orientation, each on a chosen subset of axes (a gripper pointing down but free about its own
// axis drops one rotation row), in the world or relative to another frame of the model.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

/// Rows, position first: x = R_r^T (p - p_r) on `position_axes` of r (r = world: x = p), as
/// PositionTask; then the rotation R = R_r^T R_f on `rotation_axes` of f's own frame, the rows
/// of the body angular velocity R_f^T (J_Rf - J_Rr), with the error e = log(R^T R_cmd), the
/// rotation vector in f's axes with R exp([e]x) = R_cmd. Dropping rotation axis k leaves the
/// rotation about f's own axis k free: at e_i = 0 for the kept axes, R_cmd = R exp(t [e_k]x).
///
/// The position part is the VectorTask command (size position_axes.count()), so box and
/// ellipsoid intervals displace it; the rotation command has its own setters.
class PoseTask : public VectorTask {
 public:
  /// `frame`: the frame whose pose is controlled ("" = the world, useful only with a reference
  /// frame); `point_in_frame`: the controlled point in that frame's coordinates (e.g. a tool
  /// centre point); `expressed_in`: the frame the pose is measured in ("" = world). Unknown names
  /// throw ModelError; a frame expressed in itself, the world in the world (constant poses) or a
  /// non-finite point throw std::invalid_argument. The rotation reference starts as the identity,
  /// the position reference at zero.
  PoseTask(const Model& model, std::string_view frame,
           const Eigen::Vector3d& point_in_frame = Eigen::Vector3d::Zero(),
           std::string_view expressed_in = "", Axes position_axes = Axes(),
           Axes rotation_axes = Axes());

  using VectorTask::setReference;
  /// Both parts from a pose of f (with its point) in r's coordinates: the position reference is
  /// pose * point_in_frame on the selected axes, the rotation reference pose.linear(). Throws
  /// std::invalid_argument if a finite rotation block is not a rotation (orthonormal within
  /// 1e-6, determinant +1); a non-finite pose is stored and makes referenceIsValid() false.
  void setReference(const Eigen::Isometry3d& pose);
  /// The rotation reference only (checked as above).
  void setRotationReference(const Eigen::Matrix3d& rotation);
  /// Normalised; throws std::invalid_argument for a zero quaternion.
  void setRotationReference(const Eigen::Quaterniond& rotation);
  const Eigen::Matrix3d& rotationReference() const { return rotation_reference_; }
  const Eigen::Matrix3d& rotationCommand() const { return rotation_command_; }
  void setRotationCommand(const Eigen::Matrix3d& rotation) { rotation_command_ = rotation; }
  /// R = R_r^T R_f cached by the last update(); value() holds the selected position axes.
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  /// The point's position in r's coordinates, all three axes, cached by the last update().
  const Eigen::Vector3d& position() const { return position_; }

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), {frame_, reference_frame_});
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }
  bool referenceIsValid() const override {
    return VectorTask::referenceIsValid() && rotation_reference_.allFinite();
  }
  void resetCommand() override {
    VectorTask::resetCommand();
    rotation_command_ = rotation_reference_;
  }

  int frame() const { return frame_; }
  /// The frame the pose is expressed in, -1 for the world.
  int referenceFrame() const { return reference_frame_; }
  const Eigen::Vector3d& pointInFrame() const { return point_; }
  Axes positionAxes() const { return position_axes_; }
  Axes rotationAxes() const { return rotation_axes_; }
  int positionRows() const { return position_axes_.count(); }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in,
                              Axes position_axes, Axes rotation_axes) {
    std::string name = "pose(" + std::string(frame.empty() ? "world" : frame);
    if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
    if (position_axes != Axes::all() || rotation_axes != Axes::all())
      name += ", position " + position_axes.toString() + ", rotation " + rotation_axes.toString();
    return name + ")";
  }
  void storeRotationReference(const Eigen::Matrix3d& rotation);

  int frame_;
  int reference_frame_;
  Eigen::Vector3d point_;
  Axes position_axes_, rotation_axes_;
  std::array<int, 3> position_rows_, rotation_rows_;
  Eigen::Matrix3d rotation_reference_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d rotation_command_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3Xd point_jacobian_;     // velocity of the point (world, then r's axes)
  Eigen::Matrix3Xd rotation_jacobian_;  // angular velocity of f relative to r (world, then f's)
  Eigen::Matrix3Xd reference_rotation_jacobian_;
};

inline PoseTask::PoseTask(const Model& model, std::string_view frame,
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

inline void PoseTask::storeRotationReference(const Eigen::Matrix3d& rotation) {
  if (rotation.allFinite()) {
    if (!rotation.isUnitary(1e-6) || rotation.determinant() < 0.0)
      throw std::invalid_argument("task '" + name() + "': the reference is not a rotation matrix");
    // Re-orthonormalised so that the log map sees an exact rotation.
    rotation_reference_ = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
  } else {
    rotation_reference_ = rotation;
  }
}

inline void PoseTask::setRotationReference(const Eigen::Matrix3d& rotation) {
  storeRotationReference(rotation);
}

inline void PoseTask::setRotationReference(const Eigen::Quaterniond& rotation) {
  if (!rotation.coeffs().allFinite()) {
    rotation_reference_.setConstant(std::nan(""));
    return;
  }
  if (rotation.norm() < 1e-12)
    throw std::invalid_argument("task '" + name() + "': the reference quaternion is zero");
  rotation_reference_ = rotation.normalized().toRotationMatrix();
}

inline void PoseTask::setReference(const Eigen::Isometry3d& pose) {
  storeRotationReference(pose.linear());
  const Eigen::Vector3d p = pose * point_;
  for (int k = 0; k < positionRows(); ++k)
    reference_[k] = p[position_rows_[static_cast<std::size_t>(k)]];
}

inline void PoseTask::update(const Model& model, const Data& data,
                             Eigen::Ref<Eigen::MatrixXd> jacobian) {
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

inline void PoseTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  const int n = positionRows();
  error.head(n) = command_ - value_;
  // The quaternion route of AngleAxis stays accurate near 0 and pi, where acos of the trace fails.
  const Eigen::AngleAxisd e(Eigen::Matrix3d(rotation_.transpose() * rotation_command_));
  const Eigen::Vector3d rotation_error = e.angle() * e.axis();
  for (int k = 0; k < rotation_axes_.count(); ++k)
    error[n + k] = rotation_error[rotation_rows_[static_cast<std::size_t>(k)]];
}

}  // namespace wbik
