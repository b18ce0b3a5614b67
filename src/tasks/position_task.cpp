#include "wbik/tasks/position_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/detail/kinematics.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

bool PositionTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_, reference_frame_});
  return true;
}

bool PositionTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

std::string PositionTask::makeName(std::string_view frame, std::string_view expressed_in,
                                   Axes axes) {
  std::string name = "position(" + std::string(frame.empty() ? "world" : frame);
  if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
  if (axes != Axes::all()) name += ", " + axes.toString();
  return name + ")";
}

PositionTask::PositionTask(const Model& model, std::string_view frame,
                           const Eigen::Vector3d& point_in_frame, std::string_view expressed_in,
                           Axes axes)
    : VectorTask(makeName(frame, expressed_in, axes), axes.count(), axes.count()),
      frame_(frameOrWorld(model, frame)),
      reference_frame_(expressed_in.empty() ? -1 : model.frameIndex(expressed_in)),
      point_(point_in_frame),
      axes_(axes),
      rows_(axes.indices()),
      point_jacobian_(3, model.nv()) {
  setModel(model);
  if (!point_in_frame.allFinite())
    throw std::invalid_argument("task '" + name() + "': the point must be finite");
  if (reference_frame_ == frame_ || (frame.empty() && expressed_in.empty()))
    throw std::invalid_argument("task '" + name() +
                                "': a point expressed in its own frame is constant");
  point_jacobian_.setZero();
}

void PositionTask::update(const Model& model, const Data& data,
                          Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Vector3d p = data.frame_pose[static_cast<std::size_t>(frame_)] * point_;
  pointJacobian(model, data, frame_, point_, point_jacobian_);
  Eigen::Vector3d x = p;
  if (reference_frame_ >= 0) {
    const Eigen::Isometry3d& T_r = data.frame_pose[static_cast<std::size_t>(reference_frame_)];
    x.noalias() = T_r.linear().transpose() * (p - T_r.translation());
    // d/dt R_r^T (p - p_r) = R_r^T (J_p - J_r + [p - p_r]x J_Rr) qdot, where J_r - [p - p_r]x J_Rr
    // is the Jacobian of p taken as a point fixed to r: one point Jacobian, and the joints that
    // move p and r alike cancel exactly.
    addPointJacobian(model, data, reference_frame_, x, -1.0, point_jacobian_);
    expressInFrame(T_r.linear(), point_jacobian_);
  }
  for (int k = 0; k < dim(); ++k) {
    const int axis = rows_[static_cast<std::size_t>(k)];
    value_[k] = x[axis];
    jacobian.row(k) = point_jacobian_.row(axis);
  }
}

}  // namespace wbik
