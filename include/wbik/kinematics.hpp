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
#include "wbik/model.hpp"

namespace wbik {

/// Rotation by `angle` about the unit vector `axis` (Rodrigues), one sincos.
Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle);

/// True when `frame` is a frame of `model` or -1, the world.
inline bool isFrameOrWorld(const Model& model, int frame) {
  return frame >= -1 && frame < model.numFrames();
}

/// World poses of every joint frame and every frame, and world joint axes: one forward pass.
/// Only the rotation and translation blocks of the poses in `data` are written; Data keeps their
/// last rows at (0 0 0 1). False, with nothing written, when `q` does not have model.nq()
/// entries or `data` is of another model.
bool forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Some frames and every joint on their paths to the root, in topological order: what a set of
/// tasks reads. Forward kinematics over a subset leaves every other pose in Data untouched (joint
/// positions are always all updated; sines and cosines only for the subset's revolute joints).
class KinematicSubset {
 public:
  /// Every joint and frame of the model.
  explicit KinematicSubset(const Model& model);
  /// The given frames (indices into model.frames(); duplicates are fine, negative entries, the
  /// world, are skipped) and their ancestors. Throws std::out_of_range naming the index for one
  /// past the model's frames (e.g. a task built for another model).
  KinematicSubset(const Model& model, const std::vector<int>& frames);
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
bool forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const KinematicSubset& subset);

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
  JointPath(const Model& model, int frame);
  /// The given elementary joints, in the given order. Throws std::out_of_range for an index that
  /// is not a joint of `model`.
  JointPath(const Model& model, const std::vector<int>& joints);
  const std::vector<Joint>& joints() const { return joints_; }
  bool empty() const { return joints_.empty(); }
  /// Model::id() of the model it was built for (0 for an empty default path, which fits any).
  std::uint64_t modelId() const { return model_id_; }
  /// Columns a Jacobian must have to take this path's columns: the largest coordinate + 1.
  Eigen::Index requiredColumns() const { return required_columns_; }
  /// True when the path can be applied to `data` and to an output with `columns` columns.
  bool fits(const Data& data, Eigen::Index columns) const;

  /// Elementary joint u as a path entry, read from the model.
  static Joint describe(const Model& model, std::size_t u);

 private:
  void add(const Model& model, std::size_t u);
  std::vector<Joint> joints_;
  std::uint64_t model_id_ = 0;
  Eigen::Index required_columns_ = 0;
};

namespace detail {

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

/// J += scale * (world-frame translational Jacobian of the point `point`, given in frame
/// `frame`'s coordinates and fixed to it). Touches only the columns on the frame's path to the
/// root, so that differences of Jacobians (relative positions) need no temporaries. False (J
/// untouched) on misuse, see the top of this file.
bool addPointJacobian(const Model& model, const Data& data, int frame, const Eigen::Vector3d& point,
                      double scale, Eigen::Ref<Eigen::Matrix3Xd> J);

/// The joints on the paths from two frames to the root, split where the paths meet: those on the
/// first path only, on the second only, and on both (toward the root). Built once, at set-up.
struct SplitPaths {
  JointPath first, second, shared;
};

SplitPaths splitPaths(const Model& model, int frame_a, int frame_b);

/// J += J_a - J_b, the world-frame translational Jacobians of the world point p_a fixed to the
/// first frame of `paths` and p_b fixed to the second. A joint on both paths moves both points:
/// its column is a x (p_a - p_b) for a revolute joint, zero for a prismatic one, found once.
/// False (J untouched) when the paths are of another model than `data` or J has too few columns.
bool addPointJacobianDifference(const Data& data, const SplitPaths& paths,
                                const Eigen::Vector3d& p_a, const Eigen::Vector3d& p_b,
                                Eigen::Ref<Eigen::Matrix3Xd> J);

/// World-frame translational Jacobian (3 x nv) of the point `point` given in frame `frame`'s
/// coordinates and fixed to it. Writes every column: zero off the frame's path to the root.
/// False (J untouched) on misuse.
bool pointJacobian(const Model& model, const Data& data, int frame, const Eigen::Vector3d& point,
                   Eigen::Ref<Eigen::Matrix3Xd> J);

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
bool rotationJacobian(const Model& model, const Data& data, int frame,
                      Eigen::Ref<Eigen::Matrix3Xd> J);

/// World-frame 6 x nv Jacobian of frame `frame`'s origin: rows 0-2 linear, rows 3-5 angular.
/// False (J untouched) on misuse.
bool frameJacobian(const Model& model, const Data& data, int frame,
                   Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J);

/// Re-expresses a world-frame 3-row Jacobian in a frame with world orientation R: J <- R^T J.
void expressInFrame(const Eigen::Matrix3d& R, Eigen::Ref<Eigen::Matrix3Xd> J);

/// World position of a point given in frame `frame`'s coordinates; frame -1 is the world (the
/// point itself). Throws std::out_of_range for any other index outside data's frames.
Eigen::Vector3d framePoint(const Data& data, int frame, const Eigen::Vector3d& point);

}  // namespace wbik
