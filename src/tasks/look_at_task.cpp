#include "wbik/tasks/look_at_task.hpp"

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
#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/attitude_geometry.hpp"

namespace wbik {

bool LookAtTask::framesRead(std::vector<int>& frames) const {
  frames.push_back(frame_);
  for (const Target& t : targets_)
    frames.push_back(t.frame);
  if (has_fallback_) frames.push_back(fallback_.frame);
  return true;
}

bool LookAtTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

LookAtTask::LookAtTask(const Model& model, std::string_view frame, const Eigen::Vector3d& body_axis,
                       const Eigen::Vector3d& eye_in_frame, const std::vector<FramePoint>& targets,
                       const LookAtOptions& options)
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

void LookAtTask::update(const Model& model, const Data& data,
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

void LookAtTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
  error[0] = 0.0;
  error[1] = alignment_ == GazeAlignment::Regular || alignment_ == GazeAlignment::Opposite
                 ? detail::atan2(sine_, cosine_)
                 : 0.0;
}

double LookAtTask::angle() const {
  return detail::atan2(sine_, cosine_);
}

}  // namespace wbik
