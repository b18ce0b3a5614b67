#pragma once
// The full 3-D orientation of a frame, for when no symmetry can be exploited (Section III notes
// that lower-dimensional attitudes leave more freedom to the null space; this one leaves none).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"

namespace wbik {

/// R = R_r^T R_f (r = world: R = R_f). Rows: the angular velocity of f relative to r in r's
/// coordinates, J = R_r^T (J_Rf - J_Rr). error() = log(R_cmd R^T), the rotation vector e with
/// exp([e]x) R = R_cmd, in the same coordinates: driving J qdot = k e makes R converge to R_cmd.
class OrientationTask : public Task {
 public:
  /// `frame` "" is the world (its orientation seen from a moving `expressed_in`). Unknown names
  /// throw ModelError; a frame expressed in itself or the world in the world throws
  /// std::invalid_argument.
  /// The reference starts as the identity.
  OrientationTask(const Model& model, std::string_view frame, std::string_view expressed_in = "");

  /// The target rotation. Throws std::invalid_argument if a finite matrix is not a rotation
  /// (orthonormal within 1e-6, determinant +1); a non-finite one is stored and makes
  /// referenceIsValid() false, like VectorTask::setReference.
  void setReference(const Eigen::Matrix3d& rotation);
  /// Normalised; throws std::invalid_argument for a zero quaternion.
  void setReference(const Eigen::Quaterniond& rotation);
  const Eigen::Matrix3d& reference() const { return reference_; }
  const Eigen::Matrix3d& command() const { return command_; }
  void setCommand(const Eigen::Matrix3d& rotation) { command_ = rotation; }
  /// The rotation R cached by the last update().
  const Eigen::Matrix3d& value() const { return value_; }

  int frame() const { return frame_; }
  /// The frame R is expressed in, -1 for the world.
  int referenceFrame() const { return reference_frame_; }

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), {frame_, reference_frame_});
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool referenceIsValid() const override { return reference_.allFinite(); }
  void resetCommand() override {
    previous_command_ = command_;
    command_ = reference_;
  }
  void rollback() override { command_ = previous_command_; }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in) {
    std::string name = "orientation(" + std::string(frame.empty() ? "world" : frame);
    if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
    return name + ")";
  }

  int frame_;
  int reference_frame_;
  Eigen::Matrix3d reference_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d command_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d previous_command_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d value_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd rotation_jacobian_, reference_rotation_jacobian_;
};

inline OrientationTask::OrientationTask(const Model& model, std::string_view frame,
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

inline void OrientationTask::setReference(const Eigen::Matrix3d& rotation) {
  if (rotation.allFinite()) {
    if (!rotation.isUnitary(1e-6) || rotation.determinant() < 0.0)
      throw std::invalid_argument("task '" + name() + "': the reference is not a rotation matrix");
    // Re-orthonormalise so that the log map sees an exact rotation.
    reference_ = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
  } else {
    reference_ = rotation;
  }
}

inline void OrientationTask::setReference(const Eigen::Quaterniond& rotation) {
  if (!rotation.coeffs().allFinite()) {
    reference_.setConstant(std::nan(""));
    return;
  }
  if (rotation.norm() < 1e-12)
    throw std::invalid_argument("task '" + name() + "': the reference quaternion is zero");
  reference_ = rotation.normalized().toRotationMatrix();
}

inline void OrientationTask::update(const Model& model, const Data& data,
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

inline void OrientationTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  // The quaternion route of AngleAxis stays accurate near 0 and pi, where acos of the trace fails.
  const Eigen::AngleAxisd e(Eigen::Matrix3d(command_ * value_.transpose()));
  error = e.angle() * e.axis();
}

}  // namespace wbik
