#pragma once
// The box on q-dot of every coordinate for one step of width dt, from the model's limits:
//   position      q + dt qdot in [lower + margin, upper - margin]  (one step of look-ahead; with an
//                 acceleration limit also the braking distance, so that the next steps can stop)
//   velocity      |qdot| <= v_max                                   (URDF `velocity`; inf = none)
//   acceleration  |qdot - qdot_prev| <= a_max dt                    (optional, off by default)
// Their intersection is one interval per coordinate. Held-out coordinates get no box: their
// velocity is an input. When the position interval does not meet the velocity and acceleration
// box (a start outside the limits, or too fast to stop in one step), the box shrinks to its
// point nearest the position interval: the coordinate returns at its velocity and acceleration
// limits instead of jumping back. Allocation-free after construction.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "wbik/model.hpp"
#include "wbik/solver/saturation_report.hpp"

namespace wbik {

class JointVelocityBounds {
 public:
  /// `acceleration_limits`: empty (none) or nv entries > 0 (inf = none for that coordinate).
  /// `position_margin` >= 0 is kept from both position limits (at most half the range).
  JointVelocityBounds(const Model& model, bool position_limits, bool velocity_limits,
                      double position_margin, const Eigen::VectorXd& acceleration_limits);

  /// Throws std::invalid_argument (keeping the old settings) on a negative or non-finite margin
  /// or acceleration limits of the wrong size or not > 0.
  void configure(bool position_limits, bool velocity_limits, double position_margin,
                 const Eigen::VectorXd& acceleration_limits);

  /// Held-out coordinates (nv flags): no box.
  void setHeldOut(const std::vector<bool>& held);

  /// `q` here and below: the coordinates per velocity coordinate (q itself without a floating
  /// joint; Solver gathers them otherwise), read only where a position limit applies.
  /// The box for a step of width dt from q, after a step of velocity previous_qdot (read only
  /// when acceleration limits are set). Held-out coordinates get (-inf, inf).
  void compute(const double* q, const double* previous_qdot, double dt);

  /// compute(), and whether qdot (when not null) is inside the box, in one pass (the solver's
  /// check on every step).
  bool computeAndCheck(const double* q, const double* previous_qdot, double dt, const double* qdot);

  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  /// Is every entry of qdot inside its box? (A NaN is not.)
  bool contains(const double* qdot) const;

  /// Which limit gives the bound `side` of coordinate i's box (as computed last, from q as given
  /// then): the position limit when it is the tightest, then velocity,
  /// then acceleration. For reports; not on the hot path.
  LimitKind kindOf(int i, BoundSide side, const double* q, double dt) const;

  bool hasAccelerationLimits() const { return has_acceleration_; }

 private:
  void update();

  // The largest velocity v >= 0 from which the coordinate stops within `distance` after this
  // step at deceleration a: v dt + v^2 / (2 a) <= distance (the discrete braking distance is
  // shorter), so the next steps' boxes are never empty. distance / dt without acceleration limit.
  static double stoppingVelocity(double distance, double a, double dt, double inverse_dt);
  double upperPositionBound(int i, double q, double dt, double inverse_dt) const;
  double lowerPositionBound(int i, double q, double dt, double inverse_dt) const;

  // The position interval misses [lo, hi]: the point of [lo, hi] nearest to it.
  void shrinkToNearest(int i, double lo, double hi, double q, double dt);

  const Model& model_;
  bool position_limits_ = true, velocity_limits_ = true, has_acceleration_ = false;
  double margin_ = 0.0;
  Eigen::VectorXd accelerations_;
  std::vector<bool> held_;
  Eigen::VectorXd lower_position_, upper_position_, velocity_limit_, acceleration_limit_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace wbik
