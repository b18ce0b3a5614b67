#pragma once
// Gaze: a body axis (a camera's optical axis, a pointing finger) aimed at a target point, which
// may be fixed in the world or carried by other frames, e.g. the midpoint of both hands. The
// rotation about the axis itself stays free, as in the two-dimensional attitude (Section III.C),
// but the target direction is re-aimed from the eye at every update instead of by the caller.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/attitude_geometry.hpp"

namespace wbik {

/// A point fixed to a frame: `point` in the coordinates of the frame named `frame` ("" = world).
/// `{"l_hand"}` is the frame's origin; do not write `{"l_hand", {}}`: `{}` for an Eigen vector
/// replaces the zero default with an uninitialised vector.
struct FramePoint {
  std::string frame;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

/// How LookAtTask built its auxiliary frame at the last update().
enum class GazeAlignment {
  Regular,      ///< y = a x d / |a x d|
  Aligned,      ///< the axis points at the target (angle ~ 0): previous frame carried along
  Opposite,     ///< the target is behind (angle ~ pi): y from the fallback axis or carried along
  TargetAtEye,  ///< the target is within 1e-9 m of the eye: no direction, error zero
};

struct LookAtOptions {
  /// Within this angle (rad) of 0 or pi the cross product a x d is not used for the frame's y
  /// axis (see Attitude2DOptions::singular_angle). Must be in [0, 0.1].
  double singular_angle = 1e-9;
  /// The rotation axis used when the target is straight behind (e.g. the head's pan axis); unset
  /// or parallel to the body axis: the previous frame's y axis, carried along.
  std::optional<FrameAxis> fallback_axis;
};

/// With the eye e = T_f e_f, the body axis a = R_f a_f and the target t, the line of sight is
/// d = (t - e) / rho, rho = |t - e|. Auxiliary frame as in eq. 8 with d in place of a_cmd:
/// z = a, y = a x d / |a x d|, x = y x z. Rows: x and y of the angular velocity of a relative to
/// the line of sight, w_a - w_d with w_a = J_R qdot and w_d = d x (J_t - J_e) qdot / rho; error
/// (0, phi), phi = angle(a, d), d phi/dt = -y^T (w_a - w_d), so J qdot = k (0, phi) makes phi
/// decay as exp(-k t) whether the head, the target or both move.
///
/// The target is the mean of the `targets` points plus the reference (setReference): with no
/// target frames the reference is the target itself, a world point; with frames it is a world
/// offset from their mean (zero by default).
class LookAtTask : public Task {
 public:
  /// Unknown frame names throw ModelError; a zero axis, non-finite points or bad options throw
  /// std::invalid_argument, as does the world as the looking frame.
  LookAtTask(const Model& model, std::string_view frame, const Eigen::Vector3d& body_axis,
             const Eigen::Vector3d& eye_in_frame = Eigen::Vector3d::Zero(),
             const std::vector<FramePoint>& targets = {}, const LookAtOptions& options = {});

  /// The world target (no target frames) or the world offset from the targets' mean. A
  /// non-finite point is stored and makes the next step report InvalidReference.
  void setReference(const Eigen::Vector3d& point) { reference_ = point; }
  const Eigen::Vector3d& reference() const { return reference_; }
  const Eigen::Vector3d& command() const { return command_; }
  void setCommand(const Eigen::Vector3d& point) { command_ = point; }

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  /// (0, phi) from the last update(), (0, 0) when aligned or the target is at the eye.
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;
  bool referenceIsValid() const override { return reference_.allFinite(); }
  void resetCommand() override { command_ = reference_; }

  int frame() const { return frame_; }
  const Eigen::Vector3d& bodyAxis() const { return body_axis_; }
  const Eigen::Vector3d& eyeInFrame() const { return eye_; }
  /// World quantities of the last update(): the eye, the target, the body axis and the unit line
  /// of sight (the body axis when the target is at the eye).
  const Eigen::Vector3d& eyePosition() const { return eye_position_; }
  const Eigen::Vector3d& targetPosition() const { return target_position_; }
  const Eigen::Vector3d& currentAxis() const { return axis_; }
  const Eigen::Vector3d& lineOfSight() const { return sight_; }
  /// phi of the last update(), in [0, pi].
  double angle() const;
  GazeAlignment alignment() const { return alignment_; }
  /// Rows of the auxiliary frame (x, y, z = the body axis) of the last update().
  const Eigen::Matrix3d& auxiliaryRotation() const { return aux_; }

 private:
  struct Target {
    int frame;
    Eigen::Vector3d point;
  };

  int frame_;
  Eigen::Vector3d body_axis_, eye_;
  std::vector<Target> targets_;
  LookAtOptions options_;
  bool has_fallback_ = false;
  attitude_detail::ResolvedAxis fallback_;
  double singular_sine_ = 0.0;
  Eigen::Vector3d reference_ = Eigen::Vector3d::Zero(), command_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d eye_position_ = Eigen::Vector3d::Zero(),
                  target_position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ(), sight_ = Eigen::Vector3d::UnitZ();
  double sine_ = 0.0, cosine_ = 1.0;
  GazeAlignment alignment_ = GazeAlignment::Aligned;
  Eigen::Matrix3d aux_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd relative_jacobian_;  // J_t - J_e
  Eigen::Matrix3Xd rotation_jacobian_;  // J_R of the frame, then minus that of the line of sight
};

}  // namespace wbik
