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

/// An elementary joint moves along or about one axis and has one velocity coordinate (one
/// Jacobian column). URDF planar joints are expanded into chains of elementary joints and a
/// floating joint into six, whose axes are the base frame's own (see docs/model.md); fixed joints
/// are folded into placements.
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
  // 0..5 for the six elementary joints of a floating joint (translation along the base frame's
  // x, y, z, rotation about its x, y, z), whose pose is the base pose; -1 for every other joint.
  int floating_axis = -1;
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

  /// Number of position coordinates (the size of q) and of velocity coordinates (of q-dot, of a
  /// gradient, the columns of a Jacobian). A floating joint has 7 of the first (x, y, z, qx, qy,
  /// qz, qw) and 6 of the second, so that nq = nv + the number of floating joints.
  int nq() const { return static_cast<int>(dof_names_.size()); }
  int nv() const { return static_cast<int>(velocity_names_.size()); }
  int numJoints() const { return static_cast<int>(joint_names_.size()); }
  int numFrames() const { return static_cast<int>(frames_.size()); }

  // Per elementary joint j, in topological order (parent(j) < j).
  const std::vector<int>& parents() const { return parents_; }
  const std::vector<ElementaryJointType>& jointTypes() const { return joint_types_; }
  const std::vector<Eigen::Isometry3d>& placements() const { return placements_; }
  const std::vector<Eigen::Vector3d>& axes() const { return axes_; }
  /// The velocity coordinate (Jacobian column) of joint j.
  const std::vector<int>& jointDofs() const { return joint_dofs_; }
  /// The position coordinate that drives joint j: its position is multiplier * q[index] + offset.
  /// For the six joints of a floating joint it is the index of the base's x (the base pose is
  /// read from q[index .. index + 7) as a whole; their joint positions are not used).
  const std::vector<int>& jointPositionIndices() const { return joint_position_indices_; }
  /// The first elementary joint of every floating joint (the other five follow it), ascending.
  const std::vector<int>& floatingJoints() const { return floating_joints_; }
  const std::vector<double>& mimicMultipliers() const { return mimic_multipliers_; }
  const std::vector<double>& mimicOffsets() const { return mimic_offsets_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::vector<JointShortcut>& jointShortcuts() const { return joint_shortcuts_; }
  /// The revolute elementary joints, ascending: the ones whose sine and cosine kinematics needs.
  const std::vector<int>& revoluteJoints() const { return revolute_joints_; }

  // Per position coordinate (size nq). A floating joint's are unbounded, with zero points 0 (qw 1).
  const std::vector<std::string>& dofNames() const { return dof_names_; }
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  /// The joint-limit cost's zero point q0 per coordinate (default: middle of the range).
  const Eigen::VectorXd& zeroPoints() const { return zero_points_; }
  /// False for continuous joints (and for coordinates of a floating base), which have no limits.
  const std::vector<bool>& bounded() const { return bounded_; }
  /// The velocity coordinate of each position coordinate; -1 for those of a floating joint.
  const std::vector<int>& velocityIndexOfPosition() const { return velocity_of_position_; }

  // Per velocity coordinate (size nv).
  /// For a coordinate of a revolute, continuous or prismatic joint its dofNames() entry; a floating
  /// joint's are "<joint>_vx", "_vy", "_vz" (linear) and "_wx", "_wy", "_wz" (angular velocity),
  /// both in the base frame.
  const std::vector<std::string>& velocityNames() const { return velocity_names_; }
  const Eigen::VectorXd& velocityLimits() const { return velocity_limits_; }
  /// The position coordinate of each velocity coordinate; -1 for those of a floating joint.
  const std::vector<int>& positionIndexOfVelocity() const { return position_of_velocity_; }
  /// The position limits seen from the velocity side: for velocity coordinate i, the limits of
  /// its position coordinate, or (-inf, inf) and unbounded for a floating joint's.
  bool velocityBounded(int i) const {
    const int p = position_of_velocity_[static_cast<std::size_t>(i)];
    return p >= 0 && bounded_[static_cast<std::size_t>(p)];
  }
  double lowerLimitOfVelocity(int i) const;
  double upperLimitOfVelocity(int i) const;
  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<FrameShortcut>& frameShortcuts() const { return frame_shortcuts_; }
  const Frame& frame(int index) const { return frames_.at(static_cast<std::size_t>(index)); }
  std::vector<std::string> frameNames() const;

  /// Name look-ups; unknown names throw ModelError naming the nearest existing ones.
  int frameIndex(std::string_view name) const;
  /// The position coordinate (index into q) of that name.
  int dofIndex(std::string_view name) const;
  /// The velocity coordinate (index into q-dot, Jacobian column) of a velocityNames() entry; a
  /// position name of a revolute, continuous or prismatic joint is accepted too.
  int velocityIndex(std::string_view name) const;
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
  std::vector<int> joint_position_indices_;
  std::vector<int> floating_joints_;
  std::vector<double> mimic_multipliers_;
  std::vector<double> mimic_offsets_;
  std::vector<std::string> joint_names_;
  std::vector<JointShortcut> joint_shortcuts_;
  std::vector<int> revolute_joints_;
  std::vector<std::string> dof_names_;
  std::vector<std::string> velocity_names_;
  std::vector<int> velocity_of_position_, position_of_velocity_;
  Eigen::VectorXd lower_, upper_, velocity_limits_, zero_points_;
  std::vector<bool> bounded_;
  std::vector<Frame> frames_;
  std::vector<FrameShortcut> frame_shortcuts_;
};

}  // namespace wbik
