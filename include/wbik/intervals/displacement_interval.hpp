#pragma once
// What every displacement interval shares: the rate of eq. 10 / eq. 11 in physical time, the
// control period that turns it into the paper's per-step width alpha, a cap on the speed of the
// command (on by default) and an optional slow-down band next to the boundary in which steps
// toward it shrink linearly to zero, so the command arrives there without a jump in velocity.
//
// Why a cap by default: the step alpha * dH/dx scales with the cost gradient in task space, which
// depends on the robot (lever arms, joint ranges). A rate that moves one robot's command by
// millimetres per second can move another's across its whole interval in one step. Without a
// speed set by the user, the command moves at most the interval's narrowest width per
// kDefaultCrossingTime, whatever the rate.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/interval.hpp"

namespace wbik {

class DisplacementInterval : public Interval {
 public:
  /// Without setMaxSpeed(), the command needs at least this long to cross the narrowest width
  /// of its interval (for a control period of 10 ms or less: ten steps or more).
  static constexpr double kDefaultCrossingTime = 0.1;  // s

  /// The rate of eq. 10 / 11 per second: alpha = rate * dt. Its unit is that of x^2 / (H s):
  /// m^2/s for a position task under the (dimensionless) joint-limit cost, rad^2/s for angles.
  double rate() const { return rate_; }
  /// Throws std::invalid_argument, keeping the previous value, unless finite and >= 0.
  void setRate(double rate);

  /// The control period dt (s) the solver is stepped with; apply() is one step of that length.
  double controlPeriod() const { return dt_; }
  /// Throws std::invalid_argument, keeping the previous value, unless finite and > 0. Rate and
  /// speed are kept; the per-step width and cap follow.
  void setControlPeriod(double dt);

  /// Highest speed of the command relative to its reference, in task units per second: m/s for
  /// boxes and ellipsoids on positions, rad/s for cones and angles. By default the interval's
  /// narrowest non-zero width / kDefaultCrossingTime (infinity for an unbounded interval).
  double maxSpeed() const;
  /// Throws std::invalid_argument, keeping the previous value, unless > 0 (infinity: no cap).
  /// Pulling the command into a shrunk interval is not capped.
  void setMaxSpeed(double max_speed);
  /// Back to the default speed, which follows the interval's size.
  void useDefaultMaxSpeed();

  /// alpha of eq. 10 / 11 for one step: rate() * controlPeriod().
  double stepWidth() const { return step_width_; }
  /// Longest step one apply() may add to the displacement: maxSpeed() * controlPeriod() (task
  /// units; radians for the cone).
  double maxStep() const { return max_step_; }

  /// Fraction of the interval's extent, next to its boundary, in which a step toward the boundary
  /// is scaled by (remaining distance / band width). 0 (the default) is no band.
  double slowDownBand() const { return slow_down_band_; }
  /// Throws std::invalid_argument, keeping the previous value, unless in [0, 1].
  void setSlowDownBand(double fraction);

 protected:
  /// `kind` names the interval in error messages; it must outlive the object (a literal).
  DisplacementInterval(const char* kind, double rate, double dt);

  /// The shape's narrowest non-zero width (upper - lower, 2 r, 2 phi_max), which sets the
  /// default speed; infinity when no axis is bounded. Derived classes call it from their setters.
  void setWidth(double width);

  /// Scales `step` to at most maxStep() long, keeping its direction. No square root unless it
  /// is too long.
  template <typename Vector>
  void capStep(Vector& step) const {
    const double squared_length = step.squaredNorm();
    if (squared_length > max_step_squared_) step *= max_step_ / std::sqrt(squared_length);
  }

  const char* kind() const { return kind_; }

  /// Scale in [0, 1] for a step toward a boundary that is `remaining` away, inside a band of
  /// width `band_width`. Linear, so the distance to the boundary decays geometrically.
  static double slowDownFactor(double remaining, double band_width);

 private:
  void checkRate(double rate) const;
  void checkControlPeriod(double dt) const;
  void updateStep();

  const char* kind_;
  double rate_ = 0.0, dt_ = 1.0;
  double max_speed_ = std::numeric_limits<double>::infinity();
  bool max_speed_set_ = false;
  double width_ = std::numeric_limits<double>::infinity();
  double step_width_ = 0.0;
  double max_step_ = std::numeric_limits<double>::infinity();
  double max_step_squared_ = std::numeric_limits<double>::infinity();
  double slow_down_band_ = 0.0;
};

}  // namespace wbik
