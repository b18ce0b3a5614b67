#pragma once
// The same URDF read by kdl_parser, and wbik configurations translated into KDL joint arrays
// before timing starts (each library is handed its own native input).
//
// KDL numbers its joints in its own tree order, so they are matched to wbik coordinates by name;
// a wbik Jacobian column is the KDL column of the same joint. Only models without floating,
// planar or mimic joints are compared (KDL knows none of them), which asimo21 satisfies.

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstddef>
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

/// What the hand-written steps need of the joint limits, in KDL's joint order: eq. 4's gradient
/// (as wbik::JointLimitCost computes it), the speed limits and the position limits.
struct KdlJointLimits {
  Eigen::VectorXd zero, lower, upper, upper_span, lower_span, velocity_limit, bounded, held;

  /// `held`: per wbik coordinate, 1 for the coordinates the solver holds out (no position clamp).
  KdlJointLimits(const wbik::Model& model, const KdlRobot& robot, const Eigen::VectorXd& held_out)
      : zero(robot.toKdlOrder(model.zeroPoints())),
        lower(robot.toKdlOrder(model.lowerLimits())),
        upper(robot.toKdlOrder(model.upperLimits())),
        velocity_limit(robot.toKdlOrder(model.velocityLimits())),
        held(robot.toKdlOrder(held_out)) {
    Eigen::VectorXd is_bounded(model.nv());
    for (int i = 0; i < model.nv(); ++i)
      is_bounded[i] = model.bounded()[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
    bounded = robot.toKdlOrder(is_bounded);
    upper_span = upper - zero;
    lower_span = zero - lower;
  }

  /// Eq. 4: dH/dq_k = (q_k - q0_k) / span^2, with the limit on each joint's side (0 unbounded).
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::VectorXd& g) const {
    for (Eigen::Index k = 0; k < q.size(); ++k) {
      const double span = q[k] >= zero[k] ? upper_span[k] : lower_span[k];
      g[k] = span > 0.0 ? bounded[k] * (q[k] - zero[k]) / (span * span) : 0.0;
    }
  }

  /// q += dt qdot in place: the speed limits scale the whole of qdot (changed in place), the
  /// position limits clip each bounded joint that is not held out.
  void integrate(Eigen::VectorXd& qdot, double dt, KDL::JntArray& q, bool clamp_velocity = true,
                 bool clamp_position = true) const {
    double scale = 1.0;
    for (Eigen::Index k = 0; k < qdot.size(); ++k)
      if (std::abs(qdot[k]) > velocity_limit[k])
        scale = std::min(scale, velocity_limit[k] / std::abs(qdot[k]));
    if (clamp_velocity && scale < 1.0) qdot *= scale;
    for (Eigen::Index k = 0; k < qdot.size(); ++k) {
      const unsigned u = static_cast<unsigned>(k);
      double qk = q(u) + dt * qdot[k];
      if (clamp_position && bounded[k] != 0.0 && held[k] == 0.0)
        qk = std::clamp(qk, lower[k], upper[k]);
      q(u) = qk;
    }
  }
};

/// Factorises A = J W^-1 J^T with Eigen's LLT, adding the damping wbik's solver adds when the
/// smallest singular value s of J W^-1/2 is below `threshold`: lambda^2 = (1 - (s/t)^2) *
/// max_damping, s from three inverse iterations warm-started from `power_vector` (carried from
/// step to step, as in the solver), more damping while A does not factorise. Returns lambda^2.
template <int Rows>
double dampedFactorization(const Eigen::Matrix<double, Rows, Rows>& A, double threshold,
                           double max_damping, Eigen::Matrix<double, Rows, 1>& power_vector,
                           Eigen::LLT<Eigen::Matrix<double, Rows, Rows>>& llt) {
  using Matrix = Eigen::Matrix<double, Rows, Rows>;
  double lambda_min = 0.0;
  llt.compute(A);
  if (llt.info() == Eigen::Success) {
    for (int k = 0; k < 3; ++k) {
      power_vector = llt.solve(power_vector);
      power_vector.normalize();
    }
    lambda_min = std::max(0.0, power_vector.dot(A * power_vector));
  }
  const double s = std::sqrt(lambda_min);
  double damping = 0.0;
  if (s < threshold) {
    const double r = s / threshold;
    damping = (1.0 - r * r) * max_damping;
  }
  if (damping > 0.0) llt.compute(A + damping * Matrix::Identity());
  while (llt.info() != Eigen::Success) {
    damping = std::max(2.0 * damping, 1e-12 + max_damping);
    llt.compute(A + damping * Matrix::Identity());
  }
  return damping;
}

/// One tip's chain from the tree's root (KDL::Tree::getChain) with its position and Jacobian
/// solvers, fed from a joint array in the tree's order: the chain's joints are gathered by their
/// tree numbers, and its Jacobian columns go back to the tree's columns. Not copyable: the
/// solvers refer to the chain.
class KdlTipChain {
 public:
  KdlTipChain(const KDL::Tree& tree, const std::string& tip)
      : chain_(chainTo(tree, tip)),
        fk_(chain_),
        jacobian_solver_(chain_),
        q_(chain_.getNrOfJoints()),
        jacobian_(chain_.getNrOfJoints()) {
    for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s) {
      const KDL::Segment& segment = chain_.getSegment(s);
      if (segment.getJoint().getType() == KDL::Joint::Fixed) continue;
      const auto found = tree.getSegment(segment.getName());
      if (found == tree.getSegments().end()) fail("segment " + segment.getName() + " not in tree");
      tree_joint_.push_back(GetTreeElementQNr(found->second));
    }
    if (tree_joint_.size() != chain_.getNrOfJoints()) fail("the chain to " + tip + " is broken");
  }
  KdlTipChain(const KdlTipChain&) = delete;
  KdlTipChain& operator=(const KdlTipChain&) = delete;

  /// The tip's pose and its 6 x n_chain Jacobian (reference point at the tip, world axes) at
  /// the tree-ordered q.
  void update(const KDL::JntArray& q) {
    for (std::size_t k = 0; k < tree_joint_.size(); ++k)
      q_(static_cast<unsigned>(k)) = q(tree_joint_[k]);
    fk_.JntToCart(q_, pose_);
    jacobian_solver_.JntToJac(q_, jacobian_);
  }
  const KDL::Frame& pose() const { return pose_; }
  const KDL::Jacobian& jacobian() const { return jacobian_; }
  /// The tree's joint numbers of the chain's joints, root first.
  const std::vector<unsigned>& treeJoints() const { return tree_joint_; }

  /// The Jacobian's columns into the tree's columns of the 6 rows `J` (linear rows, then angular);
  /// columns of joints off the chain are left as they are.
  template <typename Derived>
  void scatterJacobian(Eigen::MatrixBase<Derived>&& J) const {
    for (std::size_t k = 0; k < tree_joint_.size(); ++k)
      J.col(static_cast<Eigen::Index>(tree_joint_[k])) =
          jacobian_.data.col(static_cast<Eigen::Index>(k));
  }

 private:
  static KDL::Chain chainTo(const KDL::Tree& tree, const std::string& tip) {
    KDL::Chain chain;
    if (!tree.getChain(tree.getRootSegment()->first, tip, chain))
      fail("KDL has no chain from the root to " + tip);
    return chain;
  }

  KDL::Chain chain_;
  KDL::ChainFkSolverPos_recursive fk_;
  KDL::ChainJntToJacSolver jacobian_solver_;
  std::vector<unsigned> tree_joint_;
  KDL::JntArray q_;
  KDL::Frame pose_;
  KDL::Jacobian jacobian_;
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
