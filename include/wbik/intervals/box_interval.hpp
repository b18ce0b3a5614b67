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
  BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& half_sizes, double rate, double dt);
  /// The box [lower, upper] around the reference, lower <= 0 <= upper on every axis.
  BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& lower,
              const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt);

  /// Symmetric limits; entries must be >= 0 (infinity: a free axis). On an invalid value or,
  /// once bound, a size other than the task's, throws std::invalid_argument and keeps the
  /// previous box. A smaller box holds the displacement inside at once. No allocation once bound.
  void setHalfSizes(const Eigen::Ref<const Eigen::VectorXd>& half_sizes);
  /// Per-axis limits, lower <= 0 <= upper (+-infinity allowed), checked like setHalfSizes().
  void setLimits(const Eigen::Ref<const Eigen::VectorXd>& lower,
                 const Eigen::Ref<const Eigen::VectorXd>& upper);

  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }

 protected:
  BoxInterval(const char* kind, const Eigen::Ref<const Eigen::VectorXd>& lower,
              const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt);

  int shapeSize() const override { return static_cast<int>(lower_.size()); }

  void slowDown(const Eigen::VectorXd& displacement,
                Eigen::Ref<Eigen::VectorXd> step) const override;

  void clip(Eigen::Ref<Eigen::VectorXd> displacement) const override;

 private:
  /// The smallest non-zero upper - lower (infinity when every axis is free or fixed).
  double narrowestWidth() const;

  void checkSize(Eigen::Index lower_size, Eigen::Index upper_size) const;

  Eigen::VectorXd lower_, upper_;
};

}  // namespace wbik
