#include "wbik/intervals/box_interval.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/vector_interval.hpp"

namespace wbik {

BoxInterval::BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& half_sizes, double rate,
                         double dt)
    : VectorInterval("BoxInterval", rate, dt) {
  setHalfSizes(half_sizes);
}

BoxInterval::BoxInterval(const Eigen::Ref<const Eigen::VectorXd>& lower,
                         const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt)
    : BoxInterval("BoxInterval", lower, upper, rate, dt) {}

void BoxInterval::setHalfSizes(const Eigen::Ref<const Eigen::VectorXd>& half_sizes) {
  checkSize(half_sizes.size(), half_sizes.size());
  for (Eigen::Index i = 0; i < half_sizes.size(); ++i)
    if (!(half_sizes[i] >= 0.0))
      throw std::invalid_argument(std::string(kind()) + ": half-size " + std::to_string(i) +
                                  " must be >= 0, got " + std::to_string(half_sizes[i]));
  upper_ = half_sizes;
  lower_ = -upper_;
  setWidth(narrowestWidth());
  clipDisplacement();
}

void BoxInterval::setLimits(const Eigen::Ref<const Eigen::VectorXd>& lower,
                            const Eigen::Ref<const Eigen::VectorXd>& upper) {
  checkSize(lower.size(), upper.size());
  for (Eigen::Index i = 0; i < lower.size(); ++i)
    if (!(lower[i] <= 0.0 && upper[i] >= 0.0))
      throw std::invalid_argument(std::string(kind()) + ": limits of axis " + std::to_string(i) +
                                  " must satisfy lower <= 0 <= upper, got [" +
                                  std::to_string(lower[i]) + ", " + std::to_string(upper[i]) + "]");
  lower_ = lower;
  upper_ = upper;
  setWidth(narrowestWidth());
  clipDisplacement();
}

BoxInterval::BoxInterval(const char* kind, const Eigen::Ref<const Eigen::VectorXd>& lower,
                         const Eigen::Ref<const Eigen::VectorXd>& upper, double rate, double dt)
    : VectorInterval(kind, rate, dt) {
  setLimits(lower, upper);
}

void BoxInterval::slowDown(const Eigen::VectorXd& displacement,
                           Eigen::Ref<Eigen::VectorXd> step) const {
  // Per axis, the band is a fraction of the extent of the side the step goes to. Selected
  // without a branch: the sign of a step changes unpredictably from step to step.
  const double band = slowDownBand();
  for (Eigen::Index i = 0; i < step.size(); ++i) {
    const bool up = step[i] > 0.0;
    const double remaining = up ? upper_[i] - displacement[i] : displacement[i] - lower_[i];
    const double extent = up ? upper_[i] : -lower_[i];
    step[i] *= slowDownFactor(remaining, band * extent);
  }
}

void BoxInterval::clip(Eigen::Ref<Eigen::VectorXd> displacement) const {
  // Fig. 5: each axis is clipped on its own.
  for (Eigen::Index i = 0; i < displacement.size(); ++i)
    displacement[i] = std::min(std::max(displacement[i], lower_[i]), upper_[i]);
}

double BoxInterval::narrowestWidth() const {
  double width = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    const double w = upper_[i] - lower_[i];
    if (w > 0.0 && w < width) width = w;
  }
  return width;
}

void BoxInterval::checkSize(Eigen::Index lower_size, Eigen::Index upper_size) const {
  if (lower_size != upper_size)
    throw std::invalid_argument(std::string(kind()) + ": " + std::to_string(lower_size) +
                                " lower but " + std::to_string(upper_size) + " upper limits");
  if (isBound() && lower_size != displacement().size())
    throw std::invalid_argument(std::string(kind()) + ": " + std::to_string(lower_size) +
                                " limits for a task that commands " +
                                std::to_string(displacement().size()) + " values");
}

}  // namespace wbik
