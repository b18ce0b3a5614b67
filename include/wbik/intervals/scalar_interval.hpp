#pragma once
// The interval [lower, upper] around the reference of a task with a 1-D command: the 1-D
// attitude angle, a joint task, a single position coordinate. It is the one-axis box of eq. 10,
// with limits that need not be symmetric. (For one axis of a larger task, give a BoxInterval
// zero limits on the other axes.)

#include <Eigen/Core>

#include "wbik/intervals/box_interval.hpp"

namespace wbik {

class ScalarInterval : public BoxInterval {
 public:
  /// x_cmd in [x_ref + lower, x_ref + upper], lower <= 0 <= upper; alpha of eq. 10 = rate * dt
  /// (`rate` per second, `dt` the control period in s).
  ScalarInterval(double lower, double upper, double rate, double dt);

  /// Throws std::invalid_argument, keeping the previous limits, unless lower <= 0 <= upper.
  /// A narrower interval holds the displacement inside at once. No allocation.
  void setLimits(double lower, double upper);

  double lower() const { return lowerLimits()[0]; }
  double upper() const { return upperLimits()[0]; }
  /// x_cmd - x_ref after the last apply() (0 before bind()).
  double offset() const;
};

}  // namespace wbik
