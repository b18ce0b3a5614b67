#pragma once
// Joint-limit avoidance (eq. 4): the squared deviation of each coordinate from its zero point,
// normalised by the distance from the zero point to the limit on the side the joint is on.

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/cost.hpp"
#include "wbik/detail/compiler.hpp"

namespace wbik {

class JointLimitCost : public Cost {
 public:
  /// Uses the model's limits and zero points; unbounded coordinates (continuous joints, floating
  /// bases) and coordinates with a zero-width side contribute nothing. Its vectors (weights,
  /// gradient) are per velocity coordinate (nv); q has nq entries.
  explicit JointLimitCost(const Model& model);

  /// Per-coordinate weights (nv; >= 0; 0 leaves a coordinate out, e.g. a floating base's).
  void setWeights(const Eigen::Ref<const Eigen::VectorXd>& weights);
  const Eigen::VectorXd& weights() const { return weight_; }
  /// The size of the q it takes (the model's nq; weights and gradients have nv entries).
  Eigen::Index nq() const { return nq_; }

  /// H = 1/2 sum_i w_i ((q_i - q0_i) / (q_lim,i - q0_i))^2, q_lim the limit on q_i's side (eq. 4).
  /// Throws std::invalid_argument unless q has nq entries.
  double value(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// dH/dq_i = w_i (q_i - q0_i) / (q_lim,i - q0_i)^2. Eq. 4 prints the denominator unsquared; the
  /// square is what makes this the gradient of the cost the paper describes. Throws
  /// std::invalid_argument unless q has nq entries and g nv (two compares; the solver's calls fit).
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> g) const;

  double value(const Model&, const Data&,
               const Eigen::Ref<const Eigen::VectorXd>& q) const override;
  void gradient(const Model&, const Data&, const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::VectorXd> g) const override;
  /// Reads only q.
  bool framesRead(std::vector<int>&) const override { return true; }

 private:
  void checkSize(Eigen::Index q_size, Eigen::Index g_size) const;
  [[noreturn]] WBIK_NOINLINE void throwSize(Eigen::Index q_size, Eigen::Index g_size) const;
  double normalisedDeviation(Eigen::Index i, double qi) const;

  // w / span^2 per side (0 for a zero-width side), so that the gradient needs no division.
  void updateSlopes();

  std::vector<int> position_index_;  // of each velocity coordinate; -1: a floating joint's
  bool identity_;                    // no floating joint: velocity coordinate i is q[i]
  Eigen::Index nq_;
  Eigen::VectorXd zero_, upper_span_, lower_span_, weight_, upper_slope_, lower_slope_;
};

}  // namespace wbik
