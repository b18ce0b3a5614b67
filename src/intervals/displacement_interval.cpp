#include "wbik/intervals/displacement_interval.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/interval.hpp"

namespace wbik {

void DisplacementInterval::setRate(double rate) {
  checkRate(rate);
  rate_ = rate;
  updateStep();
}

void DisplacementInterval::setControlPeriod(double dt) {
  checkControlPeriod(dt);
  dt_ = dt;
  updateStep();
}

double DisplacementInterval::maxSpeed() const {
  return max_speed_set_ ? max_speed_ : width_ / kDefaultCrossingTime;
}

void DisplacementInterval::setMaxSpeed(double max_speed) {
  if (!(max_speed > 0.0))
    throw std::invalid_argument(std::string(kind_) + ": max speed must be > 0, got " +
                                std::to_string(max_speed));
  max_speed_ = max_speed;
  max_speed_set_ = true;
  updateStep();
}

void DisplacementInterval::useDefaultMaxSpeed() {
  max_speed_set_ = false;
  updateStep();
}

void DisplacementInterval::setSlowDownBand(double fraction) {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    throw std::invalid_argument(std::string(kind_) + ": slow-down band must be in [0, 1], got " +
                                std::to_string(fraction));
  slow_down_band_ = fraction;
}

DisplacementInterval::DisplacementInterval(const char* kind, double rate, double dt) : kind_(kind) {
  checkRate(rate);
  checkControlPeriod(dt);
  rate_ = rate;
  dt_ = dt;
  updateStep();
}

void DisplacementInterval::setWidth(double width) {
  width_ = width;
  updateStep();
}

double DisplacementInterval::slowDownFactor(double remaining, double band_width) {
  if (!(band_width > 0.0)) return 1.0;  // no band on this side (zero extent)
  // min(max(remaining, 0) / band, 1) as selects, not branches; an infinite band (an unbounded
  // axis) has an infinite remaining distance, inf / inf is NaN and gives 1 too.
  const double fraction = (remaining > 0.0 ? remaining : 0.0) / band_width;
  return fraction < 1.0 ? fraction : 1.0;
}

void DisplacementInterval::checkRate(double rate) const {
  if (!(std::isfinite(rate) && rate >= 0.0))
    throw std::invalid_argument(
        std::string(kind_) + ": rate must be finite and >= 0 (per s), got " + std::to_string(rate));
}

void DisplacementInterval::checkControlPeriod(double dt) const {
  if (!(std::isfinite(dt) && dt > 0.0))
    throw std::invalid_argument(std::string(kind_) +
                                ": control period must be finite and > 0 (s), got " +
                                std::to_string(dt));
}

void DisplacementInterval::updateStep() {
  step_width_ = rate_ * dt_;  // eq. 10 / 11: alpha per step
  max_step_ = maxSpeed() * dt_;
  max_step_squared_ = max_step_ * max_step_;
}

}  // namespace wbik
