#include "wbik/intervals/scalar_interval.hpp"

#include <Eigen/Core>

#include "wbik/intervals/box_interval.hpp"

namespace wbik {

ScalarInterval::ScalarInterval(double lower, double upper, double rate, double dt)
    : BoxInterval("ScalarInterval", Eigen::Matrix<double, 1, 1>(lower),
                  Eigen::Matrix<double, 1, 1>(upper), rate, dt) {}

void ScalarInterval::setLimits(double lower, double upper) {
  BoxInterval::setLimits(Eigen::Matrix<double, 1, 1>(lower), Eigen::Matrix<double, 1, 1>(upper));
}

double ScalarInterval::offset() const {
  return displacement().size() == 1 ? displacement()[0] : 0.0;
}

}  // namespace wbik
