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
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool referenceIsValid() const override { return reference_.allFinite(); }
  void resetCommand() override;
  void rollback() override { command_ = previous_command_; }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in);

  int frame_;
  int reference_frame_;
  Eigen::Matrix3d reference_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d command_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d previous_command_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d value_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd rotation_jacobian_, reference_rotation_jacobian_;
};

}  // namespace wbik
