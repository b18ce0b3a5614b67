#pragma once
// The two-dimensional attitude (Section III.C, Fig. 3): a body-fixed axis is aligned with a target
// axis while the rotation about the axis itself is left free to the null space.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/detail/atan2.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/attitude_geometry.hpp"

namespace wbik {

/// Which rule built the auxiliary frame at the last update().
enum class AxisAlignment {
  Regular,   ///< y = a_g x a_cmd / |a_g x a_cmd|, as in the paper
  Aligned,   ///< phi ~ 0: y undefined, the previous frame carried along, error zero
  Opposite,  ///< phi ~ pi: y from the fallback axis (or the previous frame)
};

struct Attitude2DOptions {
  /// Within this angle (rad) of phi = 0 or phi = pi the cross product a_g x a_cmd is not used
  /// for the frame's y axis and the singular rules take over; near 0 the error is zero. Its
  /// direction stays accurate to about 1e-16 / phi, so a tiny default loses nothing and leaves
  /// no noticeable dead zone. Must be in [0, 0.1].
  double singular_angle = 1e-9;
  /// The rotation axis used at phi ~ pi (any axis orthogonal to a_g turns it onto a_cmd). The
  /// paper takes the forearm's long axis for a hand and the pan axis for the head. It is
  /// projected onto the plane orthogonal to a_g. Unset, or when it is (nearly) parallel to a_g:
  /// the previous frame's y axis, carried along, so that the choice is continuous in time.
  std::optional<FrameAxis> fallback_axis;
};

/// Auxiliary frame (eq. 8): z = a_g (the body axis in the world), y = (a_g x a_cmd)/|.|, x = y x z;
/// auxiliaryRotation() = A_aux-I has the rows x^T, y^T, z^T. Jacobian rows: x^T J_R and y^T J_R.
/// Error: (0, phi), phi = angle(a_g, a_cmd). Turning about +y moves a_g towards a_cmd
/// (d phi/dt = -y^T omega), so J qdot = k (0, phi) makes phi decay as exp(-k t).
class Attitude2DTask : public AxisTask {
 public:
  /// `body_axis` is given in the coordinates of `frame`. Unknown frame names (also in the
  /// options) throw ModelError; a zero axis or bad options throw std::invalid_argument. The
  /// reference and command start as the world +z axis.
  Attitude2DTask(const Model& model, std::string_view frame,
                 const Eigen::Vector3d& body_axis = Eigen::Vector3d::UnitZ(),
                 const Attitude2DOptions& options = {});

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), {frame_, has_fallback_ ? fallback_.frame : -1});
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }
  /// The rotation vector that turns a_g onto the current command, in the aux x and y axes: (0,
  /// phi) for the command of the last update(); an interval may have moved the command since.
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;

  int frame() const { return frame_; }
  const Eigen::Vector3d& bodyAxis() const { return body_axis_; }
  /// phi of the last update(), in [0, pi].
  double angle() const { return detail::atan2(sine_, cosine_); }
  AxisAlignment alignment() const { return alignment_; }
  const Attitude2DOptions& options() const { return options_; }

 private:
  int frame_;
  Eigen::Vector3d body_axis_;
  Attitude2DOptions options_;
  bool has_fallback_ = false;
  attitude_detail::ResolvedAxis fallback_;
  // |a x a_cmd| and a . a_cmd at the last update(); the angle is needed only on request.
  double sine_ = 0.0, cosine_ = 1.0;
  double singular_sine_ = 0.0;  // sin(options_.singular_angle)
  AxisAlignment alignment_ = AxisAlignment::Aligned;
  JointPath path_;  // of the task frame
};

inline Attitude2DTask::Attitude2DTask(const Model& model, std::string_view frame,
                                      const Eigen::Vector3d& body_axis,
                                      const Attitude2DOptions& options)
    : AxisTask("attitude_2d(" + std::string(frame) + ")"),
      frame_(frameOrWorld(model, frame)),
      body_axis_(attitude_detail::unitOrThrow(body_axis, "task '" + name() + "': the body axis")),
      options_(options),
      path_(model, frame_) {
  if (frame.empty())
    throw std::invalid_argument("task '" + name() + "': the world's axes do not move; name the " +
                                "frame whose axis is controlled");
  setModel(model);
  if (!(options.singular_angle >= 0.0 && options.singular_angle <= 0.1))
    throw std::invalid_argument("task '" + name() + "': singular_angle must be in [0, 0.1] rad");
  singular_sine_ = std::sin(options.singular_angle);
  if (options.fallback_axis) {
    fallback_ = attitude_detail::resolve(model, *options.fallback_axis,
                                         "task '" + name() + "': the fallback axis");
    has_fallback_ = true;
  }
}

inline void Attitude2DTask::update(const Model& /*model*/, const Data& data,
                                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Vector3d previous_y = aux_.row(1).transpose();
  const Eigen::Vector3d previous_z = aux_.row(2).transpose();
  current_.noalias() = data.frame_pose[static_cast<std::size_t>(frame_)].linear() * body_axis_;
  const Eigen::Vector3d& a = current_;

  const Eigen::Vector3d cross = a.cross(command_);
  sine_ = cross.norm();
  cosine_ = a.dot(command_);
  Eigen::Vector3d y;
  // The angle lies in (singular_angle, pi - singular_angle) exactly when its sine exceeds
  // sin(singular_angle) (singular_angle <= 0.1 < pi / 2): no atan2 needed to classify.
  if (sine_ > singular_sine_) {
    alignment_ = AxisAlignment::Regular;
    y = cross / sine_;
  } else if (cosine_ > 0.0) {
    // The paper sets phi_dot to zero here; the frame only has to stay well defined and smooth.
    alignment_ = AxisAlignment::Aligned;
    y = attitude_detail::continuedPerpendicular(previous_y, previous_z, a);
  } else {
    // Also reached for a non-finite command, which keeps every output finite.
    alignment_ = AxisAlignment::Opposite;
    if (!has_fallback_ || !attitude_detail::perpendicularPart(fallback_.world(data), a, 1e-3, y))
      y = attitude_detail::continuedPerpendicular(previous_y, previous_z, a);
  }
  aux_.row(0) = y.cross(a).transpose();
  aux_.row(1) = y.transpose();
  aux_.row(2) = a.transpose();

  // Eq. 8: rows x and y of A_aux-I J_R.
  const Eigen::Matrix<double, 2, 3> rows = aux_.topRows<2>();
  jacobian.topRows<2>().setZero();  // fixed rows: two stores per column, no memset call
  addProjectedRotationJacobian(data, path_, rows, 1.0, jacobian);
}

inline void Attitude2DTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  // The same classification as update(), for the command as it is now.
  const Eigen::Vector3d cross = current_.cross(command_);
  const double sine = cross.norm(), cosine = current_.dot(command_);
  const bool regular = sine > singular_sine_;
  if (!regular && cosine > 0.0) {
    error[0] = 0.0;
    error[1] = 0.0;
  } else if (!regular) {
    // Any axis orthogonal to a_g turns it onto a_cmd: the one update() chose, the aux y axis.
    error[0] = 0.0;
    error[1] = detail::atan2(sine, cosine);
  } else {
    const Eigen::Vector3d rotation = (detail::atan2(sine, cosine) / sine) * cross;
    error[0] = aux_.row(0).dot(rotation);
    error[1] = aux_.row(1).dot(rotation);
  }
}

}  // namespace wbik
