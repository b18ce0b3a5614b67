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
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;
  bool referenceIsValid() const override;
  void resetCommand() override;

  int frame() const { return frame_; }
  /// The frame the pose is expressed in, -1 for the world.
  int referenceFrame() const { return reference_frame_; }
  const Eigen::Vector3d& pointInFrame() const { return point_; }
  Axes positionAxes() const { return position_axes_; }
  Axes rotationAxes() const { return rotation_axes_; }
  int positionRows() const { return position_axes_.count(); }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in,
                              Axes position_axes, Axes rotation_axes);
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

}  // namespace wbik
