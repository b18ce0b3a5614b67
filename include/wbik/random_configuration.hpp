#pragma once
// Sampling configurations inside a model's limits: for tests, benchmarks and sampling-based
// start points of an IK.

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "wbik/model.hpp"

namespace wbik {

/// A configuration drawn uniformly inside the limits, `margin` (a fraction of each range) away
/// from them; coordinates without limits (continuous joints, planar joints) in [-pi, pi]. A
/// floating joint's position is drawn in the box [-pi, pi]^3 and its rotation uniformly on SO(3)
/// (a unit quaternion by Shoemake's method).
template <typename RandomEngine>
Eigen::VectorXd randomConfiguration(const Model& model, RandomEngine& rng, double margin = 0.0) {
  constexpr double pi = 3.14159265358979323846;
  Eigen::VectorXd q(model.nq());
  const auto& velocity_of = model.velocityIndexOfPosition();
  for (int i = 0; i < model.nq(); ++i) {
    if (velocity_of[static_cast<std::size_t>(i)] < 0) {
      // The first of a floating joint's seven coordinates: x, y, z, qx, qy, qz, qw.
      for (int k = 0; k < 3; ++k)
        q[i + k] = std::uniform_real_distribution<double>(-pi, pi)(rng);
      const double u1 = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const double u2 = std::uniform_real_distribution<double>(0.0, 2.0 * pi)(rng);
      const double u3 = std::uniform_real_distribution<double>(0.0, 2.0 * pi)(rng);
      const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
      q[i + 3] = a * std::sin(u2);
      q[i + 4] = a * std::cos(u2);
      q[i + 5] = b * std::sin(u3);
      q[i + 6] = b * std::cos(u3);
      i += 6;
      continue;
    }
    double lo = -pi, hi = pi;
    if (model.bounded()[static_cast<std::size_t>(i)]) {
      const double m = margin * (model.upperLimits()[i] - model.lowerLimits()[i]);
      lo = model.lowerLimits()[i] + m;
      hi = model.upperLimits()[i] - m;
    }
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace wbik
