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
  explicit JointLimitCost(const Model& model)
      : position_index_(model.positionIndexOfVelocity()),
        identity_(model.nq() == model.nv()),
        nq_(model.nq()),
        zero_(model.nv()),
        upper_span_(model.nv()),
        lower_span_(model.nv()),
        weight_(Eigen::VectorXd::Ones(model.nv())) {
    setModel(model);
    for (int i = 0; i < model.nv(); ++i) {
      const int p = position_index_[static_cast<std::size_t>(i)];
      zero_[i] = p >= 0 ? model.zeroPoints()[p] : 0.0;
      upper_span_[i] = model.upperLimitOfVelocity(i) - zero_[i];
      lower_span_[i] = zero_[i] - model.lowerLimitOfVelocity(i);
      if (!model.velocityBounded(i)) weight_[i] = 0.0;
    }
    updateSlopes();
  }

  /// Per-coordinate weights (nv; >= 0; 0 leaves a coordinate out, e.g. a floating base's).
  void setWeights(const Eigen::Ref<const Eigen::VectorXd>& weights) {
    if (weights.size() != weight_.size() || !weights.allFinite() || (weights.array() < 0.0).any())
      throw std::invalid_argument("JointLimitCost: weights must be nv finite values >= 0");
    weight_ = weights;
    updateSlopes();
  }
  const Eigen::VectorXd& weights() const { return weight_; }
  /// The size of the q it takes (the model's nq; weights and gradients have nv entries).
  Eigen::Index nq() const { return nq_; }

  /// H = 1/2 sum_i w_i ((q_i - q0_i) / (q_lim,i - q0_i))^2, q_lim the limit on q_i's side (eq. 4).
  /// Throws std::invalid_argument unless q has nq entries.
  double value(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    checkSize(q.size(), zero_.size());
    double h = 0.0;
    for (Eigen::Index i = 0; i < zero_.size(); ++i) {
      const int p = position_index_[static_cast<std::size_t>(i)];
      if (p < 0) continue;
      const double s = normalisedDeviation(i, q[p]);
      h += 0.5 * weight_[i] * s * s;
    }
    return h;
  }

  /// dH/dq_i = w_i (q_i - q0_i) / (q_lim,i - q0_i)^2. Eq. 4 prints the denominator unsquared; the
  /// square is what makes this the gradient of the cost the paper describes. Throws
  /// std::invalid_argument unless q has nq entries and g nv (two compares; the solver's calls fit).
  void gradient(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> g) const {
    checkSize(q.size(), g.size());
    // Branch-free: which side a joint is on is not predictable from one call to the next.
    auto entry = [&](Eigen::Index i, double qi) {
      const double deviation = qi - zero_[i];
      return std::max(deviation, 0.0) * upper_slope_[i] +
             std::min(deviation, 0.0) * lower_slope_[i];
    };
    if (identity_) {
      for (Eigen::Index i = 0; i < g.size(); ++i)
        g[i] = entry(i, q[i]);
      return;
    }
    for (Eigen::Index i = 0; i < g.size(); ++i) {
      const int p = position_index_[static_cast<std::size_t>(i)];
      g[i] = p >= 0 ? entry(i, q[p]) : 0.0;  // a floating joint's coordinates have no limits
    }
  }

  double value(const Model&, const Data&,
               const Eigen::Ref<const Eigen::VectorXd>& q) const override {
    return value(q);
  }
  void gradient(const Model&, const Data&, const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::VectorXd> g) const override {
    gradient(q, g);
  }
  /// Reads only q.
  bool framesRead(std::vector<int>&) const override { return true; }

 private:
  void checkSize(Eigen::Index q_size, Eigen::Index g_size) const {
    if (q_size != nq_ || g_size != zero_.size()) throwSize(q_size, g_size);
  }
  [[noreturn]] WBIK_NOINLINE void throwSize(Eigen::Index q_size, Eigen::Index g_size) const {
    throw std::invalid_argument("JointLimitCost: q and the gradient need " + std::to_string(nq_) +
                                " (nq) and " + std::to_string(zero_.size()) +
                                " (nv) entries, got " + std::to_string(q_size) + " and " +
                                std::to_string(g_size));
  }
  double normalisedDeviation(Eigen::Index i, double qi) const {
    const double span = qi >= zero_[i] ? upper_span_[i] : lower_span_[i];
    return span > 0.0 ? (qi - zero_[i]) / span : 0.0;
  }

  // w / span^2 per side (0 for a zero-width side), so that the gradient needs no division.
  void updateSlopes() {
    auto slope = [](double w, double span) { return span > 0.0 ? w / (span * span) : 0.0; };
    upper_slope_.resize(weight_.size());
    lower_slope_.resize(weight_.size());
    for (Eigen::Index i = 0; i < weight_.size(); ++i) {
      upper_slope_[i] = slope(weight_[i], upper_span_[i]);
      lower_slope_[i] = slope(weight_[i], lower_span_[i]);
    }
  }

  std::vector<int> position_index_;  // of each velocity coordinate; -1: a floating joint's
  bool identity_;                    // no floating joint: velocity coordinate i is q[i]
  Eigen::Index nq_;
  Eigen::VectorXd zero_, upper_span_, lower_span_, weight_, upper_slope_, lower_slope_;
};

}  // namespace wbik
