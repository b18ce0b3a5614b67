#include "wbik/tasks/axes.hpp"

#include <array>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace wbik {

Axes::Axes(std::initializer_list<Axis> axes) : mask_(0u) {
  for (Axis a : axes) {
    if (static_cast<unsigned>(a) > 2u)
      throw std::invalid_argument("Axes: an axis must be Axis::X, Axis::Y or Axis::Z");
    const unsigned bit = 1u << static_cast<unsigned>(a);
    if (mask_ & bit) throw std::invalid_argument("Axes: an axis is listed twice");
    mask_ |= bit;
  }
  if (mask_ == 0u) throw std::invalid_argument("Axes: select at least one axis");
}

Axes Axes::fromMask(unsigned mask) {
  if (mask == 0u || (mask & ~(kX | kY | kZ)) != 0u)
    throw std::invalid_argument("Axes: mask " + std::to_string(mask) +
                                " is not a non-empty combination of kX=1, kY=2, kZ=4");
  Axes a;
  a.mask_ = mask;
  return a;
}

int Axes::count() const {
  return static_cast<int>((mask_ & 1u) + ((mask_ >> 1) & 1u) + ((mask_ >> 2) & 1u));
}

std::array<int, 3> Axes::indices() const {
  std::array<int, 3> rows{{0, 0, 0}};
  int k = 0;
  for (int i = 0; i < 3; ++i)
    if ((mask_ >> i) & 1u) rows[static_cast<std::size_t>(k++)] = i;
  return rows;
}

std::string Axes::toString() const {
  std::string s;
  for (int i = 0; i < 3; ++i)
    if ((mask_ >> i) & 1u) s += static_cast<char>('x' + i);
  return s;
}

}  // namespace wbik
