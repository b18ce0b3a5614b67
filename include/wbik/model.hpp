#pragma once
// The immutable kinematic model: joints in topological order with a parent-index array, so that
// forward kinematics is a single forward loop. Build one with ModelBuilder or loadUrdfFile().

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/model_spec.hpp"

namespace wbik {

/// An elementary joint has exactly one coordinate. URDF floating and planar joints are expanded
/// into chains of elementary joints (see docs/model.md); fixed joints are folded into placements.
enum class ElementaryJointType { Revolute, Prismatic };

/// What a frame stands for: a URDF link (with its inertial data) or a user-defined point.
enum class FrameType { Body, Operational };

/// What forward kinematics may skip for one elementary joint, read off its placement and axis
/// once when the model is built. Exact tests: every shortcut gives the full computation's result.
struct JointShortcut {
  int axis_index = -1;             // k when the axis is exactly +e_k or -e_k, else -1
  bool negative_axis = false;      // the axis is -e_k
  bool identity_rotation = false;  // the placement's rotation is exactly the identity
  bool zero_offset = false;        // the placement's translation is exactly zero
};

/// What forward kinematics may skip for one frame, read off its placement once when the model is
/// built (exact tests, as for joints).
struct FrameShortcut {
  bool identity_rotation = false;  // the placement's rotation is exactly the identity
  bool zero_offset = false;        // the placement's translation is exactly zero
};

struct Frame {
  std::string name;
  int parent_joint = -1;  // elementary joint it moves with; -1: world
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  // in the parent joint's frame
  FrameType type = FrameType::Body;
  double mass = 0.0;                                         // Body frames only
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // in this frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, this frame's axes
};

class Model {
 public:
  /// An empty model (no joints, only the world frame). Use ModelBuilder to make real ones.
  Model();
  /// A copy is the same immutable model and keeps its id(), so that Data, tasks and costs built
  /// for one work with the other. The target of a move takes the id; the emptied source gets a
  /// fresh one, so that objects built for the original are foreign to it.
  Model(const Model&) = default;
  Model& operator=(const Model&) = default;
  Model(Model&& other);
  Model& operator=(Model&& other);

  /// Identifies this model in the process: every construction draws a new value from a global
  /// counter (never 0). Data, KinematicSubset, tasks and costs remember the id of the model they
  /// were built for; Solver and the kinematics functions compare it, so that an object of another
  /// model is reported instead of indexing out of bounds.
  std::uint64_t id() const { return id_; }

  /// Number of position coordinates and of velocity coordinates (equal: Euler-angle floating base).
  int nq() const { return static_cast<int>(dof_names_.size()); }
  int nv() const { return nq(); }
  int numJoints() const { return static_cast<int>(joint_names_.size()); }
  int numFrames() const { return static_cast<int>(frames_.size()); }

  // Per elementary joint j, in topological order (parent(j) < j).
  const std::vector<int>& parents() const { return parents_; }
  const std::vector<ElementaryJointType>& jointTypes() const { return joint_types_; }
  const std::vector<Eigen::Isometry3d>& placements() const { return placements_; }
  const std::vector<Eigen::Vector3d>& axes() const { return axes_; }
  /// The coordinate that drives joint j; the joint's position is multiplier * q[dof] + offset.
  const std::vector<int>& jointDofs() const { return joint_dofs_; }
  const std::vector<double>& mimicMultipliers() const { return mimic_multipliers_; }
  const std::vector<double>& mimicOffsets() const { return mimic_offsets_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::vector<JointShortcut>& jointShortcuts() const { return joint_shortcuts_; }
  /// The revolute elementary joints, ascending: the ones whose sine and cosine kinematics needs.
  const std::vector<int>& revoluteJoints() const { return revolute_joints_; }

  // Per coordinate (size nq).
  const std::vector<std::string>& dofNames() const { return dof_names_; }
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_limits_; }
  /// The joint-limit cost's zero point q0 per coordinate (default: middle of the range).
  const Eigen::VectorXd& zeroPoints() const { return zero_points_; }
  /// False for continuous joints (and for coordinates of a floating base), which have no limits.
  const std::vector<bool>& bounded() const { return bounded_; }

  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<FrameShortcut>& frameShortcuts() const { return frame_shortcuts_; }
  const Frame& frame(int index) const { return frames_.at(static_cast<std::size_t>(index)); }
  std::vector<std::string> frameNames() const;

  /// Name look-ups; unknown names throw ModelError naming the nearest existing ones.
  int frameIndex(std::string_view name) const;
  int dofIndex(std::string_view name) const;
  int jointIndex(std::string_view name) const;
  bool hasFrame(std::string_view name) const;
  bool hasDof(std::string_view name) const;

  /// Total mass of all Body frames.
  double totalMass() const;

  /// The description this model was built from (ModelBuilder(model) starts from it).
  const ModelSpec& spec() const { return spec_; }
  /// The root link's name.
  const std::string& rootName() const { return frames_.front().name; }

 private:
  friend class ModelBuilder;
  static std::uint64_t nextId();
  static Frame worldFrame();
  void moveFrom(Model& other);
  std::uint64_t id_;
  ModelSpec spec_;
  std::vector<int> parents_;
  std::vector<ElementaryJointType> joint_types_;
  std::vector<Eigen::Isometry3d> placements_;
  std::vector<Eigen::Vector3d> axes_;
  std::vector<int> joint_dofs_;
  std::vector<double> mimic_multipliers_;
  std::vector<double> mimic_offsets_;
  std::vector<std::string> joint_names_;
  std::vector<JointShortcut> joint_shortcuts_;
  std::vector<int> revolute_joints_;
  std::vector<std::string> dof_names_;
  Eigen::VectorXd lower_, upper_, velocity_limits_, zero_points_;
  std::vector<bool> bounded_;
  std::vector<Frame> frames_;
  std::vector<FrameShortcut> frame_shortcuts_;
};

}  // namespace wbik
