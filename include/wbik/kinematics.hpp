#pragma once
// Forward kinematics and world-frame Jacobians, as free functions over (model, data, q).
// Nothing here allocates: every output is caller-owned storage.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/sincos.hpp"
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

}  // namespace detail

/// Rotation by `angle` about the unit vector `axis` (Rodrigues), one sincos.
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  return detail::rodrigues(axis, std::sin(angle), std::cos(angle));
}

namespace detail {

/// Position of every elementary joint (mimic joints included) from q, and the sine and cosine of
/// the revolute joints in `revolute` (ascending joint indices), in one batch.
inline void updateJointPositions(const Model& model, Data& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const std::vector<int>& revolute) {
  const auto& dofs = model.jointDofs();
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

}  // namespace detail

/// World poses of every joint frame and every frame, and world joint axes: one forward pass.
/// `q` must have model.nq() entries. Only the rotation and translation blocks of the poses in
/// `data` are written; Data keeps their last rows at (0 0 0 1).
inline void forwardKinematics(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  detail::updateJointPositions(model, data, q, model.revoluteJoints());
  for (int j = 0; j < model.numJoints(); ++j)
    detail::updateJoint(model, data, j);
  for (int f = 0; f < model.numFrames(); ++f)
    detail::updateFrame(model, data, f);
}

/// Some frames and every joint on their paths to the root, in topological order: what a set of
/// tasks reads. Forward kinematics over a subset leaves every other pose in Data untouched (joint
/// positions are always all updated; sines and cosines only for the subset's revolute joints).
class KinematicSubset {
 public:
  /// Every joint and frame of the model.
  explicit KinematicSubset(const Model& model) {
    for (int j = 0; j < model.numJoints(); ++j)
      joints_.push_back(j);
    for (int f = 0; f < model.numFrames(); ++f)
      frames_.push_back(f);
    revolute_joints_ = model.revoluteJoints();
  }
  /// The given frames (indices into model.frames(); duplicates are fine, negative entries, the
  /// world, are skipped) and their ancestors. Throws std::out_of_range for an index past the
  /// model's frames.
  KinematicSubset(const Model& model, const std::vector<int>& frames) {
    std::vector<bool> joint_used(static_cast<std::size_t>(model.numJoints()), false);
    std::vector<bool> frame_used(static_cast<std::size_t>(model.numFrames()), false);
    for (int f : frames) {
      if (f < 0) continue;
      frame_used.at(static_cast<std::size_t>(f)) = true;
      for (int j = model.frame(f).parent_joint; j >= 0 && !joint_used[static_cast<std::size_t>(j)];
           j = model.parents()[static_cast<std::size_t>(j)])
        joint_used[static_cast<std::size_t>(j)] = true;
    }
    for (int j = 0; j < model.numJoints(); ++j)
      if (joint_used[static_cast<std::size_t>(j)]) joints_.push_back(j);
    for (int f = 0; f < model.numFrames(); ++f)
      if (frame_used[static_cast<std::size_t>(f)]) frames_.push_back(f);
    for (int j : joints_)
      if (model.jointTypes()[static_cast<std::size_t>(j)] == ElementaryJointType::Revolute)
        revolute_joints_.push_back(j);
  }
  /// Joint indices in topological order (each after its parent) and frame indices, ascending.
  const std::vector<int>& joints() const { return joints_; }
  const std::vector<int>& frames() const { return frames_; }
  /// The revolute ones among joints(): those whose sine and cosine forward kinematics computes.
  const std::vector<int>& revoluteJoints() const { return revolute_joints_; }

 private:
  std::vector<int> joints_, frames_, revolute_joints_;
};

/// Forward kinematics of the joints and frames of `subset` only (same results for those as the
/// full pass).
inline void forwardKinematics(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const KinematicSubset& subset) {
  detail::updateJointPositions(model, data, q, subset.revoluteJoints());
  for (int j : subset.joints())
    detail::updateJoint(model, data, j);
  for (int f : subset.frames())
    detail::updateFrame(model, data, f);
}

namespace detail {

/// Calls visit(u) for every elementary joint u on the path from frame `frame` to the root, and
/// for nothing else: Jacobian columns off that path are zero.
template <typename Visit>
inline void forEachJointOnPath(const Model& model, int frame, Visit&& visit) {
  const auto& parents = model.parents();
  for (int j = model.frames()[static_cast<std::size_t>(frame)].parent_joint; j >= 0;
       j = parents[static_cast<std::size_t>(j)])
    visit(static_cast<std::size_t>(j));
}

}  // namespace detail

/// The joints on a frame's path to the root (or any list of joints) with what a Jacobian column
/// needs of each, flat and in order: built once by a task, so that its hot loop reads an array
/// instead of chasing parent indices and looking up the model per joint.
class JointPath {
 public:
  struct Joint {
    std::size_t joint;  // elementary joint index (into Data's per-joint arrays)
    Eigen::Index dof;   // its Jacobian column
    double multiplier;  // mimic multiplier (1 for an ordinary joint)
    bool revolute;      // else prismatic
  };
  JointPath() = default;
  /// The path from frame `frame` to the root, frame side first.
  JointPath(const Model& model, int frame) {
    detail::forEachJointOnPath(model, frame, [&](std::size_t u) { add(model, u); });
  }
  /// The given elementary joints, in the given order.
  JointPath(const Model& model, const std::vector<int>& joints) {
    for (int j : joints)
      add(model, static_cast<std::size_t>(j));
  }
  const std::vector<Joint>& joints() const { return joints_; }
  bool empty() const { return joints_.empty(); }

  /// Elementary joint u as a path entry, read from the model.
  static Joint describe(const Model& model, std::size_t u) {
    return Joint{u, model.jointDofs()[u], model.mimicMultipliers()[u],
                 model.jointTypes()[u] == ElementaryJointType::Revolute};
  }

 private:
  void add(const Model& model, std::size_t u) { joints_.push_back(describe(model, u)); }
  std::vector<Joint> joints_;
};

namespace detail {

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

/// rows.col += scale * D * (the column of `joint` in the rotational Jacobian).
template <int R, typename Rows>
inline void addProjectedRotationColumn(const Data& data, const JointPath::Joint& joint,
                                       const Eigen::Matrix<double, R, 3>& D, double scale,
                                       Rows& rows) {
  if (joint.revolute)
    rows.template block<R, 1>(0, joint.dof) +=
        (scale * joint.multiplier) * (D * data.joint_axis[joint.joint]);
}

}  // namespace detail

/// J += scale * (world-frame translational Jacobian of the point `point`, given in frame
/// `frame`'s coordinates and fixed to it). Touches only the columns on the frame's path to the
/// root, so that differences of Jacobians (relative positions) need no temporaries.
inline void addPointJacobian(const Model& model, const Data& data, int frame,
                             const Eigen::Vector3d& point, double scale,
                             Eigen::Ref<Eigen::Matrix3Xd> J) {
  const Eigen::Vector3d p = data.frame_pose[static_cast<std::size_t>(frame)] * point;
  detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
    detail::addPointColumn(data, JointPath::describe(model, u), p, scale, J);
  });
}

/// The joints on the paths from two frames to the root, split where the paths meet: those on the
/// first path only, on the second only, and on both (toward the root). Built once, at set-up.
struct SplitPaths {
  JointPath first, second, shared;
};

inline SplitPaths splitPaths(const Model& model, int frame_a, int frame_b) {
  const std::size_t n = static_cast<std::size_t>(model.numJoints());
  std::vector<bool> on_a(n, false), on_b(n, false);
  detail::forEachJointOnPath(model, frame_a, [&](std::size_t u) { on_a[u] = true; });
  detail::forEachJointOnPath(model, frame_b, [&](std::size_t u) { on_b[u] = true; });
  std::vector<int> first, second, shared;
  for (std::size_t u = 0; u < n; ++u) {
    const int j = static_cast<int>(u);
    if (on_a[u] && on_b[u])
      shared.push_back(j);
    else if (on_a[u])
      first.push_back(j);
    else if (on_b[u])
      second.push_back(j);
  }
  return SplitPaths{JointPath(model, first), JointPath(model, second), JointPath(model, shared)};
}

/// J += J_a - J_b, the world-frame translational Jacobians of the world point p_a fixed to the
/// first frame of `paths` and p_b fixed to the second. A joint on both paths moves both points:
/// its column is a x (p_a - p_b) for a revolute joint, zero for a prismatic one, found once.
inline void addPointJacobianDifference(const Data& data, const SplitPaths& paths,
                                       const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                       Eigen::Ref<Eigen::Matrix3Xd> J) {
  for (const JointPath::Joint& joint : paths.first.joints())
    detail::addPointColumn(data, joint, p_a, 1.0, J);
  for (const JointPath::Joint& joint : paths.second.joints())
    detail::addPointColumn(data, joint, p_b, -1.0, J);
  const Eigen::Vector3d d = p_a - p_b;
  for (const JointPath::Joint& joint : paths.shared.joints())
    if (joint.revolute)
      J.col(joint.dof) += joint.multiplier * data.joint_axis[joint.joint].cross(d);
}

/// World-frame translational Jacobian (3 x nv) of the point `point` given in frame `frame`'s
/// coordinates and fixed to it. Writes every column: zero off the frame's path to the root.
inline void pointJacobian(const Model& model, const Data& data, int frame,
                          const Eigen::Vector3d& point, Eigen::Ref<Eigen::Matrix3Xd> J) {
  J.setZero();
  addPointJacobian(model, data, frame, point, 1.0, J);
}

/// rows += scale * D * J_R(frame), J_R the world-frame rotational Jacobian: the angular
/// velocity of `frame` projected on the R world directions in the rows of D, accumulated into
/// `rows` (R x nv) on the columns of the frame's path only. Tasks whose rows are components of
/// an angular velocity (the attitude tasks) write their Jacobian with it directly.
template <int R>
inline void addProjectedRotationJacobian(const Model& model, const Data& data, int frame,
                                         const Eigen::Matrix<double, R, 3>& D, double scale,
                                         Eigen::Ref<Eigen::MatrixXd> rows) {
  detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
    detail::addProjectedRotationColumn(data, JointPath::describe(model, u), D, scale, rows);
  });
}

/// addProjectedRotationJacobian over a prepared path (the same sum, without the model).
template <int R>
inline void addProjectedRotationJacobian(const Data& data, const JointPath& path,
                                         const Eigen::Matrix<double, R, 3>& D, double scale,
                                         Eigen::Ref<Eigen::MatrixXd> rows) {
  for (const JointPath::Joint& joint : path.joints())
    detail::addProjectedRotationColumn(data, joint, D, scale, rows);
}

/// World-frame rotational Jacobian (3 x nv) of frame `frame`: its angular velocity is J * qdot.
inline void rotationJacobian(const Model& model, const Data& data, int frame,
                             Eigen::Ref<Eigen::Matrix3Xd> J) {
  J.setZero();
  detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
    if (model.jointTypes()[u] == ElementaryJointType::Revolute)
      J.col(model.jointDofs()[u]) += model.mimicMultipliers()[u] * data.joint_axis[u];
  });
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
