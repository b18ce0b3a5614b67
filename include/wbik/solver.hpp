#pragma once
// Velocity-level redundancy resolution after Liegeois (eq. 2-3):
//   qdot = J# xdot - alpha N W^-1 (dH/dq)^T,  J# = W^-1 J^T (J W^-1 J^T)^-1,  N = E - J# J,
// with held-out coordinates treated as an external disturbance, damping near singularities, the
// displacement intervals of Section IV and the joint limits inside the solve (solver/*.hpp,
// docs/limits.md). Sizes are fixed at construction; step() and solve() do not allocate, throw or
// print. A step is a transaction: it returns Ok with a finite q, or a failure code with q, the
// intervals, the task commands and held axes and the solver's warm start as they were
// (docs/reliability.md).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/configuration_space.hpp"
#include "wbik/cost.hpp"
#include "wbik/data.hpp"
#include "wbik/detail/compiler.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"
#include "wbik/solver/distance_report.hpp"
#include "wbik/solver/joint_velocity_bounds.hpp"
#include "wbik/solver/saturated_solve.hpp"
#include "wbik/solver/saturation_report.hpp"
#include "wbik/task_set.hpp"

namespace wbik {

class CollisionConstraint;

struct SolverOptions {
  /// Fraction of the task error removed per step (1 = all of it to first order): the task-space
  /// velocity is gain * error / dt. A task's own gain (Task::setGain) replaces it for that task.
  double gain = 1.0;
  /// Step width alpha of the null-space gradient descent (eq. 2), in 1/s.
  double null_space_step = 1.0;
  /// Damping starts when the smallest singular value of J W^-1/2 falls below this.
  double singular_threshold = 1e-2;
  /// Damping lambda^2 reached at a singular value of zero: lambda^2 = (1 - (s/t)^2) * max.
  double max_damping = 1e-4;
  /// Inverse coordinate weight W^-1 for unbounded revolute / prismatic coordinates.
  double unbounded_revolute_range = 2.0 * 3.141592653589793;
  double unbounded_prismatic_range = 1.0;
  /// The joint limits step() keeps inside the velocity solve (docs/limits.md): the URDF
  /// velocity limits |qdot| <= v_max, and the position limits q + dt qdot in [lower, upper].
  bool clamp_velocity = true;
  bool clamp_position = true;
  /// Kept from both position limits (rad or m; at most half a coordinate's range).
  double position_margin = 0.0;
  /// Optional |qdot - qdot_prev| <= a_max dt per coordinate (nv entries > 0, inf = none for
  /// one); empty (the default) for none. qdot_prev is the last step's velocity.
  Eigen::VectorXd acceleration_limits;
  /// After an accepted step, run the forward kinematics of kinematicSubset() again at the
  /// returned q, so that those poses in `data` are the new configuration's, not the one the
  /// step started from. Off by default: it is one more forward pass per step (a quarter more
  /// instructions in the pouring step, docs/performance.md), which a loop that calls
  /// forwardKinematics() itself or only reads q need not pay. It changes neither q nor anything
  /// the next step computes.
  bool update_data_after_step = false;
};

enum class StepCode {
  Ok,
  InvalidConfiguration,  // q has the wrong size or a non-finite entry, or overflows a mimic joint
  InvalidReference,      // a task's reference is NaN/Inf or out of its range
  InvalidTimeStep,       // dt is not a positive finite number
  InvalidVelocity,       // held-out velocities have the wrong size or a non-finite entry
  SizeMismatch,          // solve(): J, xdot or the gradient do not fit the solver
  TaskSetChanged,        // tasks were added after the solver was built: more rows than it holds
  NumericalFailure,      // the task Jacobian or error is not finite (a task produced NaN)
  InvalidGradient,       // the cost's gradient is not finite at q
  NonFiniteVelocity,     // q-dot, or q + dt q-dot, cannot be represented (dt tiny, targets huge)
  ForeignData,           // step(): `data` was built for another model than the solver's
};

const char* toString(StepCode code);

struct SolverStatus {
  StepCode code = StepCode::Ok;
  int task_rows = 0;
  /// Smallest singular value of J W^-1/2 and the damping lambda^2 used. The value is a lower
  /// bound, sqrt(1 / trace((J W^-1 J^T)^-1)), when that already clears the damping threshold,
  /// and an inverse-iteration estimate otherwise.
  double min_singular_value = 0.0;
  double damping = 0.0;
  bool damped = false;
  /// Some coordinate was held at its velocity (or acceleration) limit, or at its position limit.
  bool velocity_clamped = false;
  bool position_clamped = false;
  /// The task scale, the saturated coordinates and the limit that holds each (step() only).
  SaturationReport saturation;
  /// The hard distance constraints, when the solver has them (Solver::setCollisionConstraint).
  DistanceReport distances;
  bool ok() const { return code == StepCode::Ok; }
};

class Solver {
 public:
  /// Largest and smallest entry setInverseWeights() accepts: beyond them J W^-1 J^T of a
  /// robot-sized Jacobian loses its digits or overflows.
  static constexpr double kMinInverseWeight = 1e-9;
  static constexpr double kMaxInverseWeight = 1e9;

  /// `cost` may be null (no null-space motion, intervals stay at their reference); the model,
  /// task set and cost must outlive the solver (temporaries do not compile). Throws ModelError
  /// when a task or the cost was built for another model (Model::id()) or the model has no
  /// coordinates, and
  /// std::invalid_argument for bad options.
  Solver(const Model& model, TaskSet& tasks, const Cost* cost, SolverOptions options = {});

  Solver(Model&&, TaskSet&, const Cost*, SolverOptions = {}) = delete;
  Solver(const Model&, TaskSet&&, const Cost*, SolverOptions = {}) = delete;
  Solver(Model&&, TaskSet&&, const Cost*, SolverOptions = {}) = delete;

  const SolverOptions& options() const { return options_; }
  /// Between steps; throws std::invalid_argument (and keeps the old options) on bad values.
  void setOptions(const SolverOptions& options);

  /// Coordinates the IK must not drive (the paper: the upper body's x and y, owned by the
  /// balance controller). Their velocity is an input of step(); their effect on the tasks is
  /// compensated ("regarded as external disturbance", Section II.B). Names as
  /// Model::velocityIndex() takes them (a floating joint's velocity names, e.g. "root_joint_vx").
  void setHeldOut(const std::vector<std::string>& dof_names);
  /// Throws std::out_of_range for dof outside [0, nv).
  bool heldOut(int dof) const;

  /// The diagonal of W^-1 (default: each coordinate's work range upper - lower, so that joints
  /// contribute according to their range). Throws std::invalid_argument (keeping the old
  /// weights) unless there are nv entries in [kMinInverseWeight, kMaxInverseWeight].
  void setInverseWeights(const Eigen::Ref<const Eigen::VectorXd>& inverse_weights);
  const Eigen::VectorXd& inverseWeights() const { return inverse_weight_; }

  /// Hard distance constraints (collision_constraint.hpp) that step() keeps above every task:
  /// a task that would bring a pair closer than the constraint allows is scaled down or slides
  /// along it, and status.distances says so. Null removes them. Between steps (it allocates);
  /// the constraint must outlive the solver or be removed first, and be built for the solver's
  /// model (ModelError otherwise). It adds its frames to kinematicSubset(). solve() ignores it.
  void setCollisionConstraint(CollisionConstraint* constraint);
  const CollisionConstraint* collisionConstraint() const { return constraint_; }

  /// One closed-loop step at 1/dt: forward kinematics at q, task errors, intervals, the joint
  /// velocity (eq. 2) inside the joint limits (saturating coordinates and scaling the task when
  /// needed; status.saturation says how) and integration. A transaction: when the returned
  /// status is not ok, q, the intervals, the task commands and held axes, the warm start and
  /// the previous velocity of the acceleration limits are as before the call (`data`, the
  /// tasks' cached values and the buffers below describe the rejected attempt, at the unchanged
  /// q). Of the poses in `data`, only those the tasks and the cost read are updated
  /// (kinematicSubset()); call forwardKinematics() for the others. They describe the q the step
  /// started from, or with SolverOptions::update_data_after_step the q it returns; the tasks'
  /// cached values (e.g. CenterOfMassTask::centerOfMass()) always describe the start.
  SolverStatus step(Data& data, Eigen::Ref<Eigen::VectorXd> q, double dt);

  /// As above, with the velocities of the held-out coordinates (nv entries; only the held-out
  /// ones are read; an empty vector means zero).
  SolverStatus step(Data& data, Eigen::Ref<Eigen::VectorXd> q, double dt,
                    const Eigen::Ref<const Eigen::VectorXd>& held_out_velocity);

  /// The lower-level solve for users with their own loop: qdot = J# xdot - alpha N W^-1 gradient
  /// (eq. 2) for a given J (rows <= the task set's size, nv columns), with damping and held-out
  /// coordinates (their qdot is 0) but no clamping.
  SolverStatus solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                     const Eigen::Ref<const Eigen::VectorXd>& xdot,
                     const Eigen::Ref<const Eigen::VectorXd>& gradient,
                     Eigen::Ref<Eigen::VectorXd> qdot);

  /// The joints and frames step() updates: those the tasks and the cost read (Task::framesRead),
  /// or all of them when one of these may read any.
  const KinematicSubset& kinematicSubset() const { return kinematics_; }

  /// Buffers of the last step, for logging and tests.
  const Eigen::MatrixXd& jacobian() const { return jacobian_; }
  const Eigen::VectorXd& jointVelocity() const { return qdot_; }
  const Eigen::VectorXd& taskError() const { return task_error_; }
  /// dH/dx of the last step's rows (eq. 9), computed when an interval is attached.
  const Eigen::VectorXd& taskGradient() const { return task_gradient_; }
  /// The q-dot box of the last step (joint_velocity_bounds.hpp); held-out coordinates unbounded.
  const JointVelocityBounds& velocityBounds() const { return bounds_; }

 private:
  // The columns one kind of solve works on: those that enter J W^-1 J^T and the products of
  // q-dot ("packed", with their W^-1) and those that move by the null-space term alone. step()
  // leaves out the columns no task writes; solve() takes a user's J and packs every active one.
  struct ColumnSet {
    std::vector<int> packed, gradient_only;
    Eigen::VectorXd weight;  // W^-1 of each packed column
  };

  void validate(const SolverOptions& o) const;

  // Per coordinate: may a task's Jacobian column be non-zero there (Task::columnsWritten)?
  static std::vector<bool> writtenColumns(const Model& model, const TaskSet& tasks);

  // Runs first among the constructor's checks (it initialises the first member that reads the
  // tasks): a task or cost of another model must be reported before its indices are used.
  // With `constraint`, its frames too (setCollisionConstraint()).
  static KinematicSubset readSubset(const Model& model, TaskSet& tasks, const Cost* cost,
                                    const CollisionConstraint* constraint = nullptr);

  // A floating joint's quaternion must be able to give a rotation (forward kinematics
  // normalises it).
  bool floatingRotationsValid(const Eigen::Ref<Eigen::VectorXd>& q) const;

  bool isPrismatic(int dof) const;

  SolverStatus fail(SolverStatus& status, StepCode code) const;

  // A failure after the step began to change state: the tasks and intervals roll back, the warm
  // start of the inverse iteration returns to its value before the step.
  // Cold and out of line, so that the checks in step() stay a compare and a branch.
  WBIK_NOINLINE SolverStatus reject(SolverStatus& status, StepCode code);
  WBIK_NOINLINE void restoreWarmStart();

  // Of the columns the gradient enters (all but the held-out ones).
  WBIK_NOINLINE bool gradientFinite() const;

  // W^-1 with held-out coordinates removed from the inversion (their weight is zero), the
  // columns that take part, and the clamping bounds (+-inf where a coordinate is not clamped).
  void updateActiveColumns();

  // Factorises J W^-1 J^T (+ row softness + singularity damping) as L D L^T: rows packed with
  // leading dimension m in factor_, D^-1 in inverse_diagonal_; J W^-1 g into
  // weighted_task_gradient_. False for a non-finite Jacobian.
  bool factorize(int m, const Eigen::Ref<const Eigen::VectorXd>& gradient, SolverStatus& status,
                 const ColumnSet& columns, bool with_softness = true);

  // The commanded task velocity into task_velocity_: each task's gain times its error per
  // second, minus the task motion the held-out velocities cause, which the IK compensates
  // (Section II.B). Their columns were checked finite by step().
  void commandTaskVelocity(int m, double dt);

  // q-dot of eq. 2 left the box: the saturated solve (solver/saturated_solve.hpp) on the packed
  // columns, each column no task writes clamped on its own (its motion is the null-space term
  // alone), and the report of what is held where.
  void saturate(int m, double dt, const double* q, SolverStatus& status);

  // The saturated solve's problem over `rows` rows of `jacobian` (column-major), the box of
  // bounds_, the null-space velocity of null_space_velocity_ and blocks ending at `row_ends`.
  SaturatedSolveProblem saturatedProblem(int rows, const Eigen::MatrixXd& jacobian,
                                         const ColumnSet& columns, const double* regularization,
                                         const double* velocity,
                                         const std::vector<int>& row_ends) const;

  // The blocks of rows of the active tasks, in the task set's order, into task_row_ends_.
  void buildTaskBlocks();

  // The saturation report of a saturated solve whose blocks [first_block, ...) are the tasks'.
  // Blocks from `soft_from` on (counted from first_block) had soft rows (damped), so that
  // reaching s = 1 does not mean the task was met: their scale is at most what was achieved.
  static constexpr int kNoSoftBlock = 1 << 30;
  void reportSaturation(const SaturatedSolve& solve, const SaturatedSolveResult& result,
                        int first_block, double dt, const double* q, SolverStatus& status,
                        int soft_from);

  // Columns no task writes (their motion is the null-space term alone) clamped to their box on
  // their own, and reported.
  void clampGradientOnlyColumns(double dt, const double* q, SolverStatus& status);

  // lambda^2 on the task rows of a solve with active distance constraints: max_damping, and
  // 1e-8 where that is 0 (the constraints' own rows get 1e-12).
  double constrainedTaskDamping() const { return std::max(options_.max_damping, 1e-8); }

  // The distance constraints' rows (there are `pairs`) against qdot_: a row the velocity breaks
  // is held at its bound above every task, and the saturated solve runs again with it, until no
  // row is broken (collision_constraint.hpp, docs/collision.md). Fills status.distances.
  void enforceDistances(int m, int pairs, double dt, const double* q, SolverStatus& status);

  // x^T J qdot / |x|^2 over rows [begin, begin + rows), clamped to [0, 1].
  double achievedFraction(int begin, int rows) const;

  // The block of the saturated solve that holds task t's rows (buildTaskBlocks()), -1 for none.
  int blockOfTask(int t) const;

  // Priority levels (Task::setLevel): the saturated solve with one block per level, level 0
  // damped as a stack of its own, the others damped against the levels above (docs/tasks.md).
  // False for a non-finite Jacobian. The status's singular value and damping are level 0's.
  bool solveLevels(int m, double dt, const double* q, SolverStatus& status);

  // A + lambda2 I = L D L^T into factor_ and inverse_diagonal_; false when not positive definite.
  bool cholesky(int m, double lambda2);
  // cholesky() with lambda2 / w on the diagonal of each row r of a task of weight w
  // (row_inverse_weight_) when `weighted`; A itself is left as it was.
  bool dampedCholesky(int m, double lambda2, bool weighted);

  // b[0..m) <- A^-1 b with the factors of the last factorisation.
  void solveInPlace(int m, double* b) const;

  // qdot = W^-1 (J^T y - alpha g), y = A^-1 (xdot + alpha J W^-1 g): eq. 2-3 without forming
  // J# or N (N W^-1 g = W^-1 g - J# J W^-1 g). `xdot` holds the task velocity in its head. One
  // dot product per packed column of J, which is contiguous; columns no task writes move by
  // -alpha W^-1 g alone, held-out coordinates get 0.
  template <typename Out>
  void jointVelocity(int m, Eigen::VectorXd& xdot,
                     const Eigen::Ref<const Eigen::VectorXd>& gradient, Out&& qdot,
                     const ColumnSet& columns);

  const Model& model_;
  TaskSet& tasks_;
  const Cost* cost_;
  SolverOptions options_;
  KinematicSubset kinematics_;
  int capacity_ = 0;
  Eigen::VectorXd inverse_weight_;
  std::vector<bool> held_out_;
  std::vector<bool> written_;
  ColumnSet step_columns_, solve_columns_;
  std::vector<int> held_columns_;
  std::vector<int> task_row_ends_, task_of_row_block_;
  std::vector<int> mimic_joints_;  // joints whose position is not their coordinate
  Eigen::VectorXd active_weight_, clamp_lower_, clamp_upper_;
  Eigen::VectorXd coordinates_;  // q per velocity coordinate (models with a floating joint)
  Eigen::VectorXd next_q_;       // the integrated q before it is accepted (floating joints)
  JointVelocityBounds bounds_;
  SaturatedSolve saturated_;
  Eigen::MatrixXd jacobian_;
  // capacity^2 entries each; the first m^2 hold the packed m x m matrices of the current step.
  Eigen::VectorXd system_, factor_, inverse_factor_, inverse_diagonal_;
  Eigen::VectorXd row_inverse_weight_, saved_diagonal_;  // Task::setWeight, per row
  Eigen::VectorXd softness_, regularization_, task_error_, task_velocity_, task_gradient_, work_m_,
      power_vector_;
  Eigen::VectorXd level_damping_;       // per row: lambda^2 / w of a lower level's rows
  Eigen::VectorXd saved_power_vector_;  // power_vector_ before the step, for reject()
  int saved_power_rows_ = 0;            // entries of it to restore; 0: nothing changed
  Eigen::VectorXd weighted_task_gradient_;
  Eigen::VectorXd gradient_, qdot_, previous_qdot_, null_space_velocity_, held_velocity_;
  // The distance constraints: their active rows above the task rows, for the saturated solve.
  CollisionConstraint* constraint_ = nullptr;
  SaturatedSolve constrained_;
  Eigen::MatrixXd constrained_jacobian_;
  Eigen::VectorXd constrained_velocity_, constrained_regularization_, constrained_damping_;
  std::vector<int> constrained_row_ends_, active_rows_;
  std::vector<bool> row_active_;
};

}  // namespace wbik
