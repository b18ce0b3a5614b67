#pragma once
// Forward kinematics and world-frame Jacobians, as free functions over (model, data, q).
// Nothing here allocates: every output is caller-owned storage.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

/// Rotation by `angle` about the unit vector `axis` (Rodrigues), one sincos.
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

/// World poses of every joint frame and every frame, and world joint axes: one forward pass.
/// `q` must have model.nq() entries.
inline void forwardKinematics(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model.numJoints();
  const auto& parents = model.parents();
  const auto& placements = model.placements();
  const auto& axes = model.axes();
  const auto& dofs = model.jointDofs();
  const auto& multipliers = model.mimicMultipliers();
  const auto& offsets = model.mimicOffsets();
  const auto& types = model.jointTypes();
  for (int j = 0; j < n; ++j) {
    const std::size_t u = static_cast<std::size_t>(j);
    const double qj = multipliers[u] * q[dofs[u]] + offsets[u];
    data.joint_position[j] = qj;
    Eigen::Isometry3d& pose = data.joint_pose[u];
    const int p = parents[u];
    if (p < 0) {
      pose = placements[u];
    } else {
      pose = data.joint_pose[static_cast<std::size_t>(p)] * placements[u];
    }
    // The joint axis is invariant under its own rotation, so it is read before the motion.
    data.joint_axis[u].noalias() = pose.linear() * axes[u];
    if (types[u] == ElementaryJointType::Revolute) {
      pose.linear() = pose.linear() * axisRotation(axes[u], qj);
    } else {
      pose.translation() += qj * data.joint_axis[u];
    }
  }
  const auto& frames = model.frames();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const int p = frames[f].parent_joint;
    data.frame_pose[f] = p < 0 ? frames[f].placement
                               : data.joint_pose[static_cast<std::size_t>(p)] * frames[f].placement;
  }
}

/// World-frame translational Jacobian (3 x nv) of the point `point` given in frame `frame`'s
/// coordinates and fixed to it. Writes every column: zero off the frame's path to the root.
inline void pointJacobian(const Model& model, const Data& data, int frame,
                          const Eigen::Vector3d& point, Eigen::Ref<Eigen::Matrix3Xd> J) {
  J.setZero();
  const std::size_t f = static_cast<std::size_t>(frame);
  const Eigen::Vector3d p = data.frame_pose[f] * point;
  const auto& parents = model.parents();
  const auto& dofs = model.jointDofs();
  const auto& multipliers = model.mimicMultipliers();
  const auto& types = model.jointTypes();
  for (int j = model.frames()[f].parent_joint; j >= 0; j = parents[static_cast<std::size_t>(j)]) {
    const std::size_t u = static_cast<std::size_t>(j);
    const Eigen::Vector3d& a = data.joint_axis[u];
    if (types[u] == ElementaryJointType::Revolute) {
      J.col(dofs[u]) += multipliers[u] * a.cross(p - data.joint_pose[u].translation());
    } else {
      J.col(dofs[u]) += multipliers[u] * a;
    }
  }
}

/// World-frame rotational Jacobian (3 x nv) of frame `frame`: its angular velocity is J * qdot.
inline void rotationJacobian(const Model& model, const Data& data, int frame,
                             Eigen::Ref<Eigen::Matrix3Xd> J) {
  J.setZero();
  const auto& parents = model.parents();
  const auto& dofs = model.jointDofs();
  const auto& multipliers = model.mimicMultipliers();
  const auto& types = model.jointTypes();
  for (int j = model.frames()[static_cast<std::size_t>(frame)].parent_joint; j >= 0;
       j = parents[static_cast<std::size_t>(j)]) {
    const std::size_t u = static_cast<std::size_t>(j);
    if (types[u] == ElementaryJointType::Revolute)
      J.col(dofs[u]) += multipliers[u] * data.joint_axis[u];
  }
}

/// World-frame 6 x nv Jacobian of frame `frame`'s origin: rows 0-2 linear, rows 3-5 angular.
inline void frameJacobian(const Model& model, const Data& data, int frame,
                          Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J) {
  pointJacobian(model, data, frame, Eigen::Vector3d::Zero(), J.topRows<3>());
  rotationJacobian(model, data, frame, J.bottomRows<3>());
}

/// Re-expresses a world-frame 3-row Jacobian in a frame with world orientation R: J <- R^T J.
inline void expressInFrame(const Eigen::Matrix3d& R, Eigen::Ref<Eigen::Matrix3Xd> J) {
  for (Eigen::Index c = 0; c < J.cols(); ++c)
    J.col(c) = R.transpose() * J.col(c).eval();
}

/// World position of a point given in frame `frame`'s coordinates.
inline Eigen::Vector3d framePoint(const Data& data, int frame, const Eigen::Vector3d& point) {
  return data.frame_pose[static_cast<std::size_t>(frame)] * point;
}

}  // namespace wbik
