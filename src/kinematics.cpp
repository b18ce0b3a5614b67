#include "wbik/kinematics.hpp"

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
#include "wbik/detail/kinematics.hpp"
#include "wbik/detail/sincos.hpp"
#include "wbik/model.hpp"

namespace wbik {

Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  return detail::rodrigues(axis, std::sin(angle), std::cos(angle));
}

bool forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!data.isFor(model) || q.size() != model.nq()) return false;
  detail::updateJointPositions(model, data, q, model.revoluteJoints());
  for (int j = 0; j < model.numJoints(); ++j)
    detail::updateJointFromQ(model, data, q, j);
  for (int f = 0; f < model.numFrames(); ++f)
    detail::updateFrame(model, data, f);
  return true;
}

KinematicSubset::KinematicSubset(const Model& model) : model_id_(model.id()) {
  for (int j = 0; j < model.numJoints(); ++j)
    joints_.push_back(j);
  for (int f = 0; f < model.numFrames(); ++f)
    frames_.push_back(f);
  revolute_joints_ = model.revoluteJoints();
}

KinematicSubset::KinematicSubset(const Model& model, const std::vector<int>& frames)
    : model_id_(model.id()) {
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

bool forwardKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const KinematicSubset& subset) {
  if (!data.isFor(model) || subset.modelId() != model.id() || q.size() != model.nq()) return false;
  detail::updateJointPositions(model, data, q, subset.revoluteJoints());
  for (int j : subset.joints())
    detail::updateJointFromQ(model, data, q, j);
  for (int f : subset.frames())
    detail::updateFrame(model, data, f);
  return true;
}

JointPath::JointPath(const Model& model, int frame) : model_id_(model.id()) {
  if (!isFrameOrWorld(model, frame))
    throw std::out_of_range("JointPath: frame index " + std::to_string(frame) +
                            " is not a frame of the model");
  detail::forEachJointOnPath(model, frame, [&](std::size_t u) { add(model, u); });
}

JointPath::JointPath(const Model& model, const std::vector<int>& joints) : model_id_(model.id()) {
  for (int j : joints) {
    if (j < 0 || j >= model.numJoints())
      throw std::out_of_range("JointPath: joint index " + std::to_string(j) +
                              " is not a joint of the model");
    add(model, static_cast<std::size_t>(j));
  }
}

bool JointPath::fits(const Data& data, Eigen::Index columns) const {
  return (model_id_ == 0 || model_id_ == data.modelId()) && columns >= required_columns_;
}

JointPath::Joint JointPath::describe(const Model& model, std::size_t u) {
  return Joint{u, model.jointDofs()[u], model.mimicMultipliers()[u],
               model.jointTypes()[u] == ElementaryJointType::Revolute};
}

void JointPath::add(const Model& model, std::size_t u) {
  joints_.push_back(describe(model, u));
  required_columns_ = std::max(required_columns_, joints_.back().dof + 1);
}

bool addPointJacobian(const Model& model, const Data& data, int frame, const Eigen::Vector3d& point,
                      double scale, Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  detail::addPointJacobianUnchecked(model, data, frame, point, scale, J);
  return true;
}

SplitPaths splitPaths(const Model& model, int frame_a, int frame_b) {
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

bool addPointJacobianDifference(const Data& data, const SplitPaths& paths,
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

bool pointJacobian(const Model& model, const Data& data, int frame, const Eigen::Vector3d& point,
                   Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  J.setZero();
  detail::addPointJacobianUnchecked(model, data, frame, point, 1.0, J);
  return true;
}

bool rotationJacobian(const Model& model, const Data& data, int frame,
                      Eigen::Ref<Eigen::Matrix3Xd> J) {
  if (!detail::jacobianArgumentsValid(model, data, frame, J.cols())) return false;
  J.setZero();
  detail::addRotationJacobianUnchecked(model, data, frame, J);
  return true;
}

bool frameJacobian(const Model& model, const Data& data, int frame,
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

void expressInFrame(const Eigen::Matrix3d& R, Eigen::Ref<Eigen::Matrix3Xd> J) {
  for (Eigen::Index c = 0; c < J.cols(); ++c)
    J.col(c) = R.transpose() * J.col(c).eval();
}

Eigen::Vector3d framePoint(const Data& data, int frame, const Eigen::Vector3d& point) {
  if (static_cast<std::size_t>(frame) < data.frame_pose.size())
    return data.frame_pose[static_cast<std::size_t>(frame)] * point;
  if (frame == -1) return point;
  detail::throwNotAFrame(frame, data.frame_pose.size());
}

}  // namespace wbik
