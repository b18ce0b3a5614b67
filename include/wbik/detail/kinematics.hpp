#pragma once
// The inline kernels behind <wbik/kinematics.hpp>: the forward pass joint by joint and the
// Jacobian columns. Only the library's sources (and the tests of these kernels) include it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/compiler.hpp"
#include "wbik/detail/sincos.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"

namespace wbik {

namespace detail {

/// Rodrigues' rotation about the unit vector `axis`, from the sine and cosine of the angle.
inline Eigen::Matrix3d rodrigues(const Eigen::Vector3d& axis, double s, double c) {
  const double t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Eigen::Matrix3d R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

/// Position of every elementary joint (mimic joints included) from q, and the sine and cosine of
/// the revolute joints in `revolute` (ascending joint indices), in one batch.
inline void updateJointPositions(const Model& model, Data& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const std::vector<int>& revolute) {
  const auto& dofs = model.jointPositionIndices();
  const auto& multipliers = model.mimicMultipliers();
  const auto& offsets = model.mimicOffsets();
  const int n = model.numJoints();
  for (int j = 0; j < n; ++j) {
    const std::size_t u = static_cast<std::size_t>(j);
    data.joint_position[j] = multipliers[u] * q[dofs[u]] + offsets[u];
  }
  sinCosAt(revolute.data(), static_cast<int>(revolute.size()), data.joint_position.data(),
           data.joint_sin.data(), data.joint_cos.data());
}

// The poses are 4 x 4 column-major matrices with last row (0 0 0 1): a rotation column is four
// doubles ending in 0 and the translation column ends in 1, so that whole columns are combined
// in pairs of doubles (SSE2) and the last row stays exact.

/// P (t, 1) for a rigid P, as a sum of P's columns: pairs of doubles in and out, so that the next
/// joint's loads of this column are forwarded from these stores (a product evaluated per entry
/// would store single doubles, and a pair loaded across two of them waits for both to retire).
inline Eigen::Vector4d transformedOffset(const Eigen::Matrix4d& P, const Eigen::Matrix4d& X) {
  return (P.col(3) + X(0, 3) * P.col(0)) + (X(1, 3) * P.col(1) + X(2, 3) * P.col(2));
}

/// T <- P X for rigid transforms as 4 x 4 matrices, skipping an identity rotation or a zero
/// offset of X (the result is the same, exactly).
inline void composeColumns(const Eigen::Matrix4d& P, const Eigen::Matrix4d& X,
                           bool identity_rotation, bool zero_offset, Eigen::Matrix4d& T) {
  if (zero_offset)
    T.col(3) = P.col(3);
  else
    T.col(3) = transformedOffset(P, X);
  if (identity_rotation)
    T.leftCols<3>() = P.leftCols<3>();
  else
    T.leftCols<3>().noalias() = P.leftCols<3>() * X.topLeftCorner<3, 3>();
}

/// The motion of joint j applied to `before`, the matrix of T_parent P_j (it may be the joint's
/// own pose): the world axis, the rotation and, for a prismatic joint, the translation. The
/// translation column of the pose must already hold that of T_parent P_j.
inline void applyJointMotion(const Model& model, Data& data, int j, const Eigen::Matrix4d& before) {
  const std::size_t u = static_cast<std::size_t>(j);
  const JointShortcut& shortcut = model.jointShortcuts()[u];
  const int k = shortcut.axis_index;
  Eigen::Matrix4d& T = data.joint_pose[u].matrix();
  Eigen::Vector3d& world_axis = data.joint_axis[u];
  // The joint axis is invariant under its own rotation, so it is read before the motion.
  if (k < 0)
    world_axis.noalias() = before.topLeftCorner<3, 3>() * model.axes()[u];
  else if (shortcut.negative_axis)
    world_axis = -before.col(k).head<3>();
  else
    world_axis = before.col(k).head<3>();
  if (model.jointTypes()[u] == ElementaryJointType::Revolute) {
    const double c = data.joint_cos[j];
    if (k >= 0) {
      // Rot(e_k): column k stays, the two after it (cyclically) span the turning plane and mix.
      const double s = shortcut.negative_axis ? -data.joint_sin[j] : data.joint_sin[j];
      const int i = k == 2 ? 0 : k + 1, l = k == 0 ? 2 : k - 1;
      const Eigen::Vector4d ci = before.col(i), cl = before.col(l);
      T.col(k) = before.col(k);
      T.col(i) = c * ci + s * cl;
      T.col(l) = c * cl - s * ci;
    } else {
      const Eigen::Matrix<double, 4, 3> copy = before.leftCols<3>();
      T.leftCols<3>().noalias() = copy * rodrigues(model.axes()[u], data.joint_sin[j], c);
    }
  } else {
    T.leftCols<3>() = before.leftCols<3>();
    T.col(3).head<3>() += data.joint_position[j] * world_axis;
  }
}

/// The six joints of a floating joint: the first composes the base pose (q[i .. i + 7): position
/// and unit quaternion x, y, z, w) onto its placement, the others copy it; the axis of joint k is
/// the base frame's axis k mod 3, so that the six Jacobian columns are the base-frame twist's.
/// The quaternion is normalised here, so that a q whose quaternion drifted still gives a rotation.
/// Out of line, so that it does not weigh on the loop of a model without a floating joint.
WBIK_NOINLINE inline void updateFloatingJoint(const Model& model, Data& data,
                                              const Eigen::Ref<const Eigen::VectorXd>& q, int j,
                                              int axis) {
  const std::size_t u = static_cast<std::size_t>(j);
  Eigen::Matrix4d& T = data.joint_pose[u].matrix();
  if (axis == 0) {
    const int i = model.jointPositionIndices()[u];
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() =
        Eigen::Quaterniond(q[i + 6], q[i + 3], q[i + 4], q[i + 5]).normalized().toRotationMatrix();
    base.translation() = q.segment<3>(i);
    const int p = model.parents()[u];
    Eigen::Matrix4d before = model.placements()[u].matrix();
    if (p >= 0) before = data.joint_pose[static_cast<std::size_t>(p)].matrix() * before;
    T.noalias() = before * base.matrix();
  } else {
    T = data.joint_pose[u - 1].matrix();
  }
  data.joint_axis[u] = T.col(axis % 3).head<3>();
}

/// World pose and axis of joint j from its parent's pose and its position (already updated). The
/// model's shortcuts skip the parts of T_parent P_j that are trivial; in the common URDF case
/// (no rotation in the placement) the parent's rotation is turned straight into the joint's.
inline void updateJoint(const Model& model, Data& data, int j) {
  const std::size_t u = static_cast<std::size_t>(j);
  const Eigen::Matrix4d& placement = model.placements()[u].matrix();
  const JointShortcut& shortcut = model.jointShortcuts()[u];
  Eigen::Matrix4d& T = data.joint_pose[u].matrix();
  const int p = model.parents()[u];
  if (p < 0) {
    T = placement;
    applyJointMotion(model, data, j, T);
    return;
  }
  const Eigen::Matrix4d& parent = data.joint_pose[static_cast<std::size_t>(p)].matrix();
  if (shortcut.identity_rotation) {
    if (shortcut.zero_offset)
      T.col(3) = parent.col(3);
    else
      T.col(3) = transformedOffset(parent, placement);
    applyJointMotion(model, data, j, parent);
    return;
  }
  composeColumns(parent, placement, false, shortcut.zero_offset, T);
  applyJointMotion(model, data, j, T);
}

/// updateJoint, or updateFloatingJoint for the joints of a floating joint.
inline void updateJointFromQ(const Model& model, Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>& q, int j) {
  const int axis = model.jointShortcuts()[static_cast<std::size_t>(j)].floating_axis;
  if (axis >= 0)
    updateFloatingJoint(model, data, q, j, axis);
  else
    updateJoint(model, data, j);
}

/// World pose of frame f from its parent joint's pose (already updated).
inline void updateFrame(const Model& model, Data& data, int f) {
  const Frame& frame = model.frames()[static_cast<std::size_t>(f)];
  Eigen::Isometry3d& pose = data.frame_pose[static_cast<std::size_t>(f)];
  if (frame.parent_joint < 0) {
    pose.linear() = frame.placement.linear();
    pose.translation() = frame.placement.translation();
  } else {
    const FrameShortcut& shortcut = model.frameShortcuts()[static_cast<std::size_t>(f)];
    composeColumns(data.joint_pose[static_cast<std::size_t>(frame.parent_joint)].matrix(),
                   frame.placement.matrix(), shortcut.identity_rotation, shortcut.zero_offset,
                   pose.matrix());
  }
}

/// J.col += scale * (the column of `joint` in the translational Jacobian of the world point p).
template <typename Jacobian>
inline void addPointColumn(const Data& data, const JointPath::Joint& joint,
                           const Eigen::Vector3d& p, double scale, Jacobian& J) {
  const Eigen::Vector3d& a = data.joint_axis[joint.joint];
  const double s = scale * joint.multiplier;
  if (joint.revolute)
    J.col(joint.dof) += s * a.cross(p - data.joint_pose[joint.joint].translation());
  else
    J.col(joint.dof) += s * a;
}

// The bodies of addPointJacobian and rotationJacobian, for callers that checked the arguments
// (jacobianArgumentsValid) once for several of them.
template <typename Jacobian>
inline void addPointJacobianUnchecked(const Model& model, const Data& data, int frame,
                                      const Eigen::Vector3d& point, double scale, Jacobian&& J) {
  if (frame < 0) return;  // a point fixed to the world does not move
  const Eigen::Vector3d p = data.frame_pose[static_cast<std::size_t>(frame)] * point;
  forEachJointOnPath(model, frame, [&](std::size_t u) {
    addPointColumn(data, JointPath::describe(model, u), p, scale, J);
  });
}
template <typename Jacobian>
inline void addRotationJacobianUnchecked(const Model& model, const Data& data, int frame,
                                         Jacobian&& J) {
  forEachJointOnPath(model, frame, [&](std::size_t u) {
    if (model.jointTypes()[u] == ElementaryJointType::Revolute)
      J.col(model.jointDofs()[u]) += model.mimicMultipliers()[u] * data.joint_axis[u];
  });
}

// Out of line, so that the check in framePoint stays two compares in the caller.
[[noreturn]] WBIK_NOINLINE inline void throwNotAFrame(int frame, std::size_t frames) {
  throw std::out_of_range("framePoint: frame index " + std::to_string(frame) +
                          " is neither -1 (the world) nor one of the " + std::to_string(frames) +
                          " frames");
}

}  // namespace detail

}  // namespace wbik
