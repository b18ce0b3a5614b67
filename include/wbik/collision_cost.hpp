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
                double weight = 1.0);

  const collision::CollisionModel& collisionModel() const { return collision_; }
  /// Moves an obstacle between steps (no allocation); false, and nothing changed, if `shape` is
  /// not an obstacle or `pose` is not finite.
  bool setObstaclePose(int shape, const Eigen::Isometry3d& pose);
  double safetyDistance() const { return safety_; }
  double weight() const { return weight_; }

  double value(const Model&, const Data& data,
               const Eigen::Ref<const Eigen::VectorXd>&) const override;

  void gradient(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>&,
                Eigen::Ref<Eigen::VectorXd> g) const override;

  /// The frames carrying shapes (the solver updates only what costs and tasks read).
  bool framesRead(std::vector<int>& frames) const override;

 private:
  collision::CollisionModel collision_;
  double safety_, weight_;
  std::vector<int> frames_;
};

}  // namespace wbik
