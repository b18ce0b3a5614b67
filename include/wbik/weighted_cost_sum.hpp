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
  explicit WeightedCostSum(const Model& model);

  /// Adds w * cost (w finite, >= 0; a cost of the same model). Set-up only.
  WeightedCostSum& add(const Cost& cost, double weight = 1.0);
  /// The terms are kept by reference: a temporary would dangle.
  WeightedCostSum& add(Cost&&, double = 1.0) = delete;
  std::size_t size() const { return terms_.size(); }

  double value(const Model& model, const Data& data,
               const Eigen::Ref<const Eigen::VectorXd>& q) const override;
  void gradient(const Model& model, const Data& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::VectorXd> g) const override;
  /// The union of the terms' frames; false (any pose) if one term does not say.
  bool framesRead(std::vector<int>& frames) const override;

 private:
  std::vector<std::pair<const Cost*, double>> terms_;
  mutable Eigen::VectorXd scratch_;  // one term's gradient, sized once
};

}  // namespace wbik
