#pragma once
// Which Cartesian components a position-type task controls: leaving an axis out frees it for the
// null-space criteria instead of pinning it to an arbitrary value.

#include <array>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace wbik {

enum class Axis : unsigned { X = 0, Y = 1, Z = 2 };

/// A non-empty subset of {x, y, z}. The rows of a task always come in x, y, z order, whatever the
/// order the axes were listed in.
class Axes {
 public:
  static constexpr unsigned kX = 1u, kY = 2u, kZ = 4u;

  /// All three axes.
  constexpr Axes() : mask_(kX | kY | kZ) {}
  /// E.g. Axes{Axis::X, Axis::Y}. Throws std::invalid_argument for an empty list or a repeated
  /// axis.
  Axes(std::initializer_list<Axis> axes) : mask_(0u) {
    for (Axis a : axes) {
      if (static_cast<unsigned>(a) > 2u)
        throw std::invalid_argument("Axes: an axis must be Axis::X, Axis::Y or Axis::Z");
      const unsigned bit = 1u << static_cast<unsigned>(a);
      if (mask_ & bit) throw std::invalid_argument("Axes: an axis is listed twice");
      mask_ |= bit;
    }
    if (mask_ == 0u) throw std::invalid_argument("Axes: select at least one axis");
  }
  /// From a bitmask of kX, kY, kZ, e.g. Axes::fromMask(Axes::kX | Axes::kZ).
  static Axes fromMask(unsigned mask) {
    if (mask == 0u || (mask & ~(kX | kY | kZ)) != 0u)
      throw std::invalid_argument("Axes: mask " + std::to_string(mask) +
                                  " is not a non-empty combination of kX=1, kY=2, kZ=4");
    Axes a;
    a.mask_ = mask;
    return a;
  }
  static Axes all() { return Axes(); }
  /// x and y: the ground-plane part, e.g. of the centre of mass.
  static Axes horizontal() { return fromMask(kX | kY); }

  unsigned mask() const { return mask_; }
  bool contains(Axis a) const { return (mask_ >> static_cast<unsigned>(a)) & 1u; }
  int count() const {
    return static_cast<int>((mask_ & 1u) + ((mask_ >> 1) & 1u) + ((mask_ >> 2) & 1u));
  }
  /// The selected component indices (0 = x, 1 = y, 2 = z) in increasing order; the first
  /// count() entries are meaningful.
  std::array<int, 3> indices() const {
    std::array<int, 3> rows{{0, 0, 0}};
    int k = 0;
    for (int i = 0; i < 3; ++i)
      if ((mask_ >> i) & 1u) rows[static_cast<std::size_t>(k++)] = i;
    return rows;
  }
  /// "xyz", "xy", "z", ...: for task names and messages.
  std::string toString() const {
    std::string s;
    for (int i = 0; i < 3; ++i)
      if ((mask_ >> i) & 1u) s += static_cast<char>('x' + i);
    return s;
  }

  friend bool operator==(Axes a, Axes b) { return a.mask_ == b.mask_; }
  friend bool operator!=(Axes a, Axes b) { return a.mask_ != b.mask_; }

 private:
  unsigned mask_;
};

}  // namespace wbik
