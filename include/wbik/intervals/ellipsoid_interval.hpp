#pragma once
// An axis-aligned ellipsoid interval (beyond the paper, which names ellipsoids as an option and
// picks the cuboid): sum_i (x_disp_i / r_i)^2 <= 1 in the task's own coordinates, a sphere when
// all radii are equal. A displacement outside is replaced by the nearest point of the ellipsoid
// (exact Euclidean projection, not radial scaling), so the clipped step never points against
// the unclipped one. A zero radius pins its axis to the reference.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/vector_interval.hpp"

namespace wbik {

class EllipsoidInterval : public VectorInterval {
 public:
  /// Semi-axes `radii` (>= 0, finite); alpha of eq. 10 = rate * dt (`rate` per second, `dt` the
  /// control period in s).
  EllipsoidInterval(const Eigen::Ref<const Eigen::VectorXd>& radii, double rate, double dt);

  /// Throws std::invalid_argument, keeping the previous ellipsoid, for a negative or non-finite
  /// radius or, once bound, a size other than the task's. A smaller ellipsoid holds the
  /// displacement inside at once. No allocation once bound.
  void setRadii(const Eigen::Ref<const Eigen::VectorXd>& radii);
  const Eigen::VectorXd& radii() const { return radii_; }

 protected:
  int shapeSize() const override { return static_cast<int>(radii_.size()); }

  void slowDown(const Eigen::VectorXd& displacement,
                Eigen::Ref<Eigen::VectorXd> step) const override;

  void clip(Eigen::Ref<Eigen::VectorXd> x) const override;

 private:
  Eigen::VectorXd radii_;
};

}  // namespace wbik
