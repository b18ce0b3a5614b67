#include "wbik/tasks/attitude_1d_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/detail/atan2.hpp"
#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/attitude_geometry.hpp"

namespace wbik {

bool Attitude1DTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_, reference_direction_.frame, initial_tilt_.frame});
  return true;
}

bool Attitude1DTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

bool Attitude1DTask::referenceIsValid() const {
  return std::isfinite(reference_[0]) && reference_[0] >= 0.0 && reference_[0] <= kPi;
}

void Attitude1DTask::resetCommand() {
  VectorTask::resetCommand();
  previous_has_held_axis_ = has_held_axis_;
  previous_held_axis_local_ = held_axis_local_;
}

void Attitude1DTask::rollback() {
  VectorTask::rollback();
  has_held_axis_ = previous_has_held_axis_;
  held_axis_local_ = previous_held_axis_local_;
}

std::string Attitude1DTask::makeName(std::string_view frame, const FrameAxis& reference) {
  std::string name = "attitude_1d(" + std::string(frame);
  if (!reference.frame.empty()) name += " to " + reference.frame;
  return name + ")";
}

double Attitude1DTask::poleWeightAt(double distance_to_pole) const {
  if (distance_to_pole <= options_.inner_zone) return 1.0;
  if (distance_to_pole >= options_.outer_zone) return 0.0;
  const double s =
      (options_.outer_zone - distance_to_pole) / (options_.outer_zone - options_.inner_zone);
  return s * s * (3.0 - 2.0 * s);
}

Eigen::Matrix3d Attitude1DTask::referenceRotation(const Data& data) const {
  if (reference_direction_.frame < 0) return Eigen::Matrix3d::Identity();
  return data.frame_pose[static_cast<std::size_t>(reference_direction_.frame)].linear();
}

Attitude1DTask::Attitude1DTask(const Model& model, std::string_view frame,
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

void Attitude1DTask::update(const Model& /*model*/, const Data& data,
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

void Attitude1DTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  const double w = weight_;
  const double command = std::clamp(command_[0], 0.0, kPi);
  double e0 = 0.0;
  if (w < 1.0) e0 += (1.0 - w) * (command - value_[0]);
  if (w > 0.0) e0 += w * attitude_detail::wrapAngle(command - in_plane_angle_);
  error[0] = e0;
  error[1] = w > 0.0 ? -out_of_plane_angle_ : 0.0;
}

void Attitude1DTask::rowSoftness(Eigen::Ref<Eigen::VectorXd> softness) const {
  softness[0] = 0.0;
  const double w = weight_;
  softness[1] =
      w > 0.0 ? std::min(1.0 / (w * w) - 1.0, options_.max_softness) : options_.max_softness;
}

}  // namespace wbik
