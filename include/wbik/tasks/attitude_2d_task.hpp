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
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;
  /// The rotation vector that turns a_g onto the current command, in the aux x and y axes: (0,
  /// phi) for the command of the last update(); an interval may have moved the command since.
  void error(Eigen::Ref<Eigen::VectorXd> error) const override;

  int frame() const { return frame_; }
  const Eigen::Vector3d& bodyAxis() const { return body_axis_; }
  /// phi of the last update(), in [0, pi].
  double angle() const;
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

}  // namespace wbik
