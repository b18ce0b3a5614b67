#include "wbik/intervals/ellipsoid_interval.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/vector_interval.hpp"

namespace wbik {

EllipsoidInterval::EllipsoidInterval(const Eigen::Ref<const Eigen::VectorXd>& radii, double rate,
                                     double dt)
    : VectorInterval("EllipsoidInterval", rate, dt) {
  setRadii(radii);
}

void EllipsoidInterval::setRadii(const Eigen::Ref<const Eigen::VectorXd>& radii) {
  if (isBound() && radii.size() != displacement().size())
    throw std::invalid_argument("EllipsoidInterval: " + std::to_string(radii.size()) +
                                " radii for a task that commands " +
                                std::to_string(displacement().size()) + " values");
  for (Eigen::Index i = 0; i < radii.size(); ++i)
    if (!(std::isfinite(radii[i]) && radii[i] >= 0.0))
      throw std::invalid_argument("EllipsoidInterval: radius " + std::to_string(i) +
                                  " must be finite and >= 0, got " + std::to_string(radii[i]));
  radii_ = radii;
  double width = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < radii_.size(); ++i)
    if (radii_[i] > 0.0) width = std::min(width, 2.0 * radii_[i]);
  setWidth(width);
  clipDisplacement();
}

void EllipsoidInterval::slowDown(const Eigen::VectorXd& displacement,
                                 Eigen::Ref<Eigen::VectorXd> step) const {
  // The band is measured in the normalised radius rho = |diag(r)^-1 x_disp| (1 on the
  // surface); only steps that increase rho are slowed, as a whole so their direction is kept.
  double rho_squared = 0.0, outward = 0.0;
  for (Eigen::Index i = 0; i < step.size(); ++i) {
    if (radii_[i] == 0.0) continue;
    const double r2 = radii_[i] * radii_[i];
    rho_squared += displacement[i] * displacement[i] / r2;
    outward += displacement[i] * step[i] / r2;
  }
  if (outward > 0.0) step *= slowDownFactor(1.0 - std::sqrt(rho_squared), slowDownBand());
}

void EllipsoidInterval::clip(Eigen::Ref<Eigen::VectorXd> x) const {
  double rho_squared = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (radii_[i] == 0.0)
      x[i] = 0.0;
    else
      rho_squared += (x[i] / radii_[i]) * (x[i] / radii_[i]);
  }
  if (rho_squared <= 1.0) return;
  // The nearest point is p_i = r_i^2 y_i / (r_i^2 + t) with t >= 0 the root of
  // f(t) = sum_i (r_i y_i / (r_i^2 + t))^2 - 1, which is convex and decreasing: Newton from a
  // point left of the root climbs to it monotonically. At t0 = max_i (r_i |y_i| - r_i^2) no
  // term exceeds 1 and one equals 1, so 0 <= f(t0) <= n - 1: a start close to the root.
  double t = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    t = std::max(t, radii_[i] * std::abs(x[i]) - radii_[i] * radii_[i]);
  for (int iteration = 0; iteration < 100; ++iteration) {
    double f = -1.0, slope = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      if (radii_[i] == 0.0) continue;
      const double term = radii_[i] * x[i] / (radii_[i] * radii_[i] + t);
      f += term * term;
      slope -= 2.0 * term * term / (radii_[i] * radii_[i] + t);
    }
    const double dt = -f / slope;
    if (!(dt > std::numeric_limits<double>::epsilon() * t)) break;
    t += dt;
  }
  rho_squared = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (radii_[i] == 0.0) continue;
    x[i] *= radii_[i] * radii_[i] / (radii_[i] * radii_[i] + t);
    rho_squared += (x[i] / radii_[i]) * (x[i] / radii_[i]);
  }
  // The root is approached from inside f > 0, i.e. from outside the ellipsoid; the last
  // rounding error is removed radially.
  if (rho_squared > 1.0) x /= std::sqrt(rho_squared);
}

}  // namespace wbik
