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

#include "wbik/detail/atan2.hpp"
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
  bool framesRead(std::vector<int>& frames) const override {
    frames.push_back(frame_);
    for (const Target& t : targets_)
      frames.push_back(t.frame);
    if (has_fallback_) frames.push_back(fallback_.frame);
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }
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
  double angle() const { return detail::atan2(sine_, cosine_); }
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

inline LookAtTask::LookAtTask(const Model& model, std::string_view frame,
                              const Eigen::Vector3d& body_axis, const Eigen::Vector3d& eye_in_frame,
                              const std::vector<FramePoint>& targets, const LookAtOptions& options)
    : Task("look_at(" + std::string(frame) + ")", 2),
      frame_(frameOrWorld(model, frame)),
      body_axis_(attitude_detail::unitOrThrow(body_axis, "task '" + name() + "': the body axis")),
      eye_(eye_in_frame),
      options_(options),
      relative_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())),
      rotation_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())) {
  if (frame.empty())
    throw std::invalid_argument("task '" + name() + "': the world's axes do not move; name the " +
                                "frame that looks");
  setModel(model);
  if (!eye_in_frame.allFinite())
    throw std::invalid_argument("task '" + name() + "': the eye point must be finite");
  if (!(options.singular_angle >= 0.0 && options.singular_angle <= 0.1))
    throw std::invalid_argument("task '" + name() + "': singular_angle must be in [0, 0.1] rad");
  singular_sine_ = std::sin(options.singular_angle);
  for (const FramePoint& t : targets) {
    if (!t.point.allFinite())
      throw std::invalid_argument("task '" + name() + "': target points must be finite");
    targets_.push_back(Target{frameOrWorld(model, t.frame), t.point});
  }
  if (options.fallback_axis) {
    fallback_ = attitude_detail::resolve(model, *options.fallback_axis,
                                         "task '" + name() + "': the fallback axis");
    has_fallback_ = true;
  }
}

inline void LookAtTask::update(const Model& model, const Data& data,
                               Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Vector3d previous_y = aux_.row(1).transpose();
  const Eigen::Vector3d previous_z = aux_.row(2).transpose();
  const Eigen::Isometry3d& T_f = data.frame_pose[static_cast<std::size_t>(frame_)];
  eye_position_.noalias() = T_f * eye_;
  axis_.noalias() = T_f.linear() * body_axis_;

  // The target and J_t - J_e, the velocity of the target relative to the eye.
  relative_jacobian_.setZero();
  target_position_ = command_;
  if (!targets_.empty()) {
    const double weight = 1.0 / static_cast<double>(targets_.size());
    for (const Target& t : targets_) {
      target_position_ += weight * framePoint(data, t.frame, t.point);
      addPointJacobian(model, data, t.frame, t.point, weight, relative_jacobian_);
    }
  }
  addPointJacobian(model, data, frame_, eye_, -1.0, relative_jacobian_);
  rotationJacobian(model, data, frame_, rotation_jacobian_);

  const Eigen::Vector3d offset = target_position_ - eye_position_;
  const double distance = offset.norm();
  const Eigen::Vector3d& a = axis_;
  if (distance == std::numeric_limits<double>::infinity()) {
    // An overflow (target and eye ~1e154 m apart, or an eye gone to infinity) gives no line of
    // sight: a NaN angle makes the solver reject the step, and zero rows keep the columns the
    // task does not declare clean. A NaN distance (a NaN target) is the target-at-eye case.
    alignment_ = GazeAlignment::Regular;
    sine_ = cosine_ = std::numeric_limits<double>::quiet_NaN();
    jacobian.topRows<2>().setZero();
    return;
  }
  Eigen::Vector3d y;
  if (!(distance > 1e-9)) {
    // Also reached for a NaN target, which the solver refuses: every output stays finite.
    alignment_ = GazeAlignment::TargetAtEye;
    sight_ = a;
    sine_ = 0.0;
    cosine_ = 1.0;
    y = attitude_detail::continuedPerpendicular(previous_y, previous_z, a);
  } else {
    sight_ = offset / distance;
    const Eigen::Vector3d cross = a.cross(sight_);
    sine_ = cross.norm();
    cosine_ = a.dot(sight_);
    if (sine_ > singular_sine_) {
      alignment_ = GazeAlignment::Regular;
      y = cross / sine_;
    } else if (cosine_ > 0.0) {
      alignment_ = GazeAlignment::Aligned;
      y = attitude_detail::continuedPerpendicular(previous_y, previous_z, a);
    } else {
      alignment_ = GazeAlignment::Opposite;
      if (!has_fallback_ || !attitude_detail::perpendicularPart(fallback_.world(data), a, 1e-3, y))
        y = attitude_detail::continuedPerpendicular(previous_y, previous_z, a);
    }
    // w_a - w_d: the line of sight turns at d x (t_dot - e_dot) / rho.
    const double inverse_distance = 1.0 / distance;
    for (Eigen::Index c = 0; c < rotation_jacobian_.cols(); ++c)
      rotation_jacobian_.col(c) -= inverse_distance * sight_.cross(relative_jacobian_.col(c));
  }
  aux_.row(0) = y.cross(a).transpose();
  aux_.row(1) = y.transpose();
  aux_.row(2) = a.transpose();
  jacobian.topRows<2>().noalias() = aux_.topRows<2>() * rotation_jacobian_;
}

inline void LookAtTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  error[0] = 0.0;
  error[1] = alignment_ == GazeAlignment::Regular || alignment_ == GazeAlignment::Opposite
                 ? detail::atan2(sine_, cosine_)
                 : 0.0;
}

}  // namespace wbik
