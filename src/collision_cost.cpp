#include "wbik/collision_cost.hpp"

#include <Eigen/Core>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wbik/collision/collision_model.hpp"
#include "wbik/collision/distance_derivative.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/cost.hpp"
#include "wbik/kinematics.hpp"

namespace wbik {

CollisionCost::CollisionCost(const Model& model, collision::CollisionModel collision,
                             double safety_distance, double weight)
    : collision_(std::move(collision)), safety_(safety_distance), weight_(weight) {
  if (!(safety_distance > 0.0) || !std::isfinite(safety_distance))
    throw std::invalid_argument("CollisionCost: the safety distance must be finite and > 0");
  if (!(weight >= 0.0) || !std::isfinite(weight))
    throw std::invalid_argument("CollisionCost: the weight must be finite and >= 0");
  if (collision_.frameNames().size() != static_cast<std::size_t>(model.numFrames()))
    throw std::invalid_argument("CollisionCost: the collision model was built for another model");
  frames_ = collision_.framesWithShapes();
  setModel(model);
}

bool CollisionCost::setObstaclePose(int shape, const Eigen::Isometry3d& pose) {
  return collision_.setObstaclePose(shape, pose);
}

double CollisionCost::value(const Model&, const Data& data,
                            const Eigen::Ref<const Eigen::VectorXd>&) const {
  double h = 0.0;
  collision::forEachPairCloserThan(collision_, data.frame_pose, safety_,
                                   [&](int, const collision::DistanceResult& r) {
                                     const double s = (safety_ - r.distance) / safety_;
                                     h += 0.5 * weight_ * s * s;
                                   });
  return h;
}

void CollisionCost::gradient(const Model& model, const Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>&,
                             Eigen::Ref<Eigen::VectorXd> g) const {
  g.setZero();
  const auto& shapes = collision_.shapes();
  const auto& pairs = collision_.pairs();
  collision::forEachPairCloserThan(
      collision_, data.frame_pose, safety_, [&](int p, const collision::DistanceResult& r) {
        const double slope = -weight_ * (safety_ - r.distance) / (safety_ * safety_);
        const collision::CollisionPair& pair = pairs[static_cast<std::size_t>(p)];
        collision::addPointDistanceDerivative(model, data,
                                              shapes[static_cast<std::size_t>(pair.second)].frame,
                                              r.point_b, r.normal, slope, g);
        collision::addPointDistanceDerivative(model, data,
                                              shapes[static_cast<std::size_t>(pair.first)].frame,
                                              r.point_a, r.normal, -slope, g);
      });
}

bool CollisionCost::framesRead(std::vector<int>& frames) const {
  frames.insert(frames.end(), frames_.begin(), frames_.end());
  return true;
}

}  // namespace wbik
