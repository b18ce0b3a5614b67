#pragma once
// What every displacement interval shares: the step width alpha of eq. 10 / eq. 11 and two
// optional shapings of the step. Both shapings go beyond the paper and are off by default: a cap
// on the length of one step, and a band next to the boundary in which steps toward the boundary
// shrink linearly to zero, so the command arrives at the boundary without a jump in velocity.

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/interval.hpp"

namespace wbik {

class DisplacementInterval : public Interval {
 public:
  /// alpha of eq. 10 / 11: displacement per unit of task-space gradient and step.
  double stepWidth() const { return step_width_; }
  /// Throws std::invalid_argument, keeping the previous value, unless finite and >= 0.
  void setStepWidth(double step_width) {
    if (!(std::isfinite(step_width) && step_width >= 0.0))
      throw std::invalid_argument(std::string(kind_) +
                                  ": step width must be finite and >= 0, got " +
                                  std::to_string(step_width));
    step_width_ = step_width;
  }

  /// Longest step one apply() may add to the displacement (task units; radians for the cone).
  /// Infinity (the default) is no cap. Pulling the command into a shrunk interval is not capped.
  double maxStep() const { return max_step_; }
  /// Throws std::invalid_argument, keeping the previous value, unless > 0 (infinity allowed).
  void setMaxStep(double max_step) {
    if (!(max_step > 0.0))
      throw std::invalid_argument(std::string(kind_) + ": max step must be > 0, got " +
                                  std::to_string(max_step));
    max_step_ = max_step;
  }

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
  DisplacementInterval(const char* kind, double step_width) : kind_(kind) {
    setStepWidth(step_width);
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
  const char* kind_;
  double step_width_ = 0.0;
  double max_step_ = std::numeric_limits<double>::infinity();
  double slow_down_band_ = 0.0;
};

}  // namespace wbik
