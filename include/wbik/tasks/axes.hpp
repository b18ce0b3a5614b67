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
  Axes(std::initializer_list<Axis> axes);
  /// From a bitmask of kX, kY, kZ, e.g. Axes::fromMask(Axes::kX | Axes::kZ).
  static Axes fromMask(unsigned mask);
  static Axes all() { return Axes(); }
  /// x and y: the ground-plane part, e.g. of the centre of mass.
  static Axes horizontal() { return fromMask(kX | kY); }

  unsigned mask() const { return mask_; }
  bool contains(Axis a) const { return (mask_ >> static_cast<unsigned>(a)) & 1u; }
  int count() const;
  /// The selected component indices (0 = x, 1 = y, 2 = z) in increasing order; the first
  /// count() entries are meaningful.
  std::array<int, 3> indices() const;
  /// "xyz", "xy", "z", ...: for task names and messages.
  std::string toString() const;

  friend bool operator==(Axes a, Axes b) { return a.mask_ == b.mask_; }
  friend bool operator!=(Axes a, Axes b) { return a.mask_ != b.mask_; }

 private:
  unsigned mask_;
};

}  // namespace wbik
