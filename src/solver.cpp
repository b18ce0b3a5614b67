#include "wbik/solver.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/collision_constraint.hpp"
#include "wbik/configuration_space.hpp"
#include "wbik/cost.hpp"
#include "wbik/data.hpp"
#include "wbik/detail/all_finite.hpp"
#include "wbik/detail/clamp.hpp"
#include "wbik/detail/compiler.hpp"
#include "wbik/detail/kinematics.hpp"
#include "wbik/detail/packed_ldlt.hpp"
#include "wbik/detail/weighted_gram.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"
#include "wbik/solver/joint_velocity_bounds.hpp"
#include "wbik/solver/saturated_solve.hpp"
#include "wbik/solver/saturation_report.hpp"
#include "wbik/task_set.hpp"

namespace wbik {

template <typename Out>
void Solver::jointVelocity(int m, Eigen::VectorXd& xdot,
                           const Eigen::Ref<const Eigen::VectorXd>& gradient, Out&& qdot,
                           const ColumnSet& columns) {
  const double alpha = options_.null_space_step;
  if (alpha > 0.0) xdot.head(m) += alpha * weighted_task_gradient_.head(m);
  solveInPlace(m, xdot.data());
  const double* y = xdot.data();
  const double* J = jacobian_.data();
  const Eigen::Index stride = jacobian_.outerStride();
  for (int c : held_columns_)
    qdot[c] = 0.0;
  for (int c : columns.gradient_only)
    qdot[c] = active_weight_[c] * -(alpha * gradient[c]);
  detail::withFixedSize(m, [&](auto size) {
    const int rows = decltype(size)::value > 0 ? decltype(size)::value : m;
    for (int c : columns.packed) {
      const double* Jc = J + c * stride;
      double sum = 0.0;
      for (int i = 0; i < rows; ++i)
        sum += Jc[i] * y[i];
      qdot[c] = active_weight_[c] * (sum - alpha * gradient[c]);
    }
  });
}

const char* toString(StepCode code) {
  switch (code) {
    case StepCode::Ok:
      return "ok";
    case StepCode::InvalidConfiguration:
      return "invalid configuration (size, non-finite entry or mimic overflow)";
    case StepCode::InvalidReference:
      return "invalid task reference (non-finite or out of range)";
    case StepCode::InvalidTimeStep:
      return "invalid time step (must be positive and finite)";
    case StepCode::InvalidVelocity:
      return "invalid held-out velocity (size or non-finite entry)";
    case StepCode::SizeMismatch:
      return "size mismatch of Jacobian, task velocity or gradient";
    case StepCode::TaskSetChanged:
      return "task set has more rows than when the solver was built";
    case StepCode::NumericalFailure:
      return "numerical failure: the task Jacobian or error is not finite";
    case StepCode::InvalidGradient:
      return "the cost gradient is not finite";
    case StepCode::NonFiniteVelocity:
      return "the joint velocity or the integrated configuration is not finite";
    case StepCode::ForeignData:
      return "the Data was built for another model";
  }
  return "?";
}

Solver::Solver(const Model& model, TaskSet& tasks, const Cost* cost, SolverOptions options)
    : model_(model),
      tasks_(tasks),
      cost_(cost),
      options_(options),
      kinematics_(readSubset(model, tasks, cost)),
      written_(writtenColumns(model, tasks)),
      bounds_(model, options.clamp_position, options.clamp_velocity, options.position_margin,
              options.acceleration_limits),
      saturated_(std::max(tasks.maxDim(), 1), model.nv()),
      constrained_(1, model.nv()) {
  validate(options);
  const int nv = model.nv();
  if (nv == 0)
    throw ModelError(
        "Solver: the model has no coordinates (no moving joint): nothing to solve "
        "for");
  const int m = std::max(tasks.maxDim(), 1);
  capacity_ = m;
  inverse_weight_.resize(nv);
  for (int i = 0; i < nv; ++i) {
    const bool prismatic = isPrismatic(i);
    inverse_weight_[i] = model.velocityBounded(i)
                             ? model.upperLimitOfVelocity(i) - model.lowerLimitOfVelocity(i)
                         : prismatic ? options.unbounded_prismatic_range
                                     : options.unbounded_revolute_range;
  }
  held_out_.assign(static_cast<std::size_t>(nv), false);
  for (ColumnSet* set : {&step_columns_, &solve_columns_}) {
    set->packed.reserve(static_cast<std::size_t>(nv));
    set->gradient_only.reserve(static_cast<std::size_t>(nv));
  }
  held_columns_.reserve(static_cast<std::size_t>(nv));
  task_row_ends_.reserve(static_cast<std::size_t>(m));
  task_of_row_block_.reserve(static_cast<std::size_t>(m));
  for (int j = 0; j < model.numJoints(); ++j) {
    const std::size_t u = static_cast<std::size_t>(j);
    if (model.mimicMultipliers()[u] != 1.0 || model.mimicOffsets()[u] != 0.0)
      mimic_joints_.push_back(j);
  }
  active_weight_.setZero(nv);
  clamp_lower_.setZero(nv);
  clamp_upper_.setZero(nv);
  coordinates_.setZero(nv);
  next_q_.setZero(model.nq());
  updateActiveColumns();
  jacobian_.setZero(m, nv);
  system_.setZero((m + 1) * (m + 1));
  factor_.setZero(m * m);
  inverse_factor_.setZero(m * m);
  inverse_diagonal_.setZero(m);
  softness_.setZero(m);
  row_inverse_weight_.setOnes(m);
  saved_diagonal_.setZero(m);
  level_damping_.setZero(m);
  regularization_.setZero(m);
  task_error_.setZero(m);
  task_velocity_.setZero(m);
  task_gradient_.setZero(m);
  work_m_.setZero(m);
  power_vector_ = Eigen::VectorXd::Ones(m).normalized();
  saved_power_vector_ = power_vector_;
  weighted_task_gradient_.setZero(m);
  gradient_.setZero(nv);
  qdot_.setZero(nv);
  previous_qdot_.setZero(nv);
  null_space_velocity_.setZero(nv);
  held_velocity_.setZero(nv);
}

void Solver::setOptions(const SolverOptions& options) {
  validate(options);
  bounds_.configure(options.clamp_position, options.clamp_velocity, options.position_margin,
                    options.acceleration_limits);
  options_ = options;
}

void Solver::setHeldOut(const std::vector<std::string>& dof_names) {
  std::vector<bool> held(static_cast<std::size_t>(model_.nv()), false);
  for (const std::string& name : dof_names)
    held[static_cast<std::size_t>(model_.velocityIndex(name))] = true;
  held_out_ = held;
  bounds_.setHeldOut(held_out_);
  updateActiveColumns();
}

bool Solver::heldOut(int dof) const {
  if (dof < 0 || dof >= model_.nv())
    throw std::out_of_range("Solver::heldOut: coordinate index " + std::to_string(dof) +
                            " outside [0, " + std::to_string(model_.nv()) + ")");
  return held_out_[static_cast<std::size_t>(dof)];
}

void Solver::setInverseWeights(const Eigen::Ref<const Eigen::VectorXd>& inverse_weights) {
  if (inverse_weights.size() != model_.nv() ||
      !(inverse_weights.array() >= kMinInverseWeight).all() ||
      !(inverse_weights.array() <= kMaxInverseWeight).all())
    throw std::invalid_argument("Solver: inverse weights must be nv values in [" +
                                std::to_string(kMinInverseWeight) + ", " +
                                std::to_string(kMaxInverseWeight) + "]");
  inverse_weight_ = inverse_weights;
  updateActiveColumns();
}

void Solver::setCollisionConstraint(CollisionConstraint* constraint) {
  if (constraint && constraint->modelId() != model_.id())
    throw ModelError(
        "Solver::setCollisionConstraint: the constraint was built for another model than the "
        "solver's");
  CollisionConstraint* const previous = constraint_;
  constraint_ = constraint;
  try {
    kinematics_ = readSubset(model_, tasks_, cost_, constraint_);
  } catch (...) {
    constraint_ = previous;
    throw;
  }
  const int pairs = constraint ? constraint->options().max_pairs : 0;
  const int rows = capacity_ + pairs;
  const int nv = model_.nv();
  constrained_ = SaturatedSolve(constraint ? rows : 1, nv);
  constrained_jacobian_.setZero(constraint ? rows : 0, constraint ? nv : 0);
  constrained_velocity_.setZero(rows);
  constrained_regularization_.setZero(rows);
  constrained_damping_.setZero(rows);
  constrained_row_ends_.clear();
  constrained_row_ends_.reserve(static_cast<std::size_t>(capacity_ + pairs));
  active_rows_.clear();
  active_rows_.reserve(static_cast<std::size_t>(pairs));
  row_active_.assign(static_cast<std::size_t>(pairs), false);
}

SolverStatus Solver::step(Data& data, Eigen::Ref<Eigen::VectorXd> q, double dt) {
  return step(data, q, dt, Eigen::VectorXd::Map(held_velocity_.data(), 0));
}

SolverStatus Solver::step(Data& data, Eigen::Ref<Eigen::VectorXd> q, double dt,
                          const Eigen::Ref<const Eigen::VectorXd>& held_out_velocity) {
  SolverStatus status;
  const int nv = model_.nv();
  if (!data.isFor(model_)) return fail(status, StepCode::ForeignData);
  if (q.size() != model_.nq() || !detail::allFinite(q.data(), model_.nq()) ||
      !floatingRotationsValid(q))
    return fail(status, StepCode::InvalidConfiguration);
  if (!(dt > 0.0) || !std::isfinite(dt)) return fail(status, StepCode::InvalidTimeStep);
  if (held_out_velocity.size() != 0 &&
      (held_out_velocity.size() != nv || !detail::allFinite(held_out_velocity.data(), nv)))
    return fail(status, StepCode::InvalidVelocity);
  if (tasks_.maxDim() > capacity_) return fail(status, StepCode::TaskSetChanged);
  if (!tasks_.referencesValid()) return fail(status, StepCode::InvalidReference);

  bool moving_held = false;
  for (int c : held_columns_) {
    held_velocity_[c] = held_out_velocity.size() ? held_out_velocity[c] : 0.0;
    moving_held |= held_velocity_[c] != 0.0;
  }

  // The joint limits and the checks below read one coordinate per velocity coordinate: q
  // itself without a floating joint, else gathered (a floating joint's entries 0, unbounded).
  const double* coordinates = q.data();
  if (!model_.floatingJoints().empty()) {
    const auto& position_of = model_.positionIndexOfVelocity();
    for (int c = 0; c < nv; ++c) {
      const int p = position_of[static_cast<std::size_t>(c)];
      coordinates_[c] = p >= 0 ? q[p] : 0.0;
    }
    coordinates = coordinates_.data();
  }

  forwardKinematics(model_, data, q, kinematics_);
  // A finite q can overflow a mimic joint (multiplier * q + offset): its sine and cosine would
  // be NaN, and a NaN rotation spreads into every column a task multiplies by it.
  for (int j : mimic_joints_)
    if (!std::isfinite(data.joint_position[j])) return fail(status, StepCode::InvalidConfiguration);
  // The pairs the distance constraints hold in this step, at the configuration it starts from.
  const int constrained_pairs = constraint_ ? constraint_->update(model_, data, dt) : 0;
  // From here on a failure goes through reject(), which undoes what the step changed.
  tasks_.resetCommands();
  const int m = tasks_.update(model_, data, jacobian_);
  tasks_.checkColumnsWritten(jacobian_.topRows(m));  // checked builds only
  status.task_rows = m;
  if (cost_) {
    cost_->gradient(model_, data, q, gradient_);
  } else {
    gradient_.setZero();
  }

  // With priority levels the solve factorises level by level (solveLevels()); the whole stack's
  // factorisation is then needed for eq. 9 alone.
  const bool levels = tasks_.numLevels() > 1;
  const bool intervals = cost_ && tasks_.hasIntervals();
  if ((!levels || intervals) && !factorize(m, gradient_, status, step_columns_))
    return reject(status, StepCode::NumericalFailure);

  if (intervals) {
    // Eq. 9: dH/dx = grad(H)^T J#, i.e. (J#)^T grad(H) = (J W^-1 J^T)^-1 J W^-1 grad(H).
    task_gradient_.head(m) = weighted_task_gradient_.head(m);
    solveInPlace(m, task_gradient_.data());
    tasks_.applyIntervals(task_gradient_.head(m));
  }

  tasks_.error(task_error_.head(m));
  if (!detail::allFinite(task_error_.data(), m)) return reject(status, StepCode::NumericalFailure);
  if (moving_held)
    for (int c : held_columns_)
      if (!jacobian_.col(c).head(m).allFinite()) return reject(status, StepCode::NumericalFailure);
  commandTaskVelocity(m, dt);
  if (levels) {
    // Priority levels: one level after the other, inside the joint limits.
    if (!gradientFinite()) return reject(status, StepCode::InvalidGradient);
    bounds_.compute(coordinates, previous_qdot_.data(), dt);
    if (!solveLevels(m, dt, coordinates, status)) return reject(status, StepCode::NumericalFailure);
  } else {
    jointVelocity(m, task_velocity_, gradient_, qdot_, step_columns_);
    for (int c : held_columns_)
      qdot_[c] = held_velocity_[c];
  }

  // One pass covers q-dot and the cost gradient too: a non-finite entry of either reaches
  // q + dt q-dot (held-out entries of the gradient are not used). Checked before the limits,
  // which would otherwise clamp an infinite q-dot into its box.
  if (!detail::allFiniteAfterStep(coordinates, qdot_.data(), dt, nv))
    return reject(status,
                  gradientFinite() ? StepCode::NonFiniteVelocity : StepCode::InvalidGradient);
  // The joint limits: a check of the box when none is reached (then q-dot is eq. 2's as it
  // stands), the saturated solve otherwise. The levels' solve kept the box already.
  if (!levels && !bounds_.computeAndCheck(coordinates, previous_qdot_.data(), dt, qdot_.data())) {
    saturate(m, dt, coordinates, status);
    if (!detail::allFiniteAfterStep(coordinates, qdot_.data(), dt, nv))
      return reject(status, StepCode::NonFiniteVelocity);
  }
  if (constrained_pairs > 0) {
    enforceDistances(m, constrained_pairs, dt, coordinates, status);
    if (!detail::allFiniteAfterStep(coordinates, qdot_.data(), dt, nv))
      return reject(status, StepCode::NonFiniteVelocity);
  }
  // Integration on the configuration space (integrate(): a floating joint moves by the
  // exponential of its twist); without a floating joint it is q + dt q-dot, fused with the
  // clamp below. The exponential can overflow where q + dt q-dot did not (a finite twist times
  // a huge dt), so a floating model's next q is checked before the step is accepted.
  const bool floating = !model_.floatingJoints().empty();
  if (floating) {
    integrate(model_, q, qdot_, dt, next_q_);
    if (!detail::allFinite(next_q_.data(), next_q_.size()))
      return reject(status, StepCode::NonFiniteVelocity);
  }
  tasks_.commit();
  saved_power_rows_ = 0;
  previous_qdot_ = qdot_;  // for the acceleration limits, also when they are set later
  // A safety net only: q-dot is inside the position look-ahead, so this clamp changes nothing
  // beyond rounding (tests/test_solver_limits.cpp checks q-dot itself). A coordinate that
  // started outside its range is not pulled in by it: it returns at its velocity limit.
  if (!floating) {
    if (options_.clamp_position) {
      for (int i = 0; i < nv; ++i) {
        const double next = q[i] + dt * qdot_[i];
        q[i] = std::min(std::max(next, std::min(clamp_lower_[i], q[i])),
                        std::max(clamp_upper_[i], q[i]));
      }
    } else {
      q += dt * qdot_;
    }
  } else {
    q = next_q_;
    if (options_.clamp_position) {
      const auto& position_of = model_.positionIndexOfVelocity();
      for (int c = 0; c < nv; ++c) {
        const int p = position_of[static_cast<std::size_t>(c)];
        if (p < 0) continue;
        q[p] = std::min(std::max(q[p], std::min(clamp_lower_[c], coordinates_[c])),
                        std::max(clamp_upper_[c], coordinates_[c]));
      }
    }
  }
  if (options_.update_data_after_step) forwardKinematics(model_, data, q, kinematics_);
  return status;
}

SolverStatus Solver::solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                           const Eigen::Ref<const Eigen::VectorXd>& xdot,
                           const Eigen::Ref<const Eigen::VectorXd>& gradient,
                           Eigen::Ref<Eigen::VectorXd> qdot) {
  SolverStatus status;
  const int m = static_cast<int>(J.rows());
  const int nv = model_.nv();
  if (m > capacity_ || J.cols() != nv || xdot.size() != m || gradient.size() != nv ||
      qdot.size() != nv)
    return fail(status, StepCode::SizeMismatch);
  if (!J.allFinite()) return fail(status, StepCode::NumericalFailure);
  if (!xdot.allFinite()) return fail(status, StepCode::InvalidReference);
  if (!gradient.allFinite()) return fail(status, StepCode::InvalidGradient);
  status.task_rows = m;
  jacobian_.topRows(m) = J;
  softness_.head(m).setZero();
  if (!factorize(m, gradient, status, solve_columns_, false)) {
    restoreWarmStart();
    return fail(status, StepCode::NumericalFailure);
  }
  saved_power_rows_ = 0;
  task_velocity_.head(m) = xdot;
  jointVelocity(m, task_velocity_, gradient, qdot, solve_columns_);
  return status;
}

void Solver::validate(const SolverOptions& o) const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(o.gain) || o.gain > 1.0)
    throw std::invalid_argument("SolverOptions: gain must be in (0, 1]");
  if (!std::isfinite(o.null_space_step) || o.null_space_step < 0.0)
    throw std::invalid_argument("SolverOptions: null_space_step must be finite and >= 0");
  if (!std::isfinite(o.singular_threshold) || o.singular_threshold < 0.0 ||
      !std::isfinite(o.max_damping) || o.max_damping < 0.0)
    throw std::invalid_argument("SolverOptions: damping parameters must be finite and >= 0");
  if (!positive(o.unbounded_revolute_range) || !positive(o.unbounded_prismatic_range))
    throw std::invalid_argument("SolverOptions: unbounded ranges must be finite and > 0");
  if (!std::isfinite(o.position_margin) || o.position_margin < 0.0)
    throw std::invalid_argument("SolverOptions: position_margin must be finite and >= 0");
  if (o.acceleration_limits.size() != 0 &&
      (o.acceleration_limits.size() != model_.nv() || o.acceleration_limits.hasNaN() ||
       (o.acceleration_limits.array() <= 0.0).any()))
    throw std::invalid_argument(
        "SolverOptions: acceleration_limits must be empty or nv values > 0 (inf = none)");
}

std::vector<bool> Solver::writtenColumns(const Model& model, const TaskSet& tasks) {
  std::vector<int> columns;
  if (!tasks.columnsWritten(model, columns))
    return std::vector<bool>(static_cast<std::size_t>(model.nv()), true);
  std::vector<bool> written(static_cast<std::size_t>(model.nv()), false);
  for (int c : columns)
    written.at(static_cast<std::size_t>(c)) = true;
  return written;
}

KinematicSubset Solver::readSubset(const Model& model, TaskSet& tasks, const Cost* cost,
                                   const CollisionConstraint* constraint) {
  if (cost != nullptr && cost->modelId() != 0 && cost->modelId() != model.id())
    throw ModelError("Solver: the cost was built for another model than the solver's");
  tasks.checkModel(model);
  std::vector<int> frames;
  const bool known = tasks.framesRead(frames) && (!cost || cost->framesRead(frames));
  if (constraint) constraint->framesRead(frames);
  return known ? KinematicSubset(model, frames) : KinematicSubset(model);
}

bool Solver::floatingRotationsValid(const Eigen::Ref<Eigen::VectorXd>& q) const {
  for (int f : model_.floatingJoints()) {
    const int i = model_.jointPositionIndices()[static_cast<std::size_t>(f)];
    if (!(q.segment<4>(i + 3).squaredNorm() > 1e-12)) return false;
  }
  return true;
}

bool Solver::isPrismatic(int dof) const {
  for (int j = 0; j < model_.numJoints(); ++j)
    if (model_.jointDofs()[static_cast<std::size_t>(j)] == dof)
      return model_.jointTypes()[static_cast<std::size_t>(j)] == ElementaryJointType::Prismatic;
  return false;
}

SolverStatus Solver::fail(SolverStatus& status, StepCode code) const {
  status.code = code;
  return status;
}

SolverStatus Solver::reject(SolverStatus& status, StepCode code) {
  tasks_.rollback();
  restoreWarmStart();
  return fail(status, code);
}

void Solver::restoreWarmStart() {
  if (saved_power_rows_ > 0)
    power_vector_.head(saved_power_rows_) = saved_power_vector_.head(saved_power_rows_);
  saved_power_rows_ = 0;
}

bool Solver::gradientFinite() const {
  for (int c = 0; c < model_.nv(); ++c)
    if (!held_out_[static_cast<std::size_t>(c)] && !std::isfinite(gradient_[c])) return false;
  return true;
}

void Solver::updateActiveColumns() {
  if (held_velocity_.size() == model_.nv()) held_velocity_.setZero();
  for (ColumnSet* set : {&step_columns_, &solve_columns_}) {
    set->packed.clear();
    set->gradient_only.clear();
  }
  held_columns_.clear();
  const double inf = std::numeric_limits<double>::infinity();
  for (int c = 0; c < model_.nv(); ++c) {
    const std::size_t u = static_cast<std::size_t>(c);
    const bool held = held_out_[u];
    active_weight_[c] = held ? 0.0 : inverse_weight_[c];
    if (held) {
      held_columns_.push_back(c);
    } else {
      solve_columns_.packed.push_back(c);
      (written_[u] ? step_columns_.packed : step_columns_.gradient_only).push_back(c);
    }
    const bool clamped = model_.velocityBounded(c) && !held;
    clamp_lower_[c] = clamped ? model_.lowerLimitOfVelocity(c) : -inf;
    clamp_upper_[c] = clamped ? model_.upperLimitOfVelocity(c) : inf;
  }
  for (ColumnSet* set : {&step_columns_, &solve_columns_}) {
    set->weight.resize(static_cast<Eigen::Index>(set->packed.size()));
    for (std::size_t k = 0; k < set->packed.size(); ++k)
      set->weight[static_cast<Eigen::Index>(k)] = active_weight_[set->packed[k]];
  }
}

bool Solver::factorize(int m, const Eigen::Ref<const Eigen::VectorXd>& gradient,
                       SolverStatus& status, const ColumnSet& columns, bool with_softness) {
  if (m == 0) {
    status.min_singular_value = std::numeric_limits<double>::infinity();
    return true;
  }
  // Lower triangle of A = J W^-1 J^T over the packed columns, row-major packed: A[i m + j],
  // j <= i; then row m, J W^-1 g (eq. 9), from the same sum of outer products.
  double* A = system_.data();
  detail::weightedGram(m, jacobian_.data(), jacobian_.outerStride(), columns.packed.data(),
                       columns.weight.data(), static_cast<int>(columns.packed.size()),
                       gradient.data(), A);
  for (int i = 0; i < m; ++i)
    weighted_task_gradient_[i] = A[m * m + i];
  // A non-finite entry in an active column reaches its row's diagonal (a sum of squares);
  // held-out columns are checked where they are used.
  for (int r = 0; r < m; ++r)
    if (!std::isfinite(A[r * m + r])) return false;
  if (with_softness) {
    tasks_.rowSoftness(softness_);  // all rows: m may be the first level's alone
    double largest = 1.0;
    for (int r = 0; r < m; ++r)
      largest = std::max(largest, A[r * m + r]);
    const double floor = 1e-12 * largest;
    for (int r = 0; r < m; ++r) {
      regularization_[r] = softness_[r] * std::max(A[r * m + r], floor);
      A[r * m + r] += regularization_[r];
    }
  } else {
    regularization_.head(m).setZero();
  }
  // Smallest eigenvalue of A (the squared smallest singular value of J W^-1/2): lower bounds
  // from det and trace, then lambda_min >= 1 / trace(A^-1), settle the common, regular case;
  // below the threshold, inverse iteration warm-started from the previous step's vector.
  const double t = options_.singular_threshold;
  double lambda_min = 0.0;
  bool factorized = cholesky(m, 0.0);
  if (factorized) {
    lambda_min = detail::smallestEigenvalueBound(m, A, factor_.data());
    if (lambda_min < t * t)
      lambda_min = std::max(
          lambda_min, 1.0 / detail::traceOfInverse(m, factor_.data(), inverse_diagonal_.data(),
                                                   inverse_factor_.data()));
    if (lambda_min < t * t) {
      if (saved_power_rows_ == 0) {
        saved_power_vector_.head(m) = power_vector_.head(m);
        saved_power_rows_ = m;
      }
      auto v = power_vector_.head(m);
      if (!(v.norm() > 0.5)) v.setConstant(1.0 / std::sqrt(static_cast<double>(m)));
      for (int k = 0; k < 3; ++k) {
        solveInPlace(m, power_vector_.data());
        const double n = v.norm();
        if (!(n > 0.0) || !std::isfinite(n)) break;
        v /= n;
      }
      double rayleigh = 0.0;  // v^T A v with A stored as its lower triangle
      for (int i = 0; i < m; ++i) {
        rayleigh += A[i * m + i] * v[i] * v[i];
        for (int j = 0; j < i; ++j)
          rayleigh += 2.0 * A[i * m + j] * v[i] * v[j];
      }
      lambda_min = std::max(0.0, rayleigh);
    }
  }
  const double s = std::sqrt(lambda_min);
  status.min_singular_value = s;
  double damping = 0.0;
  if (s < t) {
    const double r = t > 0.0 ? s / t : 0.0;
    damping = (1.0 - r * r) * options_.max_damping;
  }
  // A must factorise; if it does not (more rows than DoFs, duplicated tasks), add more.
  // The damping of a task's rows is divided by its weight (Task::setWeight); weights are
  // read only when there is damping to apply, and only for the task set's own rows.
  double extra = damping;
  bool weighted = false;
  if (!factorized || extra > 0.0) {
    weighted = with_softness && tasks_.rowInverseWeights(row_inverse_weight_);
    factorized = dampedCholesky(m, extra, weighted);
  }
  for (int k = 0; k < 200 && !factorized; ++k) {
    extra = std::max(2.0 * extra, 1e-12 + options_.max_damping);
    factorized = dampedCholesky(m, extra, weighted);
  }
  status.damping = extra;
  status.damped = extra > 0.0;
  if (extra > 0.0) {
    if (weighted)
      regularization_.head(m) += extra * row_inverse_weight_.head(m);
    else
      regularization_.head(m).array() += extra;
  }
  return factorized;
}

void Solver::commandTaskVelocity(int m, double dt) {
  task_velocity_.head(m) = (options_.gain / dt) * task_error_.head(m);
  tasks_.applyOwnGains(task_error_.head(m), dt, task_velocity_.head(m));
  for (int c : held_columns_)
    if (held_velocity_[c] != 0.0)
      task_velocity_.head(m) -= held_velocity_[c] * jacobian_.col(c).head(m);
}

void Solver::buildTaskBlocks() {
  task_row_ends_.clear();
  task_of_row_block_.clear();
  if (tasks_.numLevels() > 1) {
    // One block per priority level (the task set stacks the rows level by level).
    for (int k = 0; k < tasks_.numLevels(); ++k)
      if (task_row_ends_.size() < task_row_ends_.capacity())
        task_row_ends_.push_back(tasks_.levelRowEnd(k));
    return;
  }
  // Each task its own block, in the task set's order (the prioritised form).
  for (int t = 0; t < tasks_.numTasks(); ++t) {
    const Task& task = tasks_.task(t);
    if (!task.active() || task.dim() == 0 || task_row_ends_.size() == task_row_ends_.capacity())
      continue;
    task_row_ends_.push_back(tasks_.rowOffset(t) + task.dim());
    task_of_row_block_.push_back(t);
  }
}

int Solver::blockOfTask(int t) const {
  if (tasks_.numLevels() > 1) {
    const int row = tasks_.rowOffset(t);
    for (int b = 0; b < static_cast<int>(task_row_ends_.size()); ++b)
      if (row < task_row_ends_[static_cast<std::size_t>(b)]) return b;
    return -1;
  }
  for (int b = 0; b < static_cast<int>(task_of_row_block_.size()); ++b)
    if (task_of_row_block_[static_cast<std::size_t>(b)] == t) return b;
  return -1;
}

bool Solver::solveLevels(int m, double dt, const double* q, SolverStatus& status) {
  const int nv = model_.nv();
  const double alpha = options_.null_space_step;
  for (int c = 0; c < nv; ++c)
    null_space_velocity_[c] =
        held_out_[static_cast<std::size_t>(c)] ? 0.0 : -alpha * active_weight_[c] * gradient_[c];
  // Level 0 is damped as a stack of its own is (factorize() on its rows): near its own
  // singularities only, whatever the levels below ask. The other levels' rows are damped by
  // lambda^2 / w while their level is solved, in the null space of the levels above; once
  // solved they keep their velocity with a trace of regularisation (1e-8 of that), so that a row
  // dependent on a higher level's does not make the next level's system singular.
  const int first = tasks_.levelRowEnd(0);
  // factorize() also fills softness_ for every row, and fails for a non-finite Jacobian.
  if (!factorize(first, gradient_, status, step_columns_)) return false;
  const double lambda2 = constrainedTaskDamping();
  const bool weighted = tasks_.rowInverseWeights(row_inverse_weight_);
  for (int r = first; r < m; ++r) {
    double diagonal = 0.0;
    for (std::size_t k = 0; k < step_columns_.packed.size(); ++k) {
      const double v = jacobian_(r, step_columns_.packed[k]);
      diagonal += step_columns_.weight[static_cast<Eigen::Index>(k)] * v * v;
    }
    if (!std::isfinite(diagonal)) return false;
    level_damping_[r] = weighted ? lambda2 * row_inverse_weight_[r] : lambda2;
    // The trace kept once the level is solved is a fixed fraction of its damping, so that the
    // weights within the level stay exact.
    regularization_[r] = softness_[r] * diagonal + 1e-8 * level_damping_[r];
  }
  level_damping_.head(first).setZero();
  buildTaskBlocks();
  SaturatedSolveProblem problem = saturatedProblem(
      m, jacobian_, step_columns_, regularization_.data(), task_velocity_.data(), task_row_ends_);
  problem.row_damping = level_damping_.data();
  const SaturatedSolveResult result = saturated_.solve(problem, qdot_.data());
  // Columns no task writes move by the null-space term alone, in their box.
  for (int c : step_columns_.gradient_only)
    qdot_[c] = null_space_velocity_[c];
  for (int c : held_columns_)
    qdot_[c] = held_velocity_[c];
  status.saturation.clear();
  reportSaturation(saturated_, result, 0, dt, q, status, status.damped ? 0 : 1);
  clampGradientOnlyColumns(dt, q, status);
  return true;
}

SaturatedSolveProblem Solver::saturatedProblem(int rows, const Eigen::MatrixXd& jacobian,
                                               const ColumnSet& columns,
                                               const double* regularization, const double* velocity,
                                               const std::vector<int>& row_ends) const {
  SaturatedSolveProblem problem;
  problem.rows = rows;
  problem.jacobian = jacobian.data();
  problem.stride = jacobian.outerStride();
  problem.columns = columns.packed.data();
  problem.num_columns = static_cast<int>(columns.packed.size());
  problem.weights = columns.weight.data();
  problem.regularization = regularization;
  problem.task_velocity = velocity;
  problem.null_space_velocity = null_space_velocity_.data();
  problem.lower = bounds_.lower().data();
  problem.upper = bounds_.upper().data();
  problem.task_row_ends = row_ends.data();
  problem.num_tasks = static_cast<int>(row_ends.size());
  problem.rank_loss_damping = options_.max_damping;
  return problem;
}

void Solver::saturate(int m, double dt, const double* q, SolverStatus& status) {
  commandTaskVelocity(m, dt);  // again: task_velocity_ now holds A^-1 of it
  const double alpha = options_.null_space_step;
  for (int c : step_columns_.packed)
    null_space_velocity_[c] = -alpha * active_weight_[c] * gradient_[c];
  buildTaskBlocks();
  const SaturatedSolveProblem problem = saturatedProblem(
      m, jacobian_, step_columns_, regularization_.data(), task_velocity_.data(), task_row_ends_);
  const SaturatedSolveResult result = saturated_.solve(problem, qdot_.data());
  reportSaturation(saturated_, result, 0, dt, q, status, status.damped ? 0 : kNoSoftBlock);
  clampGradientOnlyColumns(dt, q, status);
}

void Solver::clampGradientOnlyColumns(double dt, const double* q, SolverStatus& status) {
  SaturationReport& report = status.saturation;
  for (int c : step_columns_.gradient_only) {
    const double lo = bounds_.lower()[c], hi = bounds_.upper()[c];
    if (!(qdot_[c] > hi || qdot_[c] < lo)) continue;
    const BoundSide side = qdot_[c] > hi ? BoundSide::Upper : BoundSide::Lower;
    qdot_[c] = side == BoundSide::Upper ? hi : lo;
    const LimitKind kind = bounds_.kindOf(c, side, q, dt);
    report.add(c, kind, side);
    (kind == LimitKind::Position ? status.position_clamped : status.velocity_clamped) = true;
    report.full_null_space = false;
  }
}

void Solver::reportSaturation(const SaturatedSolve& solve, const SaturatedSolveResult& result,
                              int first_block, double dt, const double* q, SolverStatus& status,
                              int soft_from) {
  SaturationReport& report = status.saturation;
  report.rank_lost = result.rank_lost;
  double task_scale = 1.0;
  for (int t = tasks_.numTasks(); t-- > 0;) {
    const Task& task = tasks_.task(t);
    if (!task.active() || task.dim() == 0) continue;
    const int b = blockOfTask(t);
    if (b < 0) continue;
    double scale = solve.taskScale(first_block + b);
    // Soft rows (damped near a singularity, or against the distance constraints) let the path
    // run to s = 1 with the task far from met: report at most the part of xdot achieved along it.
    if (b >= soft_from) scale = std::min(scale, achievedFraction(tasks_.rowOffset(t), task.dim()));
    task_scale = std::min(task_scale, scale);
    if (t < SaturationReport::kTaskCapacity)
      report.task_scales[static_cast<std::size_t>(t)] = scale;
    if (scale < 1.0) report.first_scaled_task = t;
  }
  report.task_scale = task_scale;
  report.full_null_space = result.full_null_space;
  for (int c : solve.fixedInOrder()) {
    const BoundSide side =
        solve.state(c) == BoundState::AtUpper ? BoundSide::Upper : BoundSide::Lower;
    const LimitKind kind = bounds_.kindOf(c, side, q, dt);
    report.add(c, kind, side);
    (kind == LimitKind::Position ? status.position_clamped : status.velocity_clamped) = true;
  }
}

void Solver::enforceDistances(int m, int pairs, double dt, const double* q, SolverStatus& status) {
  const CollisionConstraint& constraint = *constraint_;
  DistanceReport& report = status.distances;
  report.pairs = pairs;
  report.closest_pair = constraint.pair(constraint.closestRow());
  report.closest_distance = constraint.distance(constraint.closestRow());
  // d_dot of row k at qdot_ (held-out coordinates at their given velocity) below its bound. The
  // tolerance covers the trace of regularisation a held row keeps (1e-12 against the tasks'
  // lambda^2, times the velocity the tasks ask for): 1e-6 m/s, a micrometre per second.
  auto broken = [&](int k) {
    const double bound = constraint.bound(k);
    return constraint.gradient(k).dot(qdot_) < bound - 1e-6 * (1.0 + std::abs(bound));
  };

  // A row no free coordinate moves (a shape whose frame only held-out coordinates move) cannot
  // be held by the solve.
  auto controllable = [&](int k) {
    const auto g = constraint.gradient(k);
    for (int c : solve_columns_.packed)
      if (g[c] != 0.0) return true;
    return false;
  };
  // The inactive row broken the most, -1 when none is.
  auto mostBroken = [&]() {
    int worst = -1;
    double worst_gap = 0.0;
    for (int k = 0; k < pairs; ++k) {
      if (row_active_[static_cast<std::size_t>(k)] || !broken(k) || !controllable(k)) continue;
      const double gap = constraint.bound(k) - constraint.gradient(k).dot(qdot_);
      if (worst < 0 || gap > worst_gap) worst = k, worst_gap = gap;
    }
    return worst;
  };
  active_rows_.clear();
  std::fill(row_active_.begin(), row_active_.end(), false);
  const int first = mostBroken();
  if (first >= 0) {
    row_active_[static_cast<std::size_t>(first)] = true;
    active_rows_.push_back(first);
  }
  if (active_rows_.empty()) {
    for (int k = 0; k < pairs; ++k)
      report.met &= !broken(k);
    return;
  }
  commandTaskVelocity(m, dt);  // task_velocity_ holds A^-1 of it after eq. 2
  const double alpha = options_.null_space_step;
  for (int c : solve_columns_.packed)
    null_space_velocity_[c] = -alpha * active_weight_[c] * gradient_[c];
  buildTaskBlocks();
  // Rows taken once stay for this step (as saturation in the null space fixes coordinates): at
  // most one round per pair.
  SaturatedSolveResult result;
  for (int round = 0; round < pairs; ++round) {
    const int k = static_cast<int>(active_rows_.size());
    for (int c : solve_columns_.packed) {
      double* column = constrained_jacobian_.col(c).data();
      for (int i = 0; i < k; ++i)
        column[i] = constraint.gradient(active_rows_[static_cast<std::size_t>(i)])[c];
      std::copy(jacobian_.col(c).data(), jacobian_.col(c).data() + m, column + k);
    }
    for (int i = 0; i < k; ++i) {
      const int row = active_rows_[static_cast<std::size_t>(i)];
      // The held-out coordinates' motion changes the distance too: the rest must make up for it.
      double held = 0.0;
      for (int c : held_columns_)
        held += constraint.gradient(row)[c] * held_velocity_[c];
      constrained_velocity_[i] = constraint.bound(row) - held;
      // Two pairs along one direction give dependent rows: a trace of regularisation keeps
      // their Gram matrix invertible.
      constrained_regularization_[i] = 1e-12;
    }
    constrained_velocity_.segment(k, m) = task_velocity_.head(m);
    // The task rows turn soft against the constraints (damped least squares with lambda^2 in the
    // null space of the active rows): a task pushing a pair together slides along the constraint
    // instead of breaking it, which hard rows of a task dependent on it would do.
    // With priority levels the damping holds only while a row's level is solved (then a trace of
    // it), so that a lower level cannot drag a higher one against the constraints either.
    const bool leveled = tasks_.numLevels() > 1;
    const double lambda2 = constrainedTaskDamping();
    constrained_regularization_.segment(k, m) =
        regularization_.head(m).array() + (leveled ? 1e-8 : 1.0) * lambda2;
    constrained_damping_.head(k).setZero();
    constrained_damping_.segment(k, m).setConstant(leveled ? lambda2 : 0.0);
    if (leveled && tasks_.rowInverseWeights(row_inverse_weight_))
      constrained_damping_.segment(k, m).array() *= row_inverse_weight_.head(m).array();
    // Each active row its own block, in the order taken: the first ones stay exact where two
    // rows (two shapes of one body near one obstacle) ask for nearly the same direction.
    constrained_row_ends_.clear();
    for (int i = 1; i <= k; ++i)
      constrained_row_ends_.push_back(i);
    for (int end : task_row_ends_)
      constrained_row_ends_.push_back(k + end);
    SaturatedSolveProblem problem = saturatedProblem(
        k + m, constrained_jacobian_, solve_columns_, constrained_regularization_.data(),
        constrained_velocity_.data(), constrained_row_ends_);
    if (leveled) problem.row_damping = constrained_damping_.data();
    result = constrained_.solve(problem, qdot_.data());
    // One row at a time: a row the last solve already keeps is not held at its bound.
    const int next = mostBroken();
    if (next < 0) break;
    row_active_[static_cast<std::size_t>(next)] = true;
    active_rows_.push_back(next);
  }
  const int k = static_cast<int>(active_rows_.size());
  report.active = k;
  for (int i = 0; i < k; ++i)
    report.scale = std::min(report.scale, constrained_.taskScale(i));
  for (int k = 0; k < pairs; ++k)
    report.met &= !broken(k);
  status.saturation.clear();
  status.velocity_clamped = status.position_clamped = false;
  reportSaturation(constrained_, result, k, dt, q, status, 0);
}

double Solver::achievedFraction(int begin, int rows) const {
  double along = 0.0, squared = 0.0;
  for (int r = begin; r < begin + rows; ++r) {
    double achieved = 0.0;
    for (int c : step_columns_.packed)
      achieved += jacobian_(r, c) * qdot_[c];
    along += task_velocity_[r] * achieved;
    squared += task_velocity_[r] * task_velocity_[r];
  }
  return squared > 0.0 ? std::min(std::max(along / squared, 0.0), 1.0) : 1.0;
}

bool Solver::cholesky(int m, double lambda2) {
  return detail::factorLdlt(m, system_.data(), lambda2, factor_.data(), inverse_diagonal_.data(),
                            work_m_.data());
}

bool Solver::dampedCholesky(int m, double lambda2, bool weighted) {
  if (!weighted || lambda2 == 0.0) return cholesky(m, lambda2);
  double* A = system_.data();
  for (int r = 0; r < m; ++r) {
    saved_diagonal_[r] = A[r * m + r];
    A[r * m + r] += lambda2 * row_inverse_weight_[r];
  }
  const bool factorized = cholesky(m, 0.0);
  for (int r = 0; r < m; ++r)
    A[r * m + r] = saved_diagonal_[r];
  return factorized;
}

void Solver::solveInPlace(int m, double* b) const {
  detail::solveLdlt(m, factor_.data(), inverse_diagonal_.data(), b);
}

}  // namespace wbik
