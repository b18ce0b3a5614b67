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
  void setRate(double rate) {
    checkRate(rate);
    rate_ = rate;
    updateStep();
  }

  /// The control period dt (s) the solver is stepped with; apply() is one step of that length.
  double controlPeriod() const { return dt_; }
  /// Throws std::invalid_argument, keeping the previous value, unless finite and > 0. Rate and
  /// speed are kept; the per-step width and cap follow.
  void setControlPeriod(double dt) {
    checkControlPeriod(dt);
    dt_ = dt;
    updateStep();
  }

  /// Highest speed of the command relative to its reference, in task units per second: m/s for
  /// boxes and ellipsoids on positions, rad/s for cones and angles. By default the interval's
  /// narrowest non-zero width / kDefaultCrossingTime (infinity for an unbounded interval).
  double maxSpeed() const { return max_speed_set_ ? max_speed_ : width_ / kDefaultCrossingTime; }
  /// Throws std::invalid_argument, keeping the previous value, unless > 0 (infinity: no cap).
  /// Pulling the command into a shrunk interval is not capped.
  void setMaxSpeed(double max_speed) {
    if (!(max_speed > 0.0))
      throw std::invalid_argument(std::string(kind_) + ": max speed must be > 0, got " +
                                  std::to_string(max_speed));
    max_speed_ = max_speed;
    max_speed_set_ = true;
    updateStep();
  }
  /// Back to the default speed, which follows the interval's size.
  void useDefaultMaxSpeed() {
    max_speed_set_ = false;
    updateStep();
  }

  /// alpha of eq. 10 / 11 for one step: rate() * controlPeriod().
  double stepWidth() const { return step_width_; }
  /// Longest step one apply() may add to the displacement: maxSpeed() * controlPeriod() (task
  /// units; radians for the cone).
  double maxStep() const { return max_step_; }

  /// Fraction of the interval's extent, next to its boundary, in which a step toward the boundary
  /// is scaled by (remaining distance / band width). 0 (the default) is no band.
  double slowDownBand() const { return slow_down_band_; }
  /// Throws std::invalid_argument, keeping the previous value, unless in [0, 1].
  void setSlowDownBand(double fraction) {
    if (!(fraction >= 0.0 && fraction <= 1.0))
      throw std::invalid_argument(std::string(kind_) + ": slow-down band must be in [0, 1], got " +
                                  std::to_string(fraction));
    slow_down_band_ = fraction;
  }

 protected:
  /// `kind` names the interval in error messages; it must outlive the object (a literal).
  DisplacementInterval(const char* kind, double rate, double dt) : kind_(kind) {
    checkRate(rate);
    checkControlPeriod(dt);
    rate_ = rate;
    dt_ = dt;
    updateStep();
  }

  /// The shape's narrowest non-zero width (upper - lower, 2 r, 2 phi_max), which sets the
  /// default speed; infinity when no axis is bounded. Derived classes call it from their setters.
  void setWidth(double width) {
    width_ = width;
    updateStep();
  }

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
  static double slowDownFactor(double remaining, double band_width) {
    if (!(band_width > 0.0)) return 1.0;  // no band on this side (zero extent)
    // min(max(remaining, 0) / band, 1) as selects, not branches; an infinite band (an unbounded
    // axis) has an infinite remaining distance, inf / inf is NaN and gives 1 too.
    const double fraction = (remaining > 0.0 ? remaining : 0.0) / band_width;
    return fraction < 1.0 ? fraction : 1.0;
  }

 private:
  void checkRate(double rate) const {
    if (!(std::isfinite(rate) && rate >= 0.0))
      throw std::invalid_argument(std::string(kind_) +
                                  ": rate must be finite and >= 0 (per s), got " +
                                  std::to_string(rate));
  }
  void checkControlPeriod(double dt) const {
    if (!(std::isfinite(dt) && dt > 0.0))
      throw std::invalid_argument(std::string(kind_) +
                                  ": control period must be finite and > 0 (s), got " +
                                  std::to_string(dt));
  }
  void updateStep() {
    step_width_ = rate_ * dt_;  // eq. 10 / 11: alpha per step
    max_step_ = maxSpeed() * dt_;
    max_step_squared_ = max_step_ * max_step_;
  }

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
