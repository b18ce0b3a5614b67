#include "wbik/solver/saturation_report.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace wbik {

const char* toString(LimitKind kind) {
  switch (kind) {
    case LimitKind::Position:
      return "position";
    case LimitKind::Velocity:
      return "velocity";
    case LimitKind::Acceleration:
      return "acceleration";
  }
  return "?";
}

void SaturationReport::clear() {
  task_scale = 1.0;
  first_scaled_task = -1;
  task_scales.fill(1.0);
  rank_lost = false;
  full_null_space = true;
  count = 0;
}

void SaturationReport::add(int dof, LimitKind limit, BoundSide side) {
  if (count < kCapacity)
    coordinates[static_cast<std::size_t>(count)] =
        SaturatedCoordinate{static_cast<std::int32_t>(dof), limit, side};
  ++count;
}

}  // namespace wbik
