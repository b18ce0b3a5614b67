#include "wbik/solver/saturated_solve.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "wbik/detail/packed_ldlt.hpp"
#include "wbik/detail/weighted_gram.hpp"

namespace wbik {

SaturatedSolve::SaturatedSolve(int max_rows, int nv) : max_rows_(std::max(max_rows, 1)) {
  const int m = max_rows_;
  gram_.setZero((m + 1) * (m + 1));
  factor_.setZero(m * m);
  inverse_diagonal_.setZero(m);
  column_.setZero(m);
  y_task_.setZero(m);
  y_rest_.setZero(m);
  offset_.setZero(m);
  shifted_task_.setZero(m);
  work_.setZero(m);
  state_.assign(static_cast<std::size_t>(nv), BoundState::Free);
  pinned_.assign(static_cast<std::size_t>(nv), false);
  decoupled_.assign(static_cast<std::size_t>(nv), false);
  order_.reserve(static_cast<std::size_t>(nv));
  free_columns_.reserve(static_cast<std::size_t>(nv));
  free_weights_.setZero(nv);
  weight_of_.setZero(nv);
  zero_.setZero(nv);
  task_scales_.setOnes(m);
  bound_.setZero(nv);
  slope_.setZero(nv);
  offset_q_.setZero(nv);
  qdot_.setZero(nv);
  direction_.setZero(nv);
  along_.setZero(nv);
  origin_.setZero(nv);
  shifted_lower_.setZero(nv);
  shifted_upper_.setZero(nv);
  rest_.setZero(nv);
}

SaturatedSolveResult SaturatedSolve::solve(const SaturatedSolveProblem& p, double* qdot) {
  SaturatedSolveResult result;
  order_.clear();
  const int n = p.num_columns;
  // Level 1 runs in delta = qdot - q0, whose box contains zero.
  for (int k = 0; k < n; ++k) {
    const int c = p.columns[k];
    const std::size_t u = static_cast<std::size_t>(c);
    weight_of_[c] = p.weights[k];
    const double lo = p.lower[c], hi = p.upper[c];
    origin_[c] = std::min(std::max(0.0, lo), hi);
    shifted_lower_[c] = lo - origin_[c];
    shifted_upper_[c] = hi - origin_[c];
    pinned_[u] = !(lo < hi);
    state_[u] = BoundState::Free;
    qdot_[c] = 0.0;
    if (pinned_[u]) fix(c, BoundState::AtUpper, 0.0);
  }
  const int m = std::min(p.rows, max_rows_);
  num_tasks_ = p.task_row_ends && p.num_tasks > 0 ? std::min(p.num_tasks, max_rows_) : 1;
  for (int task = 0, begin = 0; task < num_tasks_; ++task) {
    const int end = num_tasks_ == 1 ? m : std::min(p.task_row_ends[task], m);
    if (end <= begin) {
      task_scales_[task] = 1.0;
      continue;
    }
    if (begin > 0) startFromCurrent(p);
    damping_ = 0.0;
    damped_from_ = begin;
    task_scales_[task] = taskLevel(p, end, begin, result.iterations);
    result.rank_lost |= damping_ > 0.0;
    result.task_scale = std::min(result.task_scale, task_scales_[task]);
    begin = end;
  }
  for (int k = 0; k < n; ++k) {
    const int c = p.columns[k];
    qdot_[c] += origin_[c];
    bound_[c] += origin_[c];
  }
  result.full_null_space = nullSpaceLevel(p, m, result.iterations);
  for (int k = 0; k < n; ++k) {
    const int c = p.columns[k];
    // The solves leave the free coordinates inside the box up to rounding.
    qdot[c] = std::min(std::max(qdot_[c], p.lower[c]), p.upper[c]);
  }
  return result;
}

void SaturatedSolve::fix(int c, BoundState side, double value) {
  state_[static_cast<std::size_t>(c)] = side;
  bound_[c] = value;
  qdot_[c] = value;
  order_.push_back(c);
}

void SaturatedSolve::release(int c) {
  state_[static_cast<std::size_t>(c)] = BoundState::Free;
  order_.erase(std::find(order_.begin(), order_.end(), c));
}

bool SaturatedSolve::isFree(int c) const {
  return state_[static_cast<std::size_t>(c)] == BoundState::Free;
}

const double* SaturatedSolve::column(const SaturatedSolveProblem& p, int c) const {
  return p.jacobian + c * p.stride;
}

double SaturatedSolve::dot(int m, const double* a, const double* b) {
  double sum = 0.0;
  for (int i = 0; i < m; ++i)
    sum += a[i] * b[i];
  return sum;
}

bool SaturatedSolve::factorFree(const SaturatedSolveProblem& p, int m) {
  free_columns_.clear();
  for (int k = 0; k < p.num_columns; ++k) {
    const int c = p.columns[k];
    if (!isFree(c)) continue;
    free_weights_[static_cast<Eigen::Index>(free_columns_.size())] = weight_of_[c];
    free_columns_.push_back(c);
  }
  double* A = gram_.data();
  detail::weightedGram(m, p.jacobian, p.stride, free_columns_.data(), free_weights_.data(),
                       static_cast<int>(free_columns_.size()), zero_.data(), A);
  for (int r = 0; r < m; ++r)
    A[r * m + r] += p.regularization[r];
  for (int r = damped_from_; r < m; ++r)
    A[r * m + r] += damping_;
  if (p.row_damping)
    for (int r = damped_from_; r < m; ++r)
      A[r * m + r] += p.row_damping[r];
  return detail::factorLdlt(m, A, 0.0, factor_.data(), inverse_diagonal_.data(), work_.data());
}

void SaturatedSolve::solveInPlace(int m, double* b) const {
  detail::solveLdlt(m, factor_.data(), inverse_diagonal_.data(), b);
}

bool SaturatedSolve::canFix(const SaturatedSolveProblem& p, int m, int c) {
  const double* Jc = column(p, c);
  for (int i = 0; i < m; ++i)
    column_[i] = Jc[i];
  solveInPlace(m, column_.data());
  const double leverage = weight_of_[c] * dot(m, Jc, column_.data());
  return 1.0 - leverage > kRankTolerance;
}

bool SaturatedSolve::evaluate(const SaturatedSolveProblem& p, int m) {
  if (!factorFree(p, m)) return false;
  y_rest_.head(m).setZero();
  for (int c : order_)
    y_rest_.head(m) -= bound_[c] * Eigen::Map<const Eigen::VectorXd>(column(p, c), m);
  y_task_.head(m) = shifted_task_.head(m);
  solveInPlace(m, y_task_.data());
  solveInPlace(m, y_rest_.data());
  for (int k = 0; k < p.num_columns; ++k) {
    const int c = p.columns[k];
    const double* Jc = column(p, c);
    along_[c] = dot(m, Jc, y_task_.data());
    rest_[c] = dot(m, Jc, y_rest_.data());
    slope_[c] = weight_of_[c] * along_[c];
    offset_q_[c] = weight_of_[c] * rest_[c];
  }
  return true;
}

double SaturatedSolve::multiplierSign(int c) const {
  return state_[static_cast<std::size_t>(c)] == BoundState::AtUpper ? 1.0 : -1.0;
}

bool SaturatedSolve::exchange(const SaturatedSolveProblem& p, int m, int entering, BoundState side,
                              double s) {
  const double entering_bound =
      side == BoundState::AtUpper ? shifted_upper_[entering] : shifted_lower_[entering];
  for (std::size_t r = order_.size(); r-- > 0;) {
    const int leaving = order_[r];
    if (pinned_[static_cast<std::size_t>(leaving)]) continue;
    const BoundState leaving_side = state_[static_cast<std::size_t>(leaving)];
    const double leaving_bound = bound_[leaving];
    release(leaving);
    fix(entering, side, entering_bound);
    if (evaluate(p, m)) {
      const double inward =
          leaving_side == BoundState::AtLower ? slope_[leaving] : -slope_[leaving];
      const double sign = multiplierSign(entering);
      const double g = sign * (multiplierOffset(entering) - s * along_[entering]);
      const double scale = 1e-9 * (1.0 + std::abs(multiplierOffset(entering)));
      if (inward >= -1e-12 * (1.0 + std::abs(slope_[leaving])) && g <= scale &&
          sign * along_[entering] >= -1e-12 * (1.0 + std::abs(along_[entering])))
        return true;
    }
    release(entering);
    fix(leaving, leaving_side, leaving_bound);
    qdot_[entering] = entering_bound;
  }
  return false;
}

void SaturatedSolve::startFromCurrent(const SaturatedSolveProblem& p) {
  order_.clear();
  for (int k = 0; k < p.num_columns; ++k) {
    const int c = p.columns[k];
    const double lo = p.lower[c], hi = p.upper[c];
    const double current = std::min(std::max(origin_[c] + qdot_[c], lo), hi);
    if (pinned_[static_cast<std::size_t>(c)]) {
      order_.push_back(c);
      bound_[c] = 0.0;
    } else {
      state_[static_cast<std::size_t>(c)] = BoundState::Free;
    }
    origin_[c] = current;
    shifted_lower_[c] = lo - current;
    shifted_upper_[c] = hi - current;
    qdot_[c] = 0.0;
  }
}

double SaturatedSolve::taskLevel(const SaturatedSolveProblem& p, int m, int first,
                                 int& iterations) {
  const int n = p.num_columns;
  // J q0, q0 the box's point nearest zero: the start of the path, s = 0.
  offset_.head(m).setZero();
  for (int k = 0; k < n; ++k) {
    const int c = p.columns[k];
    if (origin_[c] != 0.0)
      offset_.head(m) += origin_[c] * Eigen::Map<const Eigen::VectorXd>(column(p, c), m);
  }
  for (int i = 0; i < m; ++i)
    shifted_task_[i] = i < first ? 0.0 : p.task_velocity[i] - offset_[i];
  const int cap = 4 * n + 8;
  double s = 0.0, exact = 1.0;  // exact: the scale at which the task's rows turned soft
  int last_changed = -1;
  for (int iteration = 0;; ++iteration) {
    if (!evaluate(p, m)) return std::min(s, exact);  // no free column, no regularisation
    double next = 1.0;
    int event = -1;
    BoundState event_side = BoundState::Free;
    for (int k = 0; k < n; ++k) {
      const int c = p.columns[k];
      double t = std::numeric_limits<double>::infinity();
      BoundState side = BoundState::Free;
      if (isFree(c)) {
        // Where does qdot_c(s) reach a bound?
        if (slope_[c] > 0.0) {
          t = (shifted_upper_[c] - offset_q_[c]) / slope_[c];
          side = BoundState::AtUpper;
        } else if (slope_[c] < 0.0) {
          t = (shifted_lower_[c] - offset_q_[c]) / slope_[c];
          side = BoundState::AtLower;
        }
      } else if (!pinned_[static_cast<std::size_t>(c)]) {
        // Where does the multiplier of its bound change sign?
        const double sign = multiplierSign(c), g0 = multiplierOffset(c);
        if (sign * (g0 - s * along_[c]) > 0.0) {
          t = s;
        } else if (sign * along_[c] < 0.0) {
          t = g0 / along_[c];
        }
      }
      if (c == last_changed && t <= s) continue;  // just changed at this s
      t = std::max(t, s);
      if (t < next) next = t, event = c, event_side = side;
    }
    s = next;
    for (int k = 0; k < n; ++k) {
      const int c = p.columns[k];
      if (isFree(c)) qdot_[c] = s * slope_[c] + offset_q_[c];
    }
    if (event < 0 || s >= 1.0) return exact;
    if (iteration >= cap) return std::min(s, exact);
    ++iterations;
    if (event_side == BoundState::Free) {
      release(event);
    } else if (canFix(p, m, event)) {
      fix(event, event_side,
          event_side == BoundState::AtUpper ? shifted_upper_[event] : shifted_lower_[event]);
    } else if (damping_ == 0.0 && exchange(p, m, event, event_side, s)) {
      // A fixed coordinate left in exchange.
    } else if (damping_ == 0.0 && p.rank_loss_damping > 0.0) {
      exact = s;  // no larger scale is feasible exactly: the task's rows turn soft
      damping_ = p.rank_loss_damping;
      fix(event, event_side,
          event_side == BoundState::AtUpper ? shifted_upper_[event] : shifted_lower_[event]);
    } else {
      return std::min(s, exact);  // no larger scale is feasible
    }
    last_changed = event;
  }
}

bool SaturatedSolve::nullSpaceLevel(const SaturatedSolveProblem& p, int m, int& iterations) {
  const int n = p.num_columns;
  bool whole = true, coupled_motion = false;
  for (int k = 0; k < n; ++k) {
    const int c = p.columns[k];
    const std::size_t u = static_cast<std::size_t>(c);
    const double* Jc = column(p, c);
    bool zero = true;
    for (int i = 0; i < m; ++i)
      zero &= Jc[i] == 0.0;
    decoupled_[u] = zero;
    const double qn = p.null_space_velocity[c];
    if (!zero) {
      coupled_motion |= qn != 0.0;
    } else if (isFree(c)) {
      if (qn > p.upper[c] || qn < p.lower[c]) {
        const bool upper = qn > p.upper[c];
        fix(c, upper ? BoundState::AtUpper : BoundState::AtLower, upper ? p.upper[c] : p.lower[c]);
        whole = false;
      } else {
        qdot_[c] = qn;
      }
    }
  }
  if (!coupled_motion) return whole;
  const int cap = 4 * n + 8;
  for (int iteration = 0; iteration <= cap; ++iteration) {
    // d = e - W^-1 J^T A_F^-1 J e over the free columns, e = qn - qdot.
    if (!factorFree(p, m)) return false;
    work_.head(m).setZero();
    for (int k = 0; k < n; ++k) {
      const int c = p.columns[k];
      if (!isFree(c) || decoupled_[static_cast<std::size_t>(c)]) continue;
      direction_[c] = p.null_space_velocity[c] - qdot_[c];
      work_.head(m) += direction_[c] * Eigen::Map<const Eigen::VectorXd>(column(p, c), m);
    }
    solveInPlace(m, work_.data());
    double beta = 1.0;
    int limiting = -1;
    for (int k = 0; k < n; ++k) {
      const int c = p.columns[k];
      if (!isFree(c) || decoupled_[static_cast<std::size_t>(c)]) continue;
      const double d = direction_[c] -= weight_of_[c] * dot(m, column(p, c), work_.data());
      double t = std::numeric_limits<double>::infinity();
      if (d > 0.0) t = (p.upper[c] - qdot_[c]) / d;
      if (d < 0.0) t = (p.lower[c] - qdot_[c]) / d;
      t = std::max(t, 0.0);
      if (t < beta) beta = t, limiting = c;
    }
    for (int k = 0; k < n; ++k) {
      const int c = p.columns[k];
      if (isFree(c) && !decoupled_[static_cast<std::size_t>(c)]) qdot_[c] += beta * direction_[c];
    }
    if (limiting < 0) return whole;
    whole = false;
    ++iterations;
    if (!canFix(p, m, limiting)) return false;
    const bool upper = direction_[limiting] > 0.0;
    fix(limiting, upper ? BoundState::AtUpper : BoundState::AtLower,
        upper ? p.upper[limiting] : p.lower[limiting]);
  }
  return false;
}

}  // namespace wbik
