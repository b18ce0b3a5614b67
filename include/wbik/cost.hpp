#pragma once
// A scalar optimisation criterion H(q). Its gradient is projected into the null space (eq. 2) and
// mapped into task intervals (eq. 9); joint-limit avoidance is one, collision distance another.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

class Cost {
 public:
  virtual ~Cost() = default;
  /// H at q; `data` holds the forward kinematics at q (costs of joint values may ignore it).
  virtual double value(const Model& model, const Data& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) const = 0;
  /// (dH/dq)^T, nv entries: the exact gradient of value(). No allocation.
  virtual void gradient(const Model& model, const Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q,
                        Eigen::Ref<Eigen::VectorXd> gradient) const = 0;
  /// As Task::framesRead: appends the frames value() and gradient() read and returns true; the
  /// default, false, means any pose in Data.
  virtual bool framesRead(std::vector<int>& frames) const;
  /// Model::id() of the model the cost was built for, 0 when it does not say (costs of your own
  /// may call setModel()). The solver refuses a cost of another model at construction.
  std::uint64_t modelId() const { return model_id_; }

 protected:
  void setModel(const Model& model) { model_id_ = model.id(); }

 private:
  std::uint64_t model_id_ = 0;
};

}  // namespace wbik
