#pragma once
// What a step reports about the joint limits: the task scale s, whether the
// null-space term was cut, and the saturated coordinates with the limit that holds each. Fixed
// capacity, so that a status is a plain value that costs no allocation; describe() writes a
// line for logs into a caller's buffer.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace wbik {

/// The limit that gives a coordinate's bound on q-dot (joint_velocity_bounds.hpp).
enum class LimitKind : std::uint8_t { Position, Velocity, Acceleration };
enum class BoundSide : std::uint8_t { Lower, Upper };

const char* toString(LimitKind kind);

// No default member initialisers: a status is made on every step, and only the first `count`
// entries of its list are ever read.
struct SaturatedCoordinate {
  std::int32_t dof;
  LimitKind limit;
  BoundSide side;
};

struct SaturationReport {
  /// Coordinates listed at most; `count` may be larger (then only the first are listed).
  static constexpr int kCapacity = 64;

  // User-provided, so that a `const SolverStatus status;` compiles while the list itself is left
  // uninitialised (only the first `count` entries are ever read).
  SaturationReport() { task_scales.fill(1.0); }

  /// The smallest factor a task's velocity was scaled by (1: the tasks are met as without
  /// limits). Tasks are scaled in the reverse of the task set's order: the first task scaled
  /// below 1 is `first_scaled_task` (-1: none), every earlier one is met in full.
  double task_scale = 1.0;
  int first_scaled_task = -1;
  /// The scale of each of the first kTaskCapacity tasks of the task set (1 for inactive ones).
  static constexpr int kTaskCapacity = 16;
  std::array<double, kTaskCapacity> task_scales;
  /// The limits took a direction away from a task, whose rows then went on damped (max_damping):
  /// that direction lags while the rest of the task is met.
  bool rank_lost = false;
  /// False when the null-space term (joint-limit cost) had to be reduced to fit the limits.
  bool full_null_space = true;
  /// Coordinates held at a bound of their q-dot box, in the order the solve fixed them.
  int count = 0;
  std::array<SaturatedCoordinate, kCapacity> coordinates;

  bool active() const { return count > 0; }
  int listed() const { return count < kCapacity ? count : kCapacity; }
  void clear();
  void add(int dof, LimitKind limit, BoundSide side);
};

/// One line such as "task scale 0.734, null space cut, 2 saturated: head_1 (velocity, upper),
/// arm_left_4 (position, lower)" into `out` (always terminated, truncated to `size`); returns the
/// length it needed. `names` maps a coordinate to its name (e.g. Model::velocityNames()); may be
/// null (then indices are printed). No allocation.
template <typename Names>
inline int describe(const SaturationReport& report, const Names* names, char* out,
                    std::size_t size) {
  if (size == 0) return 0;
  out[0] = '\0';
  std::size_t used = 0;
  int needed = 0;
  auto put = [&](const char* format, auto... args) {
    const int n = std::snprintf(out + used, size - used, format, args...);
    if (n < 0) return;
    needed += n;
    used = std::min(size - 1, used + static_cast<std::size_t>(n));
  };
  put("task scale %.3f", report.task_scale);
  if (report.first_scaled_task >= 0) put(" from task %d on", report.first_scaled_task);
  if (report.rank_lost) put("%s", ", a task direction lost (damped)");
  if (!report.full_null_space) put("%s", ", null space cut");
  if (report.count == 0) {
    put("%s", ", no limit active");
    return needed;
  }
  put(", %d saturated:", report.count);
  for (int k = 0; k < report.listed(); ++k) {
    const SaturatedCoordinate& c = report.coordinates[static_cast<std::size_t>(k)];
    const char* side = c.side == BoundSide::Upper ? "upper" : "lower";
    if (names && c.dof >= 0 && static_cast<std::size_t>(c.dof) < names->size())
      put(" %s (%s, %s)%s", (*names)[static_cast<std::size_t>(c.dof)].c_str(), toString(c.limit),
          side, k + 1 < report.listed() ? "," : "");
    else
      put(" %d (%s, %s)%s", c.dof, toString(c.limit), side, k + 1 < report.listed() ? "," : "");
  }
  if (report.count > report.listed()) put(" and %d more", report.count - report.listed());
  return needed;
}

/// describe() into a std::string, for logs outside the control loop (it allocates).
template <typename Names>
inline std::string toString(const SaturationReport& report, const Names& names) {
  char buffer[1024];
  const int needed = describe(report, &names, buffer, sizeof buffer);
  if (needed < static_cast<int>(sizeof buffer)) return buffer;
  std::string line(static_cast<std::size_t>(needed) + 1, '\0');
  describe(report, &names, &line[0], line.size());
  line.resize(static_cast<std::size_t>(needed));
  return line;
}

}  // namespace wbik
