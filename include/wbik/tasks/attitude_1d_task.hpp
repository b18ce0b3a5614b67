#pragma once
// The one-dimensional attitude (Section III.B, Fig. 2): only the angle between a body-fixed axis
// and a reference direction is controlled, e.g. the inclination of a bottle while pouring.
//
// Eq. 7 needs the axis e x a_b, which vanishes at phi = 0 and phi = pi. Pouring starts exactly at
// phi = 0 and dwells near pi, so the poles are handled by a held tilt axis h and a second row that
// is blended in around them; see docs/attitude-tasks.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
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

struct Attitude1DOptions {
  /// Pole zones, as the distance min(phi, pi - phi) to the nearer pole in rad: below inner_zone
  /// the whole axis direction is controlled (weight w = 1), above outer_zone only the angle, by
  /// eq. 7 (w = 0), with a C1 smoothstep between. 0 < inner_zone < outer_zone < pi/2.
  double inner_zone = 2.0 * 3.14159265358979323846 / 180.0;
  double outer_zone = 6.0 * 3.14159265358979323846 / 180.0;
  /// rowSoftness of the out-of-plane row where w = 0; inside the blend it is 1/w^2 - 1, capped
  /// here. It makes the row irrelevant away from the poles. Must be finite and > 0.
  double max_softness = 1e9;
  /// The tilt axis used when the task starts inside a pole zone (the bottle upright): the body
  /// axis leaves the pole by turning about it (right-hand rule). Projected onto the plane
  /// orthogonal to the reference direction. Unset: the task frame's x axis (its y axis when the
  /// body axis is x), i.e. for a bottle held in a hand usually the forearm's horizontal direction.
  std::optional<FrameAxis> initial_tilt_axis;
};

/// phi = angle(a_b, e) in [0, pi]: a_b a body axis, e a reference direction fixed in the world or
/// to another frame (then the Jacobian uses the relative angular velocity J_R,b - J_R,e).
///
/// Two rows, command size 1 (the angle phi_cmd, in [0, pi]).
/// - Away from the poles (w = 0), eq. 7: with the aux frame z = a_b, y = (a_b x e)/|.|, turning
///   about +y decreases phi, so row 0 = d phi/dq = -(A_aux-I J_R)_y = h_reg^T J_R with the tilt
///   axis h_reg = (e x a_b)/|.| (a_b is e turned by phi about h_reg); error phi_cmd - phi. The held
///   axis h follows h_reg. Row 1 has zero error and softness max_softness.
/// - Near a pole (w > 0) h is held. psi = the angle of a_b about h measured from e in the plane
///   orthogonal to h, chi = asin(a_b . h) its elevation out of that plane: both are smooth at the
///   poles. The target t = e turned by phi_cmd about h has psi = phi_cmd, chi = 0. Row 0 blends
///   (1-w) d phi/dq + w d psi/dq, its error (1-w)(phi_cmd - phi) + w wrap(phi_cmd - psi);
///   row 1 = d chi/dq with error -chi and softness min(1/w^2 - 1, max_softness).
class Attitude1DTask : public VectorTask {
 public:
  /// `body_axis` in the coordinates of `frame`; `reference_direction` defaults to the world +z.
  /// Unknown frame names throw ModelError; zero axes, a reference direction attached to `frame`
  /// itself and bad options throw std::invalid_argument. The reference starts at phi = 0.
  Attitude1DTask(const Model& model, std::string_view frame,
                 const Eigen::Vector3d& body_axis = Eigen::Vector3d::UnitZ(),
                 const FrameAxis& reference_direction = FrameAxis{},
                 const Attitude1DOptions& options = {});

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), {frame_, reference_direction_.frame, initial_tilt_.frame});
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }
  /// Uses the command at the time of the call (an interval may move it after update()); it is
  /// clamped to [0, pi], the range of phi.
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  void rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const override;
  /// False for a NaN/Inf reference or one outside [0, pi].
  bool referenceIsValid() const override {
    return std::isfinite(reference_[0]) && reference_[0] >= 0.0 && reference_[0] <= kPi;
  }

  /// Forgets the held tilt axis: the next update() picks it afresh (from the current motion, or
  /// from the initial tilt axis inside a pole zone). For a jump to an unrelated configuration.
  void resetHeldAxis() { has_held_axis_ = false; }

  /// Also keeps the held axis, which update() may re-seed, for rollback().
  void resetCommand() override {
    VectorTask::resetCommand();
    previous_has_held_axis_ = has_held_axis_;
    previous_held_axis_local_ = held_axis_local_;
  }
  void rollback() override {
    VectorTask::rollback();
    has_held_axis_ = previous_has_held_axis_;
    held_axis_local_ = previous_held_axis_local_;
  }

  int frame() const { return frame_; }
  /// The frame e is attached to, -1 for the world.
  int referenceFrame() const { return reference_direction_.frame; }
  const Eigen::Vector3d& bodyAxis() const { return body_axis_; }
  const Attitude1DOptions& options() const { return options_; }
  // Cached by the last update(), world coordinates:
  double angle() const { return value_[0]; }
  const Eigen::Vector3d& currentAxis() const { return current_axis_; }
  const Eigen::Vector3d& referenceDirection() const { return direction_; }
  /// The held tilt axis h (unit, orthogonal to e). It only matters where poleWeight() > 0.
  const Eigen::Vector3d& heldAxis() const { return held_axis_; }
  /// The unit rotation axis of row 0: the axis the body is being tilted about, h_reg away from
  /// the poles, h inside them, blended between. It turns continuously through the poles.
  const Eigen::Vector3d& tiltAxis() const { return tilt_axis_; }
  /// w: 1 inside a pole zone, 0 away from the poles.
  double poleWeight() const { return weight_; }
  /// psi and chi (see the class comment), meaningful where poleWeight() > 0.
  double inPlaneAngle() const { return in_plane_angle_; }
  double outOfPlaneAngle() const { return out_of_plane_angle_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  static std::string makeName(std::string_view frame, const FrameAxis& reference) {
    std::string name = "attitude_1d(" + std::string(frame);
    if (!reference.frame.empty()) name += " to " + reference.frame;
    return name + ")";
  }
  /// w as a C1 smoothstep of the distance to the nearer pole.
  double poleWeightAt(double distance_to_pole) const {
    if (distance_to_pole <= options_.inner_zone) return 1.0;
    if (distance_to_pole >= options_.outer_zone) return 0.0;
    const double s =
        (options_.outer_zone - distance_to_pole) / (options_.outer_zone - options_.inner_zone);
    return s * s * (3.0 - 2.0 * s);
  }
  /// World rotation of the frame e and h are fixed to.
  Eigen::Matrix3d referenceRotation(const Data& data) const {
    if (reference_direction_.frame < 0) return Eigen::Matrix3d::Identity();
    return data.frame_pose[static_cast<std::size_t>(reference_direction_.frame)].linear();
  }

  int frame_;
  Eigen::Vector3d body_axis_;
  attitude_detail::ResolvedAxis reference_direction_;  // e in its frame's coordinates
  attitude_detail::ResolvedAxis initial_tilt_;
  Attitude1DOptions options_;
  JointPath path_, reference_path_;  // of the task frame and of e's frame (empty: world)

  bool has_held_axis_ = false, previous_has_held_axis_ = false;
  Eigen::Vector3d held_axis_local_ = Eigen::Vector3d::UnitX();  // h in the reference frame
  Eigen::Vector3d previous_held_axis_local_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d held_axis_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d tilt_axis_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d current_axis_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitZ();
  double weight_ = 1.0;
  double in_plane_angle_ = 0.0;
  double out_of_plane_angle_ = 0.0;
};

inline Attitude1DTask::Attitude1DTask(const Model& model, std::string_view frame,
                                      const Eigen::Vector3d& body_axis,
                                      const FrameAxis& reference_direction,
                                      const Attitude1DOptions& options)
    : VectorTask(makeName(frame, reference_direction), 2, 1),
      frame_(frameOrWorld(model, frame)),
      body_axis_(attitude_detail::unitOrThrow(body_axis, "task '" + name() + "': the body axis")),
      reference_direction_(attitude_detail::resolve(
          model, reference_direction, "task '" + name() + "': the reference direction")),
      options_(options),
      path_(model, frame_) {
  setModel(model);
  if (reference_direction_.frame >= 0)
    reference_path_ = JointPath(model, reference_direction_.frame);
  const std::string prefix = "task '" + name() + "': ";
  if (frame.empty())
    throw std::invalid_argument(prefix +
                                "the world's axes do not move; name the frame whose "
                                "axis is controlled");
  if (reference_direction_.frame == frame_)
    throw std::invalid_argument(prefix +
                                "a reference direction attached to the task frame is constant");
  const Attitude1DOptions& o = options;
  if (!(o.inner_zone > 0.0 && o.inner_zone < o.outer_zone && o.outer_zone < kPi / 2.0))
    throw std::invalid_argument(prefix + "the pole zones need 0 < inner_zone < outer_zone < pi/2");
  if (!(std::isfinite(o.max_softness) && o.max_softness > 0.0))
    throw std::invalid_argument(prefix + "max_softness must be finite and > 0");
  if (o.initial_tilt_axis) {
    initial_tilt_ = attitude_detail::resolve(model, *o.initial_tilt_axis, prefix + "the tilt axis");
  } else {
    initial_tilt_.frame = frame_;
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    if (!attitude_detail::perpendicularPart(x, body_axis_, 0.1, initial_tilt_.axis))
      attitude_detail::perpendicularPart(Eigen::Vector3d::UnitY(), body_axis_, 0.1,
                                         initial_tilt_.axis);
  }
}

inline void Attitude1DTask::update(const Model& /*model*/, const Data& data,
                                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Matrix3d R_ref = referenceRotation(data);
  current_axis_.noalias() = data.frame_pose[static_cast<std::size_t>(frame_)].linear() * body_axis_;
  direction_.noalias() = R_ref * reference_direction_.axis;
  const Eigen::Vector3d& a = current_axis_;
  const Eigen::Vector3d& e = direction_;

  const Eigen::Vector3d e_cross_a = e.cross(a);
  const double sine = e_cross_a.norm();
  const double phi = detail::atan2(sine, e.dot(a));
  value_[0] = phi;
  weight_ = poleWeightAt(std::min(phi, kPi - phi));
  const double w = weight_;
  // The regular tilt axis h_reg = e x a / |e x a| is needed only where w < 1: at least
  // inner_zone away from the poles, so |e x a| >= sin(inner_zone) there.
  Eigen::Vector3d tilt = Eigen::Vector3d::Zero();
  if (w < 1.0) tilt = e_cross_a / sine;

  // The held axis follows the regular one away from the poles and stays put near them. It is
  // re-seeded from the motion when it is missing or contradicts it (it lies on the other side).
  held_axis_.noalias() = R_ref * held_axis_local_;
  const bool contradicts = w < 1.0 && held_axis_.dot(tilt) <= 0.0;
  if (!has_held_axis_ || w == 0.0 || contradicts) {
    if (w < 1.0) {
      held_axis_ = tilt;
    } else if (!attitude_detail::perpendicularPart(initial_tilt_.world(data), e, 1e-3,
                                                   held_axis_)) {
      held_axis_ = attitude_detail::anyPerpendicular(e);
    }
    held_axis_local_.noalias() = R_ref.transpose() * held_axis_;
    has_held_axis_ = true;
  }
  const Eigen::Vector3d& h = held_axis_;

  // psi, chi: spherical angles of a about the held axis, regular everywhere except a = +-h.
  const Eigen::Vector3d u = h.cross(e);  // in-plane, orthogonal to e, towards positive psi
  const double along_e = a.dot(e), along_u = a.dot(u);
  if (w > 0.0) {
    in_plane_angle_ = std::atan2(along_u, along_e);
    out_of_plane_angle_ = std::asin(std::clamp(a.dot(h), -1.0, 1.0));
  } else {
    // Away from the poles h is the regular tilt axis, orthogonal to a: psi = phi and chi = 0.
    in_plane_angle_ = phi;
    out_of_plane_angle_ = 0.0;
  }
  Eigen::Vector3d chi_axis, row0_axis;
  if (w == 0.0) {
    // Away from the poles h is the unit tilt axis, orthogonal to the unit a: a x h is already
    // unit (cos chi = 1) and row 0 is eq. 7, d phi/dt = h_reg . omega.
    chi_axis = a.cross(h);
    row0_axis = tilt;
    tilt_axis_ = tilt;
  } else {
    const Eigen::Vector3d a_cross_h = a.cross(h);
    const double cos_chi = a_cross_h.norm();
    // d chi/dt = (a x h) . omega / cos chi.
    chi_axis = cos_chi > 1e-12 ? Eigen::Vector3d(a_cross_h / cos_chi) : u;
    // d psi/dt = (a x (along_e u - along_u e)) . omega / (along_e^2 + along_u^2); the
    // denominator is cos^2 chi >= cos^2(outer_zone) here.
    const Eigen::Vector3d psi_axis =
        a.cross(along_e * u - along_u * e) / (along_e * along_e + along_u * along_u);
    row0_axis = w * psi_axis;
    if (w < 1.0) row0_axis += (1.0 - w) * tilt;  // eq. 7: d phi/dt = h_reg . omega
    tilt_axis_ = row0_axis.normalized();
  }
  // Only the rotation of the body relative to e's frame changes phi, psi and chi: the rows are
  // the two axes applied to J_R(frame) - J_R(e's frame).
  Eigen::Matrix<double, 2, 3> axes;
  axes.row(0) = row0_axis.transpose();
  axes.row(1) = chi_axis.transpose();
  jacobian.topRows<2>().setZero();  // fixed rows: two stores per column, no memset call
  addProjectedRotationJacobian(data, path_, axes, 1.0, jacobian);
  addProjectedRotationJacobian(data, reference_path_, axes, -1.0, jacobian);
}

inline void Attitude1DTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  const double w = weight_;
  const double command = std::clamp(command_[0], 0.0, kPi);
  double e0 = 0.0;
  if (w < 1.0) e0 += (1.0 - w) * (command - value_[0]);
  if (w > 0.0) e0 += w * attitude_detail::wrapAngle(command - in_plane_angle_);
  error[0] = e0;
  error[1] = w > 0.0 ? -out_of_plane_angle_ : 0.0;
}

inline void Attitude1DTask::rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const {
  softness[0] = 0.0;
  const double w = weight_;
  softness[1] =
      w > 0.0 ? std::min(1.0 / (w * w) - 1.0, options_.max_softness) : options_.max_softness;
}

}  // namespace wbik
