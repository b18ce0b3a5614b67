#pragma once
// Per-call buffers of the kinematics, sized once for a model so that nothing allocates later.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "wbik/model.hpp"

namespace wbik {

struct Data {
  explicit Data(const Model& model);

  /// The Model::id() of the model the buffers are sized for. Solver::step and the kinematics
  /// functions refuse a Data of another model (their sizes need not match).
  std::uint64_t modelId() const { return model_id_; }
  /// True when the buffers fit `model`: built for it (or a copy of it).
  bool isFor(const Model& model) const { return model_id_ == model.id(); }

  /// Position of every elementary joint, mimic joints included (multiplier * q + offset).
  Eigen::VectorXd joint_position;
  /// sin and cos of joint_position for the revolute joints forward kinematics updated; prismatic
  /// joints keep 0 and 1.
  Eigen::VectorXd joint_sin, joint_cos;
  /// World pose of every elementary joint's frame, after the joint's own motion.
  std::vector<Eigen::Isometry3d> joint_pose;
  /// World direction of every elementary joint's axis.
  std::vector<Eigen::Vector3d> joint_axis;
  /// World pose of every frame (links and user frames).
  std::vector<Eigen::Isometry3d> frame_pose;

 private:
  std::uint64_t model_id_;
};

}  // namespace wbik
