#pragma once
// The joint velocity of eq. 2 inside a box lo <= qdot <= hi per coordinate, on the packed
// problem of the solver: m task rows J over the packed columns with their W^-1, the diagonal
// regularisation R of J W^-1 J^T (row softness, singularity damping), the task velocity xdot and
// the null-space velocity qn = -alpha W^-1 grad.
//
// Two levels, the tasks before the null-space term:
//  1. The largest task scale s in [0, 1] for which J qdot = s xdot has a solution in the box, and
//     the solution of least W-norm, min 1/2 qdot^T W qdot, among them. It follows the solution
//     of that box-constrained problem as s grows from 0 (a parametric active set): a free
//     coordinate that reaches a bound is fixed there, a fixed one whose multiplier changes sign
//     is released. It stops at s = 1 or where fixing the next coordinate would leave the free
//     columns unable to span the task rows (then no larger s is feasible). Unlike greedy
//     saturation in the null space, which never releases, this is scale-optimal.
//     With the rows split into tasks (task_row_ends), this runs task by task in their order, as
//     the prioritised form of saturation in the null space: task k gets the largest s_k with
//     J_k qdot = s_k xdot_k while the rows of tasks 0..k-1 keep the velocity they reached, so a
//     limit that stops a later task (the gaze) leaves the earlier ones (the hands) whole. With
//     every task feasible at s = 1 this is the same qdot as one solve of all rows: the least-norm
//     point of nested affine sets, reached one set at a time.
//     With rank_loss_damping > 0 a task's path does not stop where fixing a coordinate would
//     leave the free columns short of one of its directions (where plain saturation in the null
//     space stops): the coordinate is fixed all the same and the task's own rows turn soft, damped
//     least squares with lambda^2 on their diagonal (the earlier tasks' rows stay hard), and the
//     path goes on to s = 1. The direction the limits took away then lags while the rest of the
//     task goes on: a hand whose elbow is at its limit slides along it instead of stopping. The
//     task's scale is still the largest s met exactly; the result says that the damping was
//     engaged.
//  2. The null-space term moved toward qn within the freedom the task leaves: qdot + beta d,
//     d = P (qn - qdot) with P the W^-1-weighted projector onto the null space of the free
//     columns, beta as large as the box allows; the coordinate that stops it is fixed at its
//     bound and the rest continues (saturation in the null space, one level lower).
// When zero velocity is outside the box (acceleration limits, a start outside the position
// limits) s scales from the box's point nearest zero, q0, to the task: J qdot = s xdot +
// (1 - s) J q0. Never fails; no allocation after construction.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace wbik {

struct SaturatedSolveProblem {
  int rows = 0;                      // m
  const double* jacobian = nullptr;  // column c at jacobian + c * stride, m entries
  Eigen::Index stride = 0;
  const int* columns = nullptr;  // the packed coordinates
  int num_columns = 0;
  const double* weights = nullptr;              // W^-1 of each packed column
  const double* regularization = nullptr;       // m entries added to the diagonal of J W^-1 J^T
  const double* task_velocity = nullptr;        // m entries
  const double* null_space_velocity = nullptr;  // per coordinate (indexed by c)
  const double* lower = nullptr;                // per coordinate: the box
  const double* upper = nullptr;
  /// One past the last row of each task, ascending, the last = rows; null: all rows one task.
  const int* task_row_ends = nullptr;
  int num_tasks = 0;
  /// lambda^2 on a task's rows once saturation has left it short of a direction; 0 stops there.
  double rank_loss_damping = 0.0;
  /// Per row, or null: added to the diagonal while the row's task is solved (from the start of
  /// its path; the rows of the earlier tasks keep only `regularization`), so that a task whose
  /// rows depend on earlier ones gets their damped least squares in the earlier ones' null space
  /// instead of a singular system (priority levels, distance constraints).
  const double* row_damping = nullptr;
};

struct SaturatedSolveResult {
  /// The smallest of the tasks' scales (SaturatedSolve::taskScale).
  double task_scale = 1.0;
  /// Some task went on damped after the limits took one of its directions away.
  bool rank_lost = false;
  bool full_null_space = true;
  /// Active-set changes of both levels; the cap (4 nv + 8 each) is a guard against cycling on
  /// degenerate problems, after which the last feasible point is returned.
  int iterations = 0;
};

enum class BoundState : std::uint8_t { Free, AtLower, AtUpper };

class SaturatedSolve {
 public:
  /// 1 - (leverage of a column) below this: fixing it would take the last support of a task
  /// direction from the free columns.
  static constexpr double kRankTolerance = 1e-10;

  SaturatedSolve(int max_rows, int nv);

  /// qdot[c] for every packed coordinate c (others untouched). Every qdot[c] is in its box.
  SaturatedSolveResult solve(const SaturatedSolveProblem& p, double* qdot);

  /// After solve(): the coordinate's place in the box, and the fixed ones in the order fixed.
  BoundState state(int c) const { return state_[static_cast<std::size_t>(c)]; }
  const std::vector<int>& fixedInOrder() const { return order_; }
  /// After solve(): the scale of task k (k < the problem's num_tasks, or 0 for one task).
  double taskScale(int k) const { return task_scales_[k]; }

 private:
  void fix(int c, BoundState side, double value);
  void release(int c);
  bool isFree(int c) const;

  const double* column(const SaturatedSolveProblem& p, int c) const;
  static double dot(int m, const double* a, const double* b);

  // (J_F W_F^-1 J_F^T + R) over the free columns into factor_; false when it is singular.
  bool factorFree(const SaturatedSolveProblem& p, int m);
  void solveInPlace(int m, double* b) const;

  // May coordinate c be fixed without the free columns losing a task direction? Its leverage
  // w_c J_c^T A_F^-1 J_c reaches 1 exactly when it is the last support of one.
  bool canFix(const SaturatedSolveProblem& p, int m, int c);

  // For the current sets: A_F y = s (xdot - J q0) + J q0 - J_S b_S = s y_task + y_rest, and per
  // column J_c^T y_task, J_c^T y_rest; the free ones move as qdot_c(s) = s slope_c + offset_c.
  bool evaluate(const SaturatedSolveProblem& p, int m);

  // The multiplier of a fixed coordinate's bound, dL/dqdot_c = b_c / w_c - J_c^T y(s), must stay
  // <= 0 at an upper bound (>= 0 at a lower one): sign * (g0 - s along) <= 0.
  double multiplierSign(int c) const;
  double multiplierOffset(int c) const { return bound_[c] / weight_of_[c] - rest_[c]; }

  // Fixing `entering` would leave the free columns short of a task direction: the path goes on
  // only if a fixed coordinate leaves in exchange (a pivot, as in the simplex method), one that
  // then moves into its box while the entering one's multiplier keeps its sign. Most recently
  // fixed first. False (sets as before) when none does: then no larger scale is feasible.
  bool exchange(const SaturatedSolveProblem& p, int m, int entering, BoundState side, double s);

  // The next task starts where the last one ended: q0 := the current qdot and the box shifted to
  // it. The coordinates the last task fixed start free (on their bound): the earlier rows are
  // held by J delta = 0, and the path fixes again at s = 0 what the next task pushes out.
  void startFromCurrent(const SaturatedSolveProblem& p);

  // Level 1 (see the top of the file) for rows [0, m) of which [0, first) keep J q0; leaves the
  // solution in qdot_ and returns s.
  double taskLevel(const SaturatedSolveProblem& p, int m, int first, int& iterations);

  // Level 2 (see the top of the file); true when the null-space term went in whole. Columns
  // with no task row (all zero in J) take qn clamped to their box on their own.
  bool nullSpaceLevel(const SaturatedSolveProblem& p, int m, int& iterations);

  int max_rows_;
  int num_tasks_ = 1;
  double damping_ = 0.0;  // on rows [damped_from_, m) of the current task after a loss of rank
  int damped_from_ = 0;
  Eigen::VectorXd gram_, factor_, inverse_diagonal_, column_, y_task_, y_rest_, offset_;
  Eigen::VectorXd shifted_task_, work_;
  std::vector<BoundState> state_;
  std::vector<bool> pinned_, decoupled_;
  std::vector<int> order_, free_columns_;
  Eigen::VectorXd free_weights_, weight_of_, zero_, bound_, slope_, offset_q_, qdot_, direction_;
  Eigen::VectorXd along_, rest_, origin_, shifted_lower_, shifted_upper_, task_scales_;
};

}  // namespace wbik
