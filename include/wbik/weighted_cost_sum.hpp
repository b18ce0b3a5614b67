#pragma once
// A weighted sum of costs as one cost, H = sum_i w_i H_i: e.g. joint limits and collisions in
// the null space and the intervals together. The terms are not owned and must outlive the sum.

#include <Eigen/Core>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wbik/cost.hpp"
#include "wbik/errors.hpp"

namespace wbik {

class WeightedCostSum : public Cost {
 public:
  explicit WeightedCostSum(const Model& model) : scratch_(Eigen::VectorXd::Zero(model.nv())) {
    setModel(model);
  }

  /// Adds w * cost (w finite, >= 0; a cost of the same model). Set-up only.
  WeightedCostSum& add(const Cost& cost, double weight = 1.0) {
    if (!(weight >= 0.0) || !std::isfinite(weight))
      throw std::invalid_argument("WeightedCostSum: weights must be finite and >= 0");
    if (cost.modelId() != 0 && cost.modelId() != modelId())
      throw ModelError("WeightedCostSum: a term was built for another model than the sum");
    terms_.emplace_back(&cost, weight);
    return *this;
  }
  /// The terms are kept by reference: a temporary would dangle.
  WeightedCostSum& add(Cost&&, double = 1.0) = delete;
  std::size_t size() const { return terms_.size(); }

  double value(const Model& model, const Data& data,
               const Eigen::Ref<const Eigen::VectorXd>& q) const override {
    double h = 0.0;
    for (const auto& [cost, w] : terms_)
      h += w * cost->value(model, data, q);
    return h;
  }
  void gradient(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::VectorXd> g) const override {
    g.setZero();
    for (const auto& [cost, w] : terms_) {
      cost->gradient(model, data, q, scratch_);
      g += w * scratch_;
    }
  }
  /// The union of the terms' frames; false (any pose) if one term does not say.
  bool framesRead(std::vector<int>& frames) const override {
    bool known = true;
    for (const auto& term : terms_)
      known = term.first->framesRead(frames) && known;
    return known;
  }

 private:
  std::vector<std::pair<const Cost*, double>> terms_;
  mutable Eigen::VectorXd scratch_;  // one term's gradient, sized once
};

}  // namespace wbik
