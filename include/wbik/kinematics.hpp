#pragma once
// Forward kinematics and world-frame Jacobians, as free functions over (model, data, q).
// Nothing here allocates: every output is caller-owned storage.
//
// Misuse is refused, never written out of bounds: the functions that fill caller storage return
// false and write nothing when `data` was built for another model, q has the wrong size, an
// output has too few columns or a frame index is outside [-1, numFrames()) (-1 is the world, as
// the tasks' referenceFrame() returns it; its Jacobians are zero). These are a few integer
// compares per call.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/detail/compiler.hpp"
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

}  // namespace detail

/// True when `frame` is a frame of `model` or -1, the world.
inline bool isFrameOrWorld(const Model& model, int frame) {
  return frame >= -1 && frame < model.numFrames();
}

/// World poses of every joint frame and every frame, and world joint axes: one forward pass.
/// Only the rotation and translation blocks of the poses in `data` are written; Data keeps their
/// last rows at (0 0 0 1). False, with nothing written, when `q` does not have model.nq()
/// entries or `data` is of another model.
inline bool forwardKinematics(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!data.isFor(model) || q.size() != model.nq()) return false;
  detail::updateJointPositions(model, data, q, model.revoluteJoints());
  for (int j = 0; j < model.numJoints(); ++j)
    detail::updateJointFromQ(model, data, q, j);
  for (int f = 0; f < model.numFrames(); ++f)
    detail::updateFrame(model, data, f);
  return true;
}

/// Some frames and every joint on their paths to the root, in topological order: what a set of
/// tasks reads. Forward kinematics over a subset leaves every other pose in Data untouched (joint
/// positions are always all updated; sines and cosines only for the subset's revolute joints).
class KinematicSubset {
 public:
  /// Every joint and frame of the model.
  explicit KinematicSubset(const Model& model) : model_id_(model.id()) {
    for (int j = 0; j < model.numJoints(); ++j)
      joints_.push_back(j);
    for (int f = 0; f < model.numFrames(); ++f)
      frames_.push_back(f);
    revolute_joints_ = model.revoluteJoints();
  }
  /// The given frames (indices into model.frames(); duplicates are fine, negative entries, the
  /// world, are skipped) and their ancestors. Throws std::out_of_range naming the index for one
  /// past the model's frames (e.g. a task built for another model).
  KinematicSubset(const Model& model, const std::vector<int>& frames) : model_id_(model.id()) {
    std::vector<bool> joint_used(static_cast<std::size_t>(model.numJoints()), false);
    std::vector<bool> frame_used(static_cast<std::size_t>(model.numFrames()), false);
    for (int f : frames) {
      if (f < 0) continue;
      if (f >= model.numFrames())
        throw std::out_of_range("KinematicSubset: frame index " + std::to_string(f) +
                                " is not a frame of the model (it has " +
                                std::to_string(model.numFrames()) + ")");
      frame_used[static_cast<std::size_t>(f)] = true;
      for (int j = model.frame(f).parent_joint; j >= 0 && !joint_used[static_cast<std::size_t>(j)];
           j = model.parents()[static_cast<std::size_t>(j)])
        joint_used[static_cast<std::size_t>(j)] = true;
    }
    for (int j = 0; j < model.numJoints(); ++j)
      if (joint_used[static_cast<std::size_t>(j)]) joints_.push_back(j);
    for (int f = 0; f < model.numFrames(); ++f)
      if (frame_used[static_cast<std::size_t>(f)]) frames_.push_back(f);
    for (int j : joints_)
      if (model.jointTypes()[static_cast<std::size_t>(j)] == ElementaryJointType::Revolute &&
          model.jointShortcuts()[static_cast<std::size_t>(j)].floating_axis < 0)
        revolute_joints_.push_back(j);
  }
  /// Joint indices in topological order (each after its parent) and frame indices, ascending.
  const std::vector<int>& joints() const { return joints_; }
  const std::vector<int>& frames() const { return frames_; }
  /// The revolute ones among joints(): those whose sine and cosine forward kinematics computes.
  const std::vector<int>& revoluteJoints() const { return revolute_joints_; }
  /// Model::id() of the model the subset was built for.
  std::uint64_t modelId() const { return model_id_; }

 private:
  std::vector<int> joints_, frames_, revolute_joints_;
  std::uint64_t model_id_;
};

/// Forward kinematics of the joints and frames of `subset` only (same results for those as the
/// full pass). False, with nothing written, for a wrong-size q or a data or subset of another
/// model.
inline bool forwardKinematics(const Model& model, Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q,
                              const KinematicSubset& subset) {
  if (!data.isFor(model) || subset.modelId() != model.id() || q.size() != model.nq()) return false;
  detail::updateJointPositions(model, data, q, subset.revoluteJoints());
  for (int j : subset.joints())
    detail::updateJointFromQ(model, data, q, j);
  for (int f : subset.frames())
    detail::updateFrame(model, data, f);
  return true;
}

namespace detail {

/// Calls visit(u) for every elementary joint u on the path from frame `frame` to the root, and
/// for nothing else: Jacobian columns off that path are zero. Frame -1 (the world) has none.
template <typename Visit>
inline void forEachJointOnPath(const Model& model, int frame, Visit&& visit) {
  if (frame < 0) return;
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
  /// The path from frame `frame` to the root, frame side first (empty for -1, the world).
  /// Throws std::out_of_range for an index that is not a frame of `model`.
  JointPath(const Model& model, int frame) : model_id_(model.id()) {
    if (!isFrameOrWorld(model, frame))
      throw std::out_of_range("JointPath: frame index " + std::to_string(frame) +
                              " is not a frame of the model");
    detail::forEachJointOnPath(model, frame, [&](std::size_t u) { add(model, u); });
  }
  /// The given elementary joints, in the given order. Throws std::out_of_range for an index that
  /// is not a joint of `model`.
  JointPath(const Model& model, const std::vector<int>& joints) : model_id_(model.id()) {
    for (int j : joints) {
      if (j < 0 || j >= model.numJoints())
        throw std::out_of_range("JointPath: joint index " + std::to_string(j) +
                                " is not a joint of the model");
      add(model, static_cast<std::size_t>(j));
    }
  }
  const std::vector<Joint>& joints() const { return joints_; }
  bool empty() const { return joints_.empty(); }
  /// Model::id() of the model it was built for (0 for an empty default path, which fits any).
  std::uint64_t modelId() const { return model_id_; }
  /// Columns a Jacobian must have to take this path's columns: the largest coordinate + 1.
  Eigen::Index requiredColumns() const { return required_columns_; }
  /// True when the path can be applied to `data` and to an output with `columns` columns.
  bool fits(const Data& data, Eigen::Index columns) const {
    return (model_id_ == 0 || model_id_ == data.modelId()) && columns >= required_columns_;
  }

  /// Elementary joint u as a path entry, read from the model.
  static Joint describe(const Model& model, std::size_t u) {
    return Joint{u, model.jointDofs()[u], model.mimicMultipliers()[u],
                 model.jointTypes()[u] == ElementaryJointType::Revolute};
  }

 private:
  void add(const Model& model, std::size_t u) {
    joints_.push_back(describe(model, u));
    required_columns_ = std::max(required_columns_, joints_.back().dof + 1);
  }
  std::vector<Joint> joints_;
  std::uint64_t model_id_ = 0;
  Eigen::Index required_columns_ = 0;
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

namespace detail {

/// The checks every Jacobian function makes before it writes: data of this model, a frame (or
/// the world) of it, nv columns.
inline bool jacobianArgumentsValid(const Model& model, const Data& data, int frame,
                                   Eigen::Index columns) {
  return data.isFor(model) && isFrameOrWorld(model, frame) && columns == model.nv();
}

}  // namespace detail

namespace detail {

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

}  // namespace detail

/// J += scale * (world-frame translational Jacobian of the point `point`, given in frame
/// `frame`'s coordinates and fixed to it). Touches only the columns on the frame's path to the
/// root, so that differences of Jacobians (relative positions) need no temporaries. False (J
/// untouched) on misuse, see the top of this file.
inline bool addPointJacobian(const Model& model, const Data& data, int frame,
                             const Eigen::Vector3d& point, double scale,
                             Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  detail::addPointJacobianUnchecked(model, data, frame, point, scale, J);
  return true;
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
/// False (J untouched) when the paths are of another model than `data` or J has too few columns.
inline bool addPointJacobianDifference(const Data& data, const SplitPaths& paths,
                                       const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                       Eigen::Ref<Eigen::Matrix3Xd> J) {
  const Eigen::Index n = J.cols();
  if (!paths.first.fits(data, n) || !paths.second.fits(data, n) || !paths.shared.fits(data, n))
    return false;
  for (const JointPath::Joint& joint : paths.first.joints())
    detail::addPointColumn(data, joint, p_a, 1.0, J);
  for (const JointPath::Joint& joint : paths.second.joints())
    detail::addPointColumn(data, joint, p_b, -1.0, J);
  const Eigen::Vector3d d = p_a - p_b;
  for (const JointPath::Joint& joint : paths.shared.joints())
    if (joint.revolute)
      J.col(joint.dof) += joint.multiplier * data.joint_axis[joint.joint].cross(d);
  return true;
}

/// World-frame translational Jacobian (3 x nv) of the point `point` given in frame `frame`'s
/// coordinates and fixed to it. Writes every column: zero off the frame's path to the root.
/// False (J untouched) on misuse.
inline bool pointJacobian(const Model& model, const Data& data, int frame,
                          const Eigen::Vector3d& point, Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  J.setZero();
  detail::addPointJacobianUnchecked(model, data, frame, point, 1.0, J);
  return true;
}

/// rows += scale * D * J_R(frame), J_R the world-frame rotational Jacobian: the angular
/// velocity of `frame` projected on the R world directions in the rows of D, accumulated into
/// `rows` (R x nv) on the columns of the frame's path only. Tasks whose rows are components of
/// an angular velocity (the attitude tasks) write their Jacobian with it directly. False (rows
/// untouched) on misuse or when `rows` has fewer than R rows.
template <int R>
inline bool addProjectedRotationJacobian(const Model& model, const Data& data, int frame,
                                         const Eigen::Matrix<double, R, 3>& D, double scale,
                                         Eigen::Ref<Eigen::MatrixXd> rows) {
  if (!detail::jacobianArgumentsValid(model, data, frame, rows.cols()) || rows.rows() < R)
    return false;
  detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
    detail::addProjectedRotationColumn(data, JointPath::describe(model, u), D, scale, rows);
  });
  return true;
}

/// addProjectedRotationJacobian over a prepared path (the same sum, without the model). False
/// (rows untouched) for a path of another model or too small an output.
template <int R>
inline bool addProjectedRotationJacobian(const Data& data, const JointPath& path,
                                         const Eigen::Matrix<double, R, 3>& D, double scale,
                                         Eigen::Ref<Eigen::MatrixXd> rows) {
  if (!path.fits(data, rows.cols()) || rows.rows() < R) return false;
  for (const JointPath::Joint& joint : path.joints())
    detail::addProjectedRotationColumn(data, joint, D, scale, rows);
  return true;
}

/// World-frame rotational Jacobian (3 x nv) of frame `frame`: its angular velocity is J * qdot.
/// False (J untouched) on misuse.
inline bool rotationJacobian(const Model& model, const Data& data, int frame,
                             Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  J.setZero();
  detail::addRotationJacobianUnchecked(model, data, frame, J);
  return true;
}

/// World-frame 6 x nv Jacobian of frame `frame`'s origin: rows 0-2 linear, rows 3-5 angular.
/// False (J untouched) on misuse.
inline bool frameJacobian(const Model& model, const Data& data, int frame,
                          Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  // A model without coordinates: nothing to write (a block of an empty J would offset a null
  // pointer).
  if (J.cols() == 0) return true;
  J.setZero();
  detail::addPointJacobianUnchecked(model, data, frame, Eigen::Vector3d::Zero(), 1.0,
                                    J.topRows<3>());
  detail::addRotationJacobianUnchecked(model, data, frame, J.bottomRows<3>());
  return true;
}

/// Re-expresses a world-frame 3-row Jacobian in a frame with world orientation R: J <- R^T J.
inline void expressInFrame(const Eigen::Matrix3d& R, Eigen::Ref<Eigen::Matrix3Xd> J) {
  for (Eigen::Index c = 0; c < J.cols(); ++c)
    J.col(c) = R.transpose() * J.col(c).eval();
}

namespace detail {

// Out of line, so that the check in framePoint stays two compares in the caller.
[[noreturn]] WBIK_NOINLINE inline void throwNotAFrame(int frame, std::size_t frames) {
  throw std::out_of_range("framePoint: frame index " + std::to_string(frame) +
                          " is neither -1 (the world) nor one of the " + std::to_string(frames) +
                          " frames");
}

}  // namespace detail

/// World position of a point given in frame `frame`'s coordinates; frame -1 is the world (the
/// point itself). Throws std::out_of_range for any other index outside data's frames.
inline Eigen::Vector3d framePoint(const Data& data, int frame, const Eigen::Vector3d& point) {
  if (static_cast<std::size_t>(frame) < data.frame_pose.size())
    return data.frame_pose[static_cast<std::size_t>(frame)] * point;
  if (frame == -1) return point;
  detail::throwNotAFrame(frame, data.frame_pose.size());
}

}  // namespace wbik
