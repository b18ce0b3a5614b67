#include "wbik/tasks/relative_position_task.hpp"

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

RelativePositionTask::RelativePositionTask(const Model& model, std::string_view frame_b,
                                           std::string_view frame_g, std::string_view projected_in,
                                           Axes axes)
    : RelativePositionTask(model, frame_b, Eigen::Vector3d::Zero(), frame_g,
                           Eigen::Vector3d::Zero(), projected_in, axes) {}

bool RelativePositionTask::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), {frame_b_, frame_g_, projection_frame_});
  return true;
}

bool RelativePositionTask::columnsWritten(const Model& model, std::vector<int>& columns) const {
  return columnsOfFramesRead(model, columns);
}

std::string RelativePositionTask::makeName(std::string_view frame_b, std::string_view frame_g,
                                           std::string_view projected_in, Axes axes) {
  auto label = [](std::string_view f) { return std::string(f.empty() ? "world" : f); };
  std::string name = "relative_position(" + label(frame_b) + " - " + label(frame_g);
  if (!projected_in.empty()) name += " in " + std::string(projected_in);
  if (axes != Axes::all()) name += ", " + axes.toString();
  return name + ")";
}

RelativePositionTask::RelativePositionTask(const Model& model, std::string_view frame_b,
                                           const Eigen::Vector3d& point_b, std::string_view frame_g,
                                           const Eigen::Vector3d& point_g,
                                           std::string_view projected_in, Axes axes)
    : VectorTask(makeName(frame_b, frame_g, projected_in, axes), axes.count(), axes.count()),
      frame_b_(frameOrWorld(model, frame_b)),
      frame_g_(frameOrWorld(model, frame_g)),
      projection_frame_(projected_in.empty() ? -1 : model.frameIndex(projected_in)),
      point_b_(point_b),
      point_g_(point_g),
      axes_(axes),
      rows_(axes.indices()),
      paths_(splitPaths(model, frame_b_, frame_g_)),
      projection_path_(model, projection_frame_),
      world_jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())) {
  setModel(model);
  if (!point_b.allFinite() || !point_g.allFinite())
    throw std::invalid_argument("task '" + name() + "': the points must be finite");
  if (frame_b.empty() && frame_g.empty())
    throw std::invalid_argument("task '" + name() +
                                "': two world points have a constant "
                                "difference");
}

void RelativePositionTask::update(const Model& /*model*/, const Data& data,
                                  Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Vector3d p_b = framePoint(data, frame_b_, point_b_);
  const Eigen::Vector3d p_g = framePoint(data, frame_g_, point_g_);
  Eigen::Vector3d d = p_b - p_g;
  // Eq. 6, J_b - J_g, accumulated: straight into the task's rows for all axes in world
  // coordinates, else into a world Jacobian that is projected and whose rows are picked below.
  const bool direct = projection_frame_ < 0 && axes_ == Axes::all();
  Eigen::Ref<Eigen::Matrix3Xd> J = direct ? Eigen::Ref<Eigen::Matrix3Xd>(jacobian.topRows<3>())
                                          : Eigen::Ref<Eigen::Matrix3Xd>(world_jacobian_);
  J.setZero();
  addPointJacobianDifference(data, paths_, p_b, p_g, J);
  if (direct) {
    value_ = d;
    return;
  }
  if (projection_frame_ >= 0) {
    // A moving projection frame adds its rotation: d/dt R_f^T d = R_f^T (J_b - J_g + [d]x J_Rf)
    // qdot. Only the revolute joints on f's path: elsewhere d x 0 would turn an overflowed d
    // into NaN in columns the task does not declare.
    for (const JointPath::Joint& joint : projection_path_.joints())
      if (joint.revolute)
        world_jacobian_.col(joint.dof) += joint.multiplier * d.cross(data.joint_axis[joint.joint]);
    const Eigen::Matrix3d& R_f =
        data.frame_pose[static_cast<std::size_t>(projection_frame_)].linear();
    expressInFrame(R_f, world_jacobian_);
    d = R_f.transpose() * d.eval();
  }
  for (int k = 0; k < dim(); ++k) {
    const int axis = rows_[static_cast<std::size_t>(k)];
    value_[k] = d[axis];
    jacobian.row(k) = world_jacobian_.row(axis);
  }
}

}  // namespace wbik
