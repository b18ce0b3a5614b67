#include "wbik/weighted_cost_sum.hpp"

#include <Eigen/Core>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wbik/cost.hpp"
#include "wbik/errors.hpp"

namespace wbik {

WeightedCostSum::WeightedCostSum(const Model& model) : scratch_(Eigen::VectorXd::Zero(model.nv())) {
  setModel(model);
}

WeightedCostSum& WeightedCostSum::add(const Cost& cost, double weight) {
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("WeightedCostSum: weights must be finite and >= 0");
  if (cost.modelId() != 0 && cost.modelId() != modelId())
    throw ModelError("WeightedCostSum: a term was built for another model than the sum");
  terms_.emplace_back(&cost, weight);
  return *this;
}

double WeightedCostSum::value(const Model& model, const Data& data,
                              const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double h = 0.0;
  for (const auto& [cost, w] : terms_)
    h += w * cost->value(model, data, q);
  return h;
}

void WeightedCostSum::gradient(const Model& model, const Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& q,
                               Eigen::Ref<Eigen::VectorXd> g) const {
  g.setZero();
  for (const auto& [cost, w] : terms_) {
    cost->gradient(model, data, q, scratch_);
    g += w * scratch_;
  }
}

bool WeightedCostSum::framesRead(std::vector<int>& frames) const {
  bool known = true;
  for (const auto& term : terms_)
    known = term.first->framesRead(frames) && known;
  return known;
}

}  // namespace wbik
