#pragma once
// The interval unit tests state eq. 10-13 per step, as the paper does: a control period of one
// second makes an interval's rate its per-step width alpha, and an infinite speed switches the
// default cap off. The default cap has tests of its own.

#include <limits>

namespace wbik_test {

constexpr double kPerStep = 1.0;  // s: rate (per s) * kPerStep = alpha (per step)
constexpr double kUncapped = std::numeric_limits<double>::infinity();

}  // namespace wbik_test
