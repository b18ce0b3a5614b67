#pragma once
// Collision avoidance as a cost (the paper's "virtual compliance" for obstacle avoidance): zero
// for pairs at least the safety distance d_s apart, and for closer pairs
//   H = w sum 1/2 ((d_s - d) / d_s)^2,
// continuous with a continuous gradient at d = d_s. Its gradient,
//   dH/dq = -w sum (d_s - d) / d_s^2 * n^T (J_b(p_b) - J_a(p_a)),
// uses the point Jacobians of the two closest points (fixed to their bodies) and the pair's unit
// normal n from A to B: the derivative of the signed distance d = n . (p_b - p_a). Used in the
// null space (eq. 2) and, through eq. 9, to move the task intervals' references.

#include <Eigen/Core>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wbik/collision/collision_model.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/cost.hpp"
#include "wbik/kinematics.hpp"

namespace wbik {

class CollisionCost : public Cost {
 public:
  /// `safety_distance` > 0 (metres): pairs farther apart cost nothing. `weight` >= 0.
  CollisionCost(const Model& model, collision::CollisionModel collision, double safety_distance,
                double weight = 1.0)
      : collision_(std::move(collision)), safety_(safety_distance), weight_(weight) {
    if (!(safety_distance > 0.0) || !std::isfinite(safety_distance))
      throw std::invalid_argument("CollisionCost: the safety distance must be finite and > 0");
    if (!(weight >= 0.0) || !std::isfinite(weight))
      throw std::invalid_argument("CollisionCost: the weight must be finite and >= 0");
    if (collision_.frameNames().size() != static_cast<std::size_t>(model.numFrames()))
      throw std::invalid_argument("CollisionCost: the collision model was built for another model");
    frames_ = collision_.framesWithShapes();
    setModel(model);
  }

  const collision::CollisionModel& collisionModel() const { return collision_; }
  /// Moves an obstacle between steps (no allocation); false, and nothing changed, if `shape` is
  /// not an obstacle or `pose` is not finite.
  bool setObstaclePose(int shape, const Eigen::Isometry3d& pose) {
    return collision_.setObstaclePose(shape, pose);
  }
  double safetyDistance() const { return safety_; }
  double weight() const { return weight_; }

  double value(const Model&, const Data& data,
               const Eigen::Ref<const Eigen::VectorXd>&) const override {
    double h = 0.0;
    collision::forEachPairCloserThan(collision_, data.frame_pose, safety_,
                                     [&](int, const collision::DistanceResult& r) {
                                       const double s = (safety_ - r.distance) / safety_;
                                       h += 0.5 * weight_ * s * s;
                                     });
    return h;
  }

  void gradient(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::VectorXd> g) const override {
    g.setZero();
    const auto& shapes = collision_.shapes();
    const auto& pairs = collision_.pairs();
    collision::forEachPairCloserThan(
        collision_, data.frame_pose, safety_, [&](int p, const collision::DistanceResult& r) {
          const double slope = -weight_ * (safety_ - r.distance) / (safety_ * safety_);
          const collision::CollisionPair& pair = pairs[static_cast<std::size_t>(p)];
          addDistanceGradient(model, data, shapes[static_cast<std::size_t>(pair.second)].frame,
                              r.point_b, r.normal, slope, g);
          addDistanceGradient(model, data, shapes[static_cast<std::size_t>(pair.first)].frame,
                              r.point_a, r.normal, -slope, g);
        });
  }

  /// The frames carrying shapes (the solver updates only what costs and tasks read).
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), frames_.begin(), frames_.end());
    return true;
  }

 private:
  /// g += scale * n^T J(p), J the translational Jacobian of the world point p fixed to `frame`.
  static void addDistanceGradient(const Model& model, const Data& data, int frame,
                                  const Eigen::Vector3d& p, const Eigen::Vector3d& n, double scale,
                                  Eigen::Ref<Eigen::VectorXd> g) {
    if (frame < 0) return;  // a world obstacle does not move with q
    detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
      const Eigen::Vector3d& axis = data.joint_axis[u];
      const double column = model.jointTypes()[u] == ElementaryJointType::Revolute
                                ? n.dot(axis.cross(p - data.joint_pose[u].translation()))
                                : n.dot(axis);
      g[model.jointDofs()[u]] += scale * model.mimicMultipliers()[u] * column;
    });
  }

  collision::CollisionModel collision_;
  double safety_, weight_;
  std::vector<int> frames_;
};

}  // namespace wbik
