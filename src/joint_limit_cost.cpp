#include "wbik/joint_limit_cost.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/cost.hpp"
#include "wbik/detail/compiler.hpp"

namespace wbik {

JointLimitCost::JointLimitCost(const Model& model)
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

void JointLimitCost::setWeights(const Eigen::Ref<const Eigen::VectorXd>& weights) {
  if (weights.size() != weight_.size() || !weights.allFinite() || (weights.array() < 0.0).any())
    throw std::invalid_argument("JointLimitCost: weights must be nv finite values >= 0");
  weight_ = weights;
  updateSlopes();
}

double JointLimitCost::value(const Eigen::Ref<const Eigen::VectorXd>& q) const {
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

void JointLimitCost::gradient(const Eigen::Ref<const Eigen::VectorXd>& q,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  checkSize(q.size(), g.size());
  // Branch-free: which side a joint is on is not predictable from one call to the next.
  auto entry = [&](Eigen::Index i, double qi) {
    const double deviation = qi - zero_[i];
    return std::max(deviation, 0.0) * upper_slope_[i] + std::min(deviation, 0.0) * lower_slope_[i];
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

double JointLimitCost::value(const Model&, const Data&,
                             const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return value(q);
}

void JointLimitCost::gradient(const Model&, const Data&, const Eigen::Ref<const Eigen::VectorXd>& q,
                              Eigen::Ref<Eigen::VectorXd> g) const {
  gradient(q, g);
}

void JointLimitCost::checkSize(Eigen::Index q_size, Eigen::Index g_size) const {
  if (q_size != nq_ || g_size != zero_.size()) throwSize(q_size, g_size);
}

void JointLimitCost::throwSize(Eigen::Index q_size, Eigen::Index g_size) const {
  throw std::invalid_argument("JointLimitCost: q and the gradient need " + std::to_string(nq_) +
                              " (nq) and " + std::to_string(zero_.size()) + " (nv) entries, got " +
                              std::to_string(q_size) + " and " + std::to_string(g_size));
}

double JointLimitCost::normalisedDeviation(Eigen::Index i, double qi) const {
  const double span = qi >= zero_[i] ? upper_span_[i] : lower_span_[i];
  return span > 0.0 ? (qi - zero_[i]) / span : 0.0;
}

void JointLimitCost::updateSlopes() {
  auto slope = [](double w, double span) { return span > 0.0 ? w / (span * span) : 0.0; };
  upper_slope_.resize(weight_.size());
  lower_slope_.resize(weight_.size());
  for (Eigen::Index i = 0; i < weight_.size(); ++i) {
    upper_slope_[i] = slope(weight_[i], upper_span_[i]);
    lower_slope_[i] = slope(weight_[i], lower_span_[i]);
  }
}

}  // namespace wbik
