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
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;
  /// Uses the command at the time of the call (an interval may move it after update()); it is
  /// clamped to [0, pi], the range of phi.
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;
  void rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const override;
  /// False for a NaN/Inf reference or one outside [0, pi].
  bool referenceIsValid() const override;

  /// Forgets the held tilt axis: the next update() picks it afresh (from the current motion, or
  /// from the initial tilt axis inside a pole zone). For a jump to an unrelated configuration.
  void resetHeldAxis() { has_held_axis_ = false; }

  /// Also keeps the held axis, which update() may re-seed, for rollback().
  void resetCommand() override;
  void rollback() override;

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
  static std::string makeName(std::string_view frame, const FrameAxis& reference);
  /// w as a C1 smoothstep of the distance to the nearer pole.
  double poleWeightAt(double distance_to_pole) const;
  /// World rotation of the frame e and h are fixed to.
  Eigen::Matrix3d referenceRotation(const Data& data) const;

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

}  // namespace wbik
