#pragma once
// Sampling configurations inside a model's limits: for tests, benchmarks and sampling-based
// start points of an IK.

#include <Eigen/Core>
#include <random>

#include "wbik/model.hpp"

namespace wbik {

/// A configuration drawn uniformly inside the limits, `margin` (a fraction of each range) away
/// from them; coordinates without limits (continuous joints, floating bases) in [-pi, pi].
template <typename RandomEngine>
Eigen::VectorXd randomConfiguration(const Model& model, RandomEngine& rng, double margin = 0.0) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    double lo = -3.14159265358979323846, hi = 3.14159265358979323846;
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
