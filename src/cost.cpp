#include "wbik/cost.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

bool Cost::framesRead(std::vector<int>& frames) const {
  (void)frames;
  return false;
}

}  // namespace wbik
