#pragma once
// The displacement cuboid of Fig. 4-5: x_disp may range over [lower_i, upper_i] on each axis of
// the task's own coordinates, lower_i <= 0 <= upper_i. Clipping is per axis (Fig. 5): an axis
// that overshoots stops at its limit while the others keep moving, so the displacement slides
// toward the box's edge and corner. A zero extent on an axis is a plane, on two a line, on all
// axes exact tracking of the reference.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/vector_interval.hpp"

namespace wbik {

class BoxInterval : public VectorInterval {
 public:
  /// The symmetric box [-half_sizes, half_sizes] (Fig. 4). `rate` per second and the control
  /// period `dt` (s) give alpha of eq. 10 = rate * dt; see DisplacementInterval.
  BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& half_sizes, double rate, double dt)
      : VectorInterval("BoxInterval", rate, dt) {
    setHalfSizes(half_sizes);
  }
  /// The box [lower, upper] around the reference, lower <= 0 <= upper on every axis.
  BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& lower,
              const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt)
      : BoxInterval("BoxInterval", lower, upper, rate, dt) {}

  /// Symmetric limits; entries must be >= 0 (infinity: a free axis). On an invalid value or,
  /// once bound, a size other than the task's, throws std::invalid_argument and keeps the
  /// previous box. A smaller box holds the displacement inside at once. No allocation once bound.
  void setHalfSizes(const Eigen::Ref<const Eigen::VectorXd>& half_sizes) {
    checkSize(half_sizes.size(), half_sizes.size());
    for (Eigen::Index i = 0; i < half_sizes.size(); ++i)
      if (!(half_sizes[i] >= 0.0))
        throw std::invalid_argument(std::string(kind()) + ": half-size " + std::to_string(i) +
                                    " must be >= 0, got " + std::to_string(half_sizes[i]));
    upper_ = half_sizes;
    lower_ = -upper_;
    setWidth(narrowestWidth());
    clipDisplacement();
  }
  /// Per-axis limits, lower <= 0 <= upper (+-infinity allowed), checked like setHalfSizes().
  void setLimits(const Eigen::Ref<const Eigen::VectorXd>& lower,
                 const Eigen::Ref<const Eigen::VectorXd>& upper) {
    checkSize(lower.size(), upper.size());
    for (Eigen::Index i = 0; i < lower.size(); ++i)
      if (!(lower[i] <= 0.0 && upper[i] >= 0.0))
        throw std::invalid_argument(std::string(kind()) + ": limits of axis " + std::to_string(i) +
                                    " must satisfy lower <= 0 <= upper, got [" +
                                    std::to_string(lower[i]) + ", " + std::to_string(upper[i]) +
                                    "]");
    lower_ = lower;
    upper_ = upper;
    setWidth(narrowestWidth());
    clipDisplacement();
  }

  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }

 protected:
  BoxInterval(const char* kind, const Eigen::Ref<const Eigen::VectorXd>& lower,
              const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt)
      : VectorInterval(kind, rate, dt) {
    setLimits(lower, upper);
  }

  int shapeSize() const override { return static_cast<int>(lower_.size()); }

  void slowDown(const Eigen::VectorXd& displacement,
                Eigen::Ref<Eigen::VectorXd> step) const override {
    // Per axis, the band is a fraction of the extent of the side the step goes to. Selected
    // without a branch: the sign of a step changes unpredictably from step to step.
    const double band = slowDownBand();
    for (Eigen::Index i = 0; i < step.size(); ++i) {
      const bool up = step[i] > 0.0;
      const double remaining = up ? upper_[i] - displacement[i] : displacement[i] - lower_[i];
      const double extent = up ? upper_[i] : -lower_[i];
      step[i] *= slowDownFactor(remaining, band * extent);
    }
  }

  void clip(Eigen::Ref<Eigen::VectorXd> displacement) const override {
    // Fig. 5: each axis is clipped on its own.
    for (Eigen::Index i = 0; i < displacement.size(); ++i)
      displacement[i] = std::min(std::max(displacement[i], lower_[i]), upper_[i]);
  }

 private:
  /// The smallest non-zero upper - lower (infinity when every axis is free or fixed).
  double narrowestWidth() const {
    double width = std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < lower_.size(); ++i) {
      const double w = upper_[i] - lower_[i];
      if (w > 0.0 && w < width) width = w;
    }
    return width;
  }

  void checkSize(Eigen::Index lower_size, Eigen::Index upper_size) const {
    if (lower_size != upper_size)
      throw std::invalid_argument(std::string(kind()) + ": " + std::to_string(lower_size) +
                                  " lower but " + std::to_string(upper_size) + " upper limits");
    if (isBound() && lower_size != displacement().size())
      throw std::invalid_argument(std::string(kind()) + ": " + std::to_string(lower_size) +
                                  " limits for a task that commands " +
                                  std::to_string(displacement().size()) + " values");
  }

  Eigen::VectorXd lower_, upper_;
};

}  // namespace wbik
