#include "wbik/tasks/center_of_mass_task.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "wbik/detail/kinematics.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

CenterOfMassTask::CenterOfMassTask(const Model& model, Axes axes)
    : VectorTask(axes == Axes::all() ? "center_of_mass" : "center_of_mass(" + axes.toString() + ")",
                 axes.count(), axes.count()),
      axes_(axes),
      rows_(axes.indices()),
      total_mass_(model.totalMass()),
      subtree_mass_(static_cast<std::size_t>(model.numJoints()), 0.0),
      subtree_moment_(Eigen::Matrix3Xd::Zero(3, model.numJoints())),
      jacobian_(Eigen::Matrix3Xd::Zero(3, model.nv())) {
  setModel(model);
  if (!(total_mass_ > 0.0))
    throw ModelError("task '" + name() + "': model '" + model.spec().name +
                     "' has no mass (every link's inertial mass is zero)");
  for (int f = 0; f < model.numFrames(); ++f) {
    const Frame& frame = model.frame(f);
    if (frame.type != FrameType::Body || frame.mass <= 0.0) continue;
    bodies_.push_back(f);
    if (frame.parent_joint >= 0)
      subtree_mass_[static_cast<std::size_t>(frame.parent_joint)] += frame.mass;
  }
  const auto& parents = model.parents();
  for (int j = model.numJoints() - 1; j >= 0; --j) {
    const int p = parents[static_cast<std::size_t>(j)];
    if (p >= 0)
      subtree_mass_[static_cast<std::size_t>(p)] += subtree_mass_[static_cast<std::size_t>(j)];
  }
}

void CenterOfMassTask::update(const Model& model, const Data& data,
                              Eigen::Ref<Eigen::MatrixXd> jacobian) {
  // One backward pass gathers, per joint, the first mass moment S_j = sum m_i c_i of the links
  // it moves; then joint j moves the centre of mass by a_j x (S_j - M_j o_j) / M (revolute) or
  // a_j M_j / M (prismatic): the sum of m_i J_ci / M without one point Jacobian per link.
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  subtree_moment_.setZero();
  const auto& frames = model.frames();
  for (int f : bodies_) {
    const Frame& frame = frames[static_cast<std::size_t>(f)];
    const Eigen::Vector3d m_c =
        frame.mass * (data.frame_pose[static_cast<std::size_t>(f)] * frame.center_of_mass);
    moment += m_c;
    if (frame.parent_joint >= 0) subtree_moment_.col(frame.parent_joint) += m_c;
  }
  const auto& parents = model.parents();
  for (int j = model.numJoints() - 1; j >= 0; --j) {
    const int p = parents[static_cast<std::size_t>(j)];
    if (p >= 0) subtree_moment_.col(p) += subtree_moment_.col(j);
  }
  jacobian_.setZero();
  const auto& dofs = model.jointDofs();
  const auto& multipliers = model.mimicMultipliers();
  const auto& types = model.jointTypes();
  for (int j = 0; j < model.numJoints(); ++j) {
    const std::size_t u = static_cast<std::size_t>(j);
    const double mass = subtree_mass_[u];
    if (mass == 0.0) continue;
    const Eigen::Vector3d& a = data.joint_axis[u];
    if (types[u] == ElementaryJointType::Revolute) {
      jacobian_.col(dofs[u]) += multipliers[u] * a.cross(subtree_moment_.col(j) -
                                                         mass * data.joint_pose[u].translation());
    } else {
      jacobian_.col(dofs[u]) += multipliers[u] * mass * a;
    }
  }
  const double inverse_mass = 1.0 / total_mass_;
  center_of_mass_ = inverse_mass * moment;
  for (int k = 0; k < dim(); ++k) {
    const int axis = rows_[static_cast<std::size_t>(k)];
    value_[k] = center_of_mass_[axis];
    jacobian.row(k) = inverse_mass * jacobian_.row(axis);
  }
}

}  // namespace wbik
