#pragma once
// The same URDF read by kdl_parser, and wbik configurations translated into KDL joint arrays
// before timing starts (each library is handed its own native input).
//
// KDL numbers its joints in its own tree order, so they are matched to wbik coordinates by name;
// a wbik Jacobian column is the KDL column of the same joint. Only models without floating,
// planar or mimic joints are compared (KDL knows none of them), which asimo21 satisfies.

#include <urdf_parser/urdf_parser.h>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.hpp"

namespace wbik_bench {

/// kdl_parser on the URDF file.
inline KDL::Tree kdlTree(const std::string& urdf_path) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromFile(urdf_path, tree)) fail("kdl_parser cannot read " + urdf_path);
  return tree;
}

/// kdl_parser on the URDF file, with every joint origin replaced by the one `model` was built
/// with: for models that were edited after loading (the pouring scenario moves the bottle).
inline KDL::Tree kdlTree(const std::string& urdf_path, const wbik::Model& model) {
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(urdf_path);
  if (!urdf_model) fail("urdfdom cannot read " + urdf_path);
  for (const wbik::JointSpec& spec : model.spec().joints) {
    const auto found = urdf_model->joints_.find(spec.name);
    if (found == urdf_model->joints_.end()) fail("joint " + spec.name + " is not in " + urdf_path);
    urdf::Pose& origin = found->second->parent_to_joint_origin_transform;
    const Eigen::Vector3d& p = spec.origin.translation();
    const Eigen::Quaterniond r(spec.origin.linear());
    origin.position = urdf::Vector3(p.x(), p.y(), p.z());
    origin.rotation.setFromQuaternion(r.x(), r.y(), r.z(), r.w());
  }
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*urdf_model, tree))
    fail("kdl_parser cannot convert " + urdf_path);
  return tree;
}

struct KdlRobot {
  KDL::Tree tree;
  /// Per KDL joint number: the wbik coordinate of the joint with the same name.
  std::vector<int> dof_of_joint;

  KdlRobot(const wbik::Model& model, KDL::Tree kdl_tree) : tree(std::move(kdl_tree)) {
    for (const wbik::JointSpec& joint : model.spec().joints)
      if (joint.mimic || joint.type == wbik::JointType::Floating ||
          joint.type == wbik::JointType::Planar)
        fail("the KDL comparison needs a model without floating, planar and mimic joints");
    if (static_cast<int>(tree.getNrOfJoints()) != model.nv())
      fail("KDL and wbik count different numbers of joints");
    dof_of_joint.assign(tree.getNrOfJoints(), -1);
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
      if (joint.getType() == KDL::Joint::Fixed) continue;
      dof_of_joint[GetTreeElementQNr(element)] = model.dofIndex(joint.getName());
    }
  }

  int numJoints() const { return static_cast<int>(dof_of_joint.size()); }

  KDL::JntArray toKdl(const Eigen::VectorXd& q) const {
    KDL::JntArray q_kdl(tree.getNrOfJoints());
    for (int k = 0; k < numJoints(); ++k)
      q_kdl(static_cast<unsigned>(k)) = q[dof_of_joint[static_cast<std::size_t>(k)]];
    return q_kdl;
  }

  /// A per-coordinate wbik vector (limits, weights) in KDL's joint order.
  Eigen::VectorXd toKdlOrder(const Eigen::VectorXd& v) const {
    Eigen::VectorXd out(numJoints());
    for (int k = 0; k < numJoints(); ++k)
      out[k] = v[dof_of_joint[static_cast<std::size_t>(k)]];
    return out;
  }
  /// The inverse: a KDL-ordered vector in wbik's coordinate order.
  Eigen::VectorXd toWbikOrder(const Eigen::VectorXd& v) const {
    Eigen::VectorXd out(numJoints());
    for (int k = 0; k < numJoints(); ++k)
      out[dof_of_joint[static_cast<std::size_t>(k)]] = v[k];
    return out;
  }

  Pool<KDL::JntArray> toKdl(const Pool<Eigen::VectorXd>& pool) const {
    std::vector<KDL::JntArray> items;
    items.reserve(pool.size());
    for (std::size_t i = 0; i < pool.size(); ++i)
      items.push_back(toKdl(pool[i]));
    return Pool<KDL::JntArray>(std::move(items));
  }

  /// A KDL Jacobian with its columns put in wbik's coordinate order: J_wbik.col(dof) =
  /// J_kdl.col(k).
  void toWbikColumns(const KDL::Jacobian& J_kdl, Eigen::Ref<Eigen::MatrixXd> J) const {
    for (int k = 0; k < numJoints(); ++k)
      J.col(dof_of_joint[static_cast<std::size_t>(k)]) = J_kdl.data.col(k);
  }
};

inline Eigen::Isometry3d toEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = frame.p(r);
    for (int c = 0; c < 3; ++c)
      pose.linear()(r, c) = frame.M(r, c);
  }
  return pose;
}

}  // namespace wbik_bench
