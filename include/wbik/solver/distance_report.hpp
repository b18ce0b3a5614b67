#pragma once
// What a step reports about the hard distance constraints (collision_constraint.hpp): how many
// pairs were within the influence distance, how many the solve held at their bound, the closest
// pair and whether the constraints could be met within the joint limits. A plain value.

#include <limits>

namespace wbik {

struct DistanceReport {
  /// Pairs within the influence distance (rows of the constraint in this step).
  int pairs = 0;
  /// Of them, those the solve held at their velocity bound (the tasks would have broken them).
  int active = 0;
  /// The closest of those pairs (an index into CollisionModel::pairs()) and its signed distance
  /// at the start of the step; -1 and +infinity when none was within the influence distance.
  int closest_pair = -1;
  double closest_distance = std::numeric_limits<double>::infinity();
  /// Every row's bound holds for the returned velocity (to rounding). False only where the joint
  /// limits made it impossible: a pair inside d_s that cannot separate as fast as the damper
  /// asks, or an approach the velocity or acceleration limits cannot stop in time.
  bool met = true;
  /// The scale the solve reached on the active rows, J_c q_dot = s bound (1: as asked); below 1
  /// with `met` true, the limits held a pair to a slower approach than it was allowed.
  double scale = 1.0;
};

}  // namespace wbik
