#pragma once
// Smooth reference trajectories from step-wise targets: a speed-limited higher-order low-pass
// filter, as used for the bottle inclination of the pouring scenario (paper, Section V).
//
// The filter is a chain of `Order` identical first-order lags with time constant T. The first
// stage is rate limited to the speed limit V; the others are linear:
//
//   x1' = sat((r - x1) / T, V),   xk' = (x(k-1) - xk) / T   (k = 2..Order),   output y = x_Order.
//
// Why this shape: a lag has a non-negative impulse response of unit area, so each linear stage
// averages the velocity of the stage before it. The output speed therefore never exceeds the
// first stage's, which is at most V, and without saturation the chain is the critically damped
// 1 / (1 + T s)^Order: no overshoot. Every stage adds one order of smoothness: with Order >= 3
// the acceleration is continuous even when the target jumps. Bounds: |y'| <= V; |y''| <= 2 V / T
// (Order >= 2); |y'''| <= 4 V / T^2 (Order >= 3).
//
// step() integrates these equations exactly for a target held over the step (no discretisation
// error, any step size): the samples lie on the continuous trajectory, so the speed limit holds
// for every step, also with varying dt. See docs/math.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wbik {

template <int Order = 3>
class LowPassTrajectory {
  static_assert(Order >= 1 && Order <= 8, "LowPassTrajectory: Order must be in [1, 8]");

 public:
  static constexpr int order = Order;

  /// `time_constant` T > 0 (finite) of every stage; `max_speed` V > 0 (may be +infinity: no limit);
  /// the trajectory starts at rest at `initial`. Throws std::invalid_argument otherwise.
  LowPassTrajectory(double time_constant, double max_speed, double initial = 0.0)
      : time_constant_(time_constant), max_speed_(max_speed) {
    if (!(time_constant > 0.0) || !std::isfinite(time_constant))
      throw std::invalid_argument("LowPassTrajectory: time constant must be finite and > 0: " +
                                  std::to_string(time_constant));
    if (!(max_speed > 0.0))
      throw std::invalid_argument("LowPassTrajectory: speed limit must be > 0: " +
                                  std::to_string(max_speed));
    reset(initial);
  }

  /// Puts the trajectory at rest at `x`, which also becomes the target. Throws
  /// std::invalid_argument when `x` is not finite.
  void reset(double x) {
    if (!std::isfinite(x))
      throw std::invalid_argument("LowPassTrajectory::reset: the position must be finite");
    stages_.fill(x);
    target_ = x;
  }

  /// Advances by `dt` towards `target` (held over the step) and returns the new value. A step
  /// with dt <= 0 or a non-finite target or dt leaves the state unchanged: the control loop
  /// never throws.
  double step(double target, double dt) {
    if (!(dt > 0.0) || !std::isfinite(dt) || !std::isfinite(target)) return value();
    target_ = target;
    const double error = target - stages_[0];
    const double saturation_distance = max_speed_ * time_constant_;
    double ramp_time = 0.0;
    if (std::abs(error) > saturation_distance)
      ramp_time = std::min(dt, (std::abs(error) - saturation_distance) / max_speed_);
    if (ramp_time > 0.0) {
      const double speed = std::copysign(max_speed_, error);
      advanceRamp(speed, ramp_time);
      // Land exactly on the end of the ramp, so that rounding cannot re-enter saturation.
      if (ramp_time < dt) stages_[0] = target - std::copysign(saturation_distance, error);
    }
    if (ramp_time < dt) advanceRelaxation(target, dt - ramp_time);
    return value();
  }

  /// The output y.
  double value() const { return stages_[Order - 1]; }
  /// The output's velocity y' (exact, not a finite difference); |y'| <= maxSpeed().
  double velocity() const { return stageVelocity(Order - 1); }
  /// The output's acceleration y'' (exact; one-sided at a saturation switch).
  double acceleration() const {
    if constexpr (Order == 1) {
      const bool saturated = std::abs(target_ - stages_[0]) > max_speed_ * time_constant_;
      return saturated ? 0.0 : -stageVelocity(0) / time_constant_;
    } else {
      return (stageVelocity(Order - 2) - stageVelocity(Order - 1)) / time_constant_;
    }
  }
  /// The target of the last step (or of reset()).
  double target() const { return target_; }
  /// True when every stage is within `tolerance` of the target: the motion has come to rest.
  bool settled(double tolerance) const {
    for (double x : stages_)
      if (std::abs(x - target_) > tolerance) return false;
    return true;
  }

  double timeConstant() const { return time_constant_; }
  double maxSpeed() const { return max_speed_; }
  /// Positions of the stages, first (rate limited) to last (the output).
  const std::array<double, Order>& stages() const { return stages_; }

 private:
  double stageVelocity(int k) const {
    const std::size_t u = static_cast<std::size_t>(k);
    if (k == 0) {
      const double v = (target_ - stages_[0]) / time_constant_;
      return std::max(-max_speed_, std::min(max_speed_, v));
    }
    return (stages_[u - 1] - stages_[u]) / time_constant_;
  }

  // Free response of the linear lags `first`..Order-1, whose deviations d from their rest
  // positions obey d' = (S - I) d / T (S: shift to the next stage): d(t) = exp(-h) sum_j h^j/j!
  // S^j d(0) with h = t / T. The deviations are stored in stages_ by the caller.
  void relaxDeviations(int first, double t) {
    std::array<double, Order> weight;  // exp(-h) h^j / j!, built up without overflow
    const double h = t / time_constant_;
    weight[0] = std::exp(-h);
    for (int j = 1; j < Order; ++j)
      weight[static_cast<std::size_t>(j)] =
          weight[static_cast<std::size_t>(j - 1)] * h / static_cast<double>(j);
    // From the last stage down: each new deviation needs only the old ones before it.
    for (int k = Order - 1; k >= first; --k) {
      double d = 0.0;
      for (int j = 0; j <= k - first; ++j)
        d += weight[static_cast<std::size_t>(j)] * stages_[static_cast<std::size_t>(k - j)];
      stages_[static_cast<std::size_t>(k)] = d;
    }
  }

  // The first stage moves at `speed` for `t`; the lags behind it converge to the ramp's
  // steady state x1(0) + speed * (t - k T), k stages behind, plus their free response.
  void advanceRamp(double speed, double t) {
    const double start = stages_[0];
    for (int k = 1; k < Order; ++k)
      stages_[static_cast<std::size_t>(k)] -= start - speed * k * time_constant_;
    relaxDeviations(1, t);
    for (int k = 1; k < Order; ++k)
      stages_[static_cast<std::size_t>(k)] += start + speed * (t - k * time_constant_);
    stages_[0] = start + speed * t;
  }

  // Unsaturated: the whole chain relaxes linearly towards the constant target.
  void advanceRelaxation(double target, double t) {
    for (double& x : stages_)
      x -= target;
    relaxDeviations(0, t);
    for (double& x : stages_)
      x += target;
  }

  double time_constant_;
  double max_speed_;
  double target_ = 0.0;
  std::array<double, Order> stages_{};
};

}  // namespace wbik
