#pragma once
// Hard distance constraints: every checked pair closer than the influence distance d_i gives one
// inequality on the joint velocity, the velocity damper of Faverjon & Tournassoud (1987) and
// Kanehiro et al. (2008),
//   d_dot >= -xi (d - d_s) / (d_i - d_s),
// so that a pair may approach at xi at d_i, ever slower closer in, and not at all at the safety
// distance d_s (inside it, the bound turns positive and pushes the pair apart). d_dot is the
// derivative of the signed distance, n^T (J_b(p_b) - J_a(p_a)) q_dot, as in CollisionCost. The
// solver keeps these rows above every task (Solver::setCollisionConstraint, docs/collision.md):
// a task that would break one is scaled or slides along it; the step never fails.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "wbik/collision/collision_model.hpp"
#include "wbik/collision/pair_distance.hpp"
#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

struct CollisionConstraintOptions {
  /// d_s (m, >= 0): the distance the constraints keep between every checked pair.
  double safety_distance = 0.01;
  /// d_i (m, > d_s): pairs closer than this are constrained.
  double influence_distance = 0.05;
  /// xi (m/s, > 0): the approach speed allowed at d_i, falling linearly to zero at d_s.
  double approach_speed = 0.5;
  /// The closest pairs constrained in one step at most (rows of the solve, fixed at set-up).
  int max_pairs = 8;
};

class CollisionConstraint {
 public:
  /// Throws std::invalid_argument for bad options or a collision model of another model.
  CollisionConstraint(const Model& model, collision::CollisionModel collision,
                      CollisionConstraintOptions options = {});

  const collision::CollisionModel& collisionModel() const { return collision_; }
  const CollisionConstraintOptions& options() const { return options_; }
  /// Moves an obstacle between steps (no allocation); false, and nothing changed, if `shape` is
  /// not an obstacle or `pose` is not finite.
  bool setObstaclePose(int shape, const Eigen::Isometry3d& pose);

  /// The velocity of obstacle `shape` (world frame; `angular` about its pose's origin), until
  /// changed: the rows then ask the robot to make up for the obstacle's own approach, which
  /// otherwise brings a pair about v (d_i - d_s) / xi inside d_s. Zero by default. False, and
  /// nothing changed, if `shape` is not an obstacle or the velocity is not finite.
  bool setObstacleVelocity(int shape, const Eigen::Vector3d& linear,
                           const Eigen::Vector3d& angular = Eigen::Vector3d::Zero());

  /// The damper's lower bound on d_dot for a pair at distance d and a step of dt: the rate
  /// xi / (d_i - d_s), at most 1 / dt so that one step cannot cross d_s, times -(d - d_s).
  static double velocityBound(double distance, double dt, const CollisionConstraintOptions& o);

  /// The rows at the forward kinematics in `data`: the pairs (at most max_pairs, the closest)
  /// nearer than d_i, each with the gradient of its distance in q and its bound at step dt (less
  /// the rate at which a moving obstacle closes in by itself).
  /// Returns how many. The solver calls it in every step; no allocation.
  int update(const Model& model, const Data& data, double dt);

  /// Of the last update(): the rows, k < rows().
  int rows() const { return rows_; }
  int pair(int k) const { return pairs_[static_cast<std::size_t>(k)]; }
  double distance(int k) const { return results_[static_cast<std::size_t>(k)].distance; }
  const collision::DistanceResult& result(int k) const {
    return results_[static_cast<std::size_t>(k)];
  }
  /// (dd/dq)^T of row k, nv entries: its constraint is gradient . q_dot >= bound(k), the
  /// damper's bound less the obstacles' own rate of approach.
  Eigen::Ref<const Eigen::VectorXd> gradient(int k) const { return gradients_.col(k); }
  double bound(int k) const { return bounds_[k]; }
  /// The row of the closest pair (-1 when no pair is within d_i).
  int closestRow() const { return closest_row_; }

  /// The frames carrying shapes (the solver updates only what tasks, costs and constraints read).
  void framesRead(std::vector<int>& frames) const;
  std::uint64_t modelId() const { return model_id_; }

 private:
  collision::CollisionModel collision_;
  CollisionConstraintOptions options_;
  std::uint64_t model_id_;
  std::vector<int> frames_;
  int rows_ = 0, closest_row_ = -1;
  std::vector<int> pairs_;
  std::vector<collision::DistanceResult> results_;
  Eigen::MatrixXd gradients_;  // nv x max_pairs: one contiguous column per row
  Eigen::VectorXd bounds_;
  std::vector<Eigen::Vector3d> linear_, angular_;  // per shape: an obstacle's velocity
};

}  // namespace wbik
