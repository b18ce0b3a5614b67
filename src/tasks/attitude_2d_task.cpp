#include "wbik/tasks/attitude_2d_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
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

bool Attitude2DTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_, has_fallback_ ? fallback_.frame : -1});
  return true;
}

bool Attitude2DTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

Attitude2DTask::Attitude2DTask(const Model& model, std::string_view frame,
                               const Eigen::Vector3d& body_axis, const Attitude2DOptions& options)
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

void Attitude2DTask::update(const Model& /*model*/, const Data& data,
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

void Attitude2DTask::error(Eigen::Ref<Eigen::VectorXd> error) const {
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

double Attitude2DTask::angle() const {
  return detail::atan2(sine_, cosine_);
}

}  // namespace wbik
