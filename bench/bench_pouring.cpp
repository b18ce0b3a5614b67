// BM_PouringStep: one closed-loop step of the pouring example (Section V, case 4 intervals) with
// wbik's Solver; the same algorithm written by hand on KDL forward kinematics and Jacobians plus
// Eigen, as a user without wbik would; and KDL's own TreeIkSolverVel_wdls on both hands.
//
// The configurations stay away from the poles of the bottle's inclination (phi within 10 deg of
// 0 or 180 deg is redrawn): there the 1-D attitude task holds a tilt axis and blends in a second
// row (see wbik/tasks/attitude_1d_task.hpp), which the hand-written version does not reproduce.
// Away from them both compute the same thing, which the start-up check verifies.

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "bench_support.hpp"
#include "pouring_scenario.hpp"

#ifdef WBIK_HAVE_KDL
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeiksolvervel_wdls.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include "kdl_support.hpp"
#endif

namespace wbik_bench {
namespace {

namespace pouring = wbik::pouring;

constexpr unsigned kSeed = 20240503;
constexpr double kPoleMargin = 10.0 * pouring::kDeg;
constexpr double kTolerance = 1e-9;

/// Half-way through pouring: the bottle's inclination reference for every timed step.
constexpr double kPhiReference = 0.5 * pouring::kPi;

double bottleInclination(const wbik::Model& model, wbik::Data& data, const Eigen::VectorXd& q) {
  wbik::forwardKinematics(model, data, q);
  const Eigen::Vector3d a =
      data.frame_pose[static_cast<std::size_t>(model.frameIndex("bottle_tip"))].linear().col(2);
  return pouring::angleBetween(a, Eigen::Vector3d::UnitZ());
}

/// The scenario of case 4 with wbik: the model, task set, intervals and solver of
/// examples/pouring_scenario.hpp, stepped from configurations of the pool.
struct WbikPouring {
  wbik::Model model = pouring::makeModel(modelPath("asimo21.urdf"));
  pouring::Settings settings;
  pouring::Scenario scenario{model, pouring::paperCases()[3], settings};
  wbik::Data data{model};
  Pool<Eigen::VectorXd> pool =
      configurationPool(model, kSeed, 0.0, [this](const Eigen::VectorXd& q) {
        const double phi = bottleInclination(model, data, q);
        return phi > kPoleMargin && phi < pouring::kPi - kPoleMargin;
      });
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());

  WbikPouring() {
    scenario.inclination().setReference(kPhiReference);
    if (!scenario.box() || !scenario.cone())
      fail("case 4 of the pouring scenario has no intervals");
  }

  wbik::SolverStatus step(const Eigen::VectorXd& q_start, double dt) {
    q = q_start;
    return scenario.solver().step(data, q, dt);
  }
};

void pouringStepWbik(benchmark::State& state, WbikPouring& pouring_step) {
  double saturated = 0.0;
  for (auto _ : state) {
    const wbik::SolverStatus status =
        pouring_step.step(pouring_step.pool.next(), pouring_step.settings.dt);
    saturated += status.saturation.count;
    benchmark::DoNotOptimize(pouring_step.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["saturated_per_step"] =
      benchmark::Counter(saturated, benchmark::Counter::kAvgIterations);
}

/// BM_PouringStep/within_limits: the example's own closed loop of case 4 after the first 0.2 s,
/// where it has settled onto its task: each iteration is the next step of the run from the
/// configuration the last one left, with the run's inclination reference, cycling through the
/// pour and the return (the run ends where it started, upright). No joint limit is reached
/// there, which the start-up pass checks: the step is eq. 2 plus the check of the q-dot box.
/// BM_PouringStep/within_limits_data_updated: the same with SolverOptions::update_data_after_step,
/// the step plus the forward pass at the returned q.
struct WithinLimitsPouring {
  wbik::Model model = pouring::makeModel(modelPath("asimo21.urdf"));
  pouring::Settings settings;
  pouring::Scenario scenario{model, pouring::paperCases()[3], settings};
  wbik::Data data{model};
  std::vector<double> references;
  std::vector<char> pour_starts;
  Eigen::VectorXd reference = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd q;
  std::size_t index = 0;

  explicit WithinLimitsPouring(bool update_data_after_step = false) {
    wbik::SolverOptions options = scenario.solver().options();
    options.update_data_after_step = update_data_after_step;
    scenario.solver().setOptions(options);
    // The references of the run, from a run of its own; this scenario steps to the end of the
    // settling, so that its intervals carry the run's state from there on.
    pouring::Scenario run(model, pouring::paperCases()[3], settings);
    const int settle = static_cast<int>(std::lround(0.2 / settings.dt));
    const int steps = static_cast<int>(std::lround(settings.duration / settings.dt));
    for (int k = 0; k < steps; ++k) {
      const double t = run.time();
      if (!run.step().ok()) fail("the pouring run fails");
      if (k < settle && !scenario.step().ok()) fail("the pouring run fails");
      if (k >= settle) {
        references.push_back(run.phiReference());
        pour_starts.push_back(t < settings.pour_time && t + settings.dt >= settings.pour_time);
      }
    }
    q = scenario.q();
    int saturated = 0;
    for (std::size_t i = 0; i < 2 * references.size(); ++i)
      saturated += step().saturation.active();
    std::fprintf(stderr,
                 "wbik_bench: within-limits run: %d of %zu closed-loop steps reach a limit\n",
                 saturated, 2 * references.size());
    if (saturated > 0) fail("the within-limits run reaches a joint limit");
  }

  wbik::SolverStatus step() {
    if (pour_starts[index]) scenario.inclination().resetHeldAxis();
    reference[0] = references[index];
    index = index + 1 == references.size() ? 0 : index + 1;
    scenario.inclination().setReference(reference);
    return scenario.solver().step(data, q, settings.dt);
  }
};

void pouringStepWithinLimits(benchmark::State& state, WithinLimitsPouring& pouring_step) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(pouring_step.step());
    benchmark::DoNotOptimize(pouring_step.q.data());
    benchmark::ClobberMemory();
  }
}

#ifdef WBIK_HAVE_KDL
/// The pouring step as written by hand on KDL + Eigen, everything in KDL's joint order: the
/// task values and rows from two tip poses and two tip Jacobians, the weighted pseudo-inverse
/// with the joint-limit gradient in the null space (eq. 2-4), the gradient mapped into task
/// space (eq. 9) moving the box (eq. 10) and the cone (eq. 11-13), velocity and position limits.
/// Every parameter is read from the wbik scenario, so that both solve the same problem.
class KdlPouringStep {
 public:
  // 3 rows of the relative position, 2 of the inclination (the second softened to nothing away
  // from the poles, as wbik's task does) and 2 of the glass axis.
  static constexpr int kRows = 7;
  using Rows = Eigen::Matrix<double, kRows, Eigen::Dynamic>;
  using RowVector = Eigen::Matrix<double, kRows, 1>;
  using RowMatrix = Eigen::Matrix<double, kRows, kRows>;

  KdlPouringStep(WbikPouring& w, const KDL::Tree& tree, const KdlRobot& robot)
      : fk_(tree),
        jacobian_solver_(tree),
        J_bottle_(tree.getNrOfJoints()),
        J_glass_(tree.getNrOfJoints()),
        limits_(w.model, robot, heldOut(w)) {
    pouring::Scenario& scenario = w.scenario;
    const int n = robot.numJoints();
    const wbik::SolverOptions& options = scenario.solver().options();
    gain_ = options.gain;
    alpha_ = options.null_space_step;
    singular_threshold_ = options.singular_threshold;
    max_damping_ = options.max_damping;
    max_softness_ = scenario.inclination().options().max_softness;
    relative_reference_ = scenario.relativePosition().reference();
    phi_reference_ = kPhiReference;
    glass_reference_ = scenario.glassAxis().referenceAxis();
    box_half_sizes_ = scenario.box()->upperLimits();
    if (!(scenario.box()->lowerLimits() + box_half_sizes_).isZero(0.0))
      fail("the hand-written pouring step expects a symmetric box");
    box_step_ = scenario.box()->stepWidth();
    cone_angle_ = scenario.cone()->maxAngle();
    cone_step_ = scenario.cone()->stepWidth();
    box_band_ = scenario.box()->slowDownBand();
    cone_band_ = scenario.cone()->slowDownBand();
    box_max_step_ = scenario.box()->maxStep();
    cone_max_step_ = scenario.cone()->maxStep();
    cone_command_ = glass_reference_;

    // W^-1 with the held-out coordinates at zero (eq. 4's zero points, spans and the limits are
    // in limits_).
    inverse_weight_ = robot.toKdlOrder(scenario.solver().inverseWeights());
    for (int k = 0; k < n; ++k)
      if (limits_.held[k] != 0.0) inverse_weight_[k] = 0.0;

    J_.setZero(kRows, n);
    JW_.setZero(kRows, n);
    gradient_.setZero(n);
    weighted_gradient_.setZero(n);
    qdot_.setZero(n);
    power_vector_ = RowVector::Ones().normalized();
  }

  /// One step from q (changed in place), as wbik::Solver::step with no held-out velocity.
  void step(KDL::JntArray& q, double dt) {
    fk_.JntToCart(q, bottle_, "bottle_tip");
    fk_.JntToCart(q, glass_, "glass_orifice");
    jacobian_solver_.JntToJac(q, J_bottle_, "bottle_tip");
    jacobian_solver_.JntToJac(q, J_glass_, "glass_orifice");
    const Eigen::Map<const Eigen::Vector3d> p_bottle(bottle_.p.data), p_glass(glass_.p.data);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_bottle(bottle_.M.data),
        R_glass(glass_.M.data);
    const auto Jv_bottle = J_bottle_.data.topRows<3>(), Jw_bottle = J_bottle_.data.bottomRows<3>();
    const auto Jv_glass = J_glass_.data.topRows<3>(), Jw_glass = J_glass_.data.bottomRows<3>();

    // Eq. 5-6: bottle tip minus glass orifice.
    const Eigen::Vector3d relative = p_bottle - p_glass;
    J_.topRows<3>() = Jv_bottle - Jv_glass;
    // Eq. 7: phi = angle(a, e_z), d phi/dt = h . omega with the tilt axis h = e x a / |e x a|;
    // the second row (about a x h) carries no error and is softened away.
    const Eigen::Vector3d a = R_bottle.col(2), e = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d e_cross_a = e.cross(a);
    const double phi = std::atan2(e_cross_a.norm(), e.dot(a));
    const Eigen::Vector3d tilt = e_cross_a / e_cross_a.norm();
    const Eigen::Vector3d chi_axis = a.cross(tilt).normalized();
    J_.row(3).noalias() = tilt.transpose() * Jw_bottle;
    J_.row(4).noalias() = chi_axis.transpose() * Jw_bottle;
    // Eq. 8: the rows x, y of the auxiliary frame (z = glass axis, y = a_g x a_ref / |.|).
    const Eigen::Vector3d a_glass = R_glass.col(2);
    const Eigen::Vector3d aux_y = a_glass.cross(glass_reference_).normalized();
    const Eigen::Vector3d aux_x = aux_y.cross(a_glass);
    J_.row(5).noalias() = aux_x.transpose() * Jw_glass;
    J_.row(6).noalias() = aux_y.transpose() * Jw_glass;

    // Eq. 4: the joint-limit gradient, with the limit on each joint's side.
    limits_.gradient(q.data, gradient_);

    factorize();

    // Eq. 9: dH/dx = (J#)^T grad H = A^-1 J W^-1 grad H; it moves the intervals.
    weighted_gradient_ = inverse_weight_.cwiseProduct(gradient_);
    const RowVector J_weighted_gradient = J_ * weighted_gradient_;
    const RowVector task_gradient = llt_.solve(J_weighted_gradient);
    // Eq. 10: the box displacement of the relative position, slowed down in the band at the
    // walls, clipped per axis.
    Eigen::Vector3d box_step = -box_step_ * task_gradient.head<3>();
    if (!box_step.allFinite()) box_step.setZero();
    for (int i = 0; i < 3; ++i) {
      const double remaining = box_step[i] > 0.0 ? box_half_sizes_[i] - box_displacement_[i]
                                                 : box_displacement_[i] + box_half_sizes_[i];
      if (box_step[i] != 0.0)
        box_step[i] *= slowDownFactor(remaining, box_band_ * box_half_sizes_[i]);
    }
    if (box_step.norm() > box_max_step_) box_step *= box_max_step_ / box_step.norm();
    box_displacement_ =
        (box_displacement_ + box_step).cwiseMax(-box_half_sizes_).cwiseMin(box_half_sizes_);
    // Eq. 11-13: the glass command axis turned on the sphere (slowed down when it opens the
    // angle inside the band at the rim) and put back on the cone's rim.
    const Eigen::Vector3d rotation =
        -cone_step_ * (task_gradient[5] * aux_x + task_gradient[6] * aux_y);
    Eigen::Vector3d tangent = rotation.cross(cone_command_);
    if (!tangent.allFinite()) tangent.setZero();
    if (tangent.dot(glass_reference_) < 0.0)
      tangent *=
          slowDownFactor(cone_angle_ - pouring::angleBetween(glass_reference_, cone_command_),
                         cone_band_ * cone_angle_);
    if (tangent.norm() > cone_max_step_) tangent *= cone_max_step_ / tangent.norm();
    const double turn = tangent.norm();
    if (turn > 0.0)
      cone_command_ =
          (std::cos(turn) * cone_command_ + (std::sin(turn) / turn) * tangent).normalized();
    if (pouring::angleBetween(glass_reference_, cone_command_) > cone_angle_) {
      Eigen::Vector3d axis = glass_reference_.cross(cone_command_);
      axis = (axis - axis.dot(glass_reference_) * glass_reference_).normalized();
      const double c = std::cos(cone_angle_), s = std::sin(cone_angle_);
      cone_command_ = (c * glass_reference_ + s * axis.cross(glass_reference_) +
                       ((1.0 - c) * axis.dot(glass_reference_)) * axis)
                          .normalized();
    }

    // Task errors against the displaced commands.
    RowVector error;
    error.head<3>() = relative_reference_ + box_displacement_ - relative;
    error[3] = std::clamp(phi_reference_, 0.0, pouring::kPi) - phi;
    error[4] = 0.0;
    const Eigen::Vector3d to_command = a_glass.cross(cone_command_);
    const double sine = to_command.norm();
    const Eigen::Vector3d glass_rotation =
        (std::atan2(sine, a_glass.dot(cone_command_)) / sine) * to_command;
    error[5] = aux_x.dot(glass_rotation);
    error[6] = aux_y.dot(glass_rotation);

    // Eq. 2-3 without forming J# or N: qdot = W^-1 J^T A^-1 (xdot + alpha J W^-1 g) - alpha W^-1 g.
    const RowVector y = llt_.solve((gain_ / dt) * error + alpha_ * J_weighted_gradient);
    qdot_.noalias() = JW_.transpose() * y;
    qdot_ -= alpha_ * weighted_gradient_;

    // Velocity limits scale the whole step, position limits clip each bounded joint.
    limits_.integrate(qdot_, dt, q, clamp_velocity_, clamp_position_);
  }

  const Eigen::VectorXd& jointVelocity() const { return qdot_; }
  void setVelocityClamping(bool on) { clamp_velocity_ = on; }
  void setPositionClamping(bool on) { clamp_position_ = on; }

 private:
  // 1 outside the band of width `band` at an interval's boundary, falling linearly to 0 at it.
  static double slowDownFactor(double remaining, double band) {
    if (!(band > 0.0) || remaining >= band) return 1.0;
    return remaining > 0.0 ? remaining / band : 0.0;
  }

  // A = J W^-1 J^T with the soft row, its Cholesky factor, and the damping wbik's solver adds
  // when the smallest singular value of J W^-1/2 (three inverse iterations) is small.
  void factorize() {
    JW_.noalias() = J_ * inverse_weight_.asDiagonal();
    RowMatrix A;
    A.noalias() = JW_ * J_.transpose();
    A(4, 4) += max_softness_ * std::max(A(4, 4), 1e-12 * std::max(1.0, A.diagonal().maxCoeff()));
    dampedFactorization(A, singular_threshold_, max_damping_, power_vector_, llt_);
  }

  static Eigen::VectorXd heldOut(WbikPouring& w) {
    Eigen::VectorXd held(w.model.nv());
    for (int i = 0; i < w.model.nv(); ++i)
      held[i] = w.scenario.solver().heldOut(i) ? 1.0 : 0.0;
    return held;
  }

  KDL::TreeFkSolverPos_recursive fk_;
  KDL::TreeJntToJacSolver jacobian_solver_;
  KDL::Frame bottle_, glass_;
  KDL::Jacobian J_bottle_, J_glass_;

  double gain_ = 1.0, alpha_ = 0.0, singular_threshold_ = 0.0, max_damping_ = 0.0;
  double max_softness_ = 0.0;
  bool clamp_velocity_ = true, clamp_position_ = true;
  Eigen::Vector3d relative_reference_, glass_reference_, box_half_sizes_;
  double phi_reference_ = 0.0;
  double box_step_ = 0.0, cone_angle_ = 0.0, cone_step_ = 0.0;
  double box_band_ = 0.0, cone_band_ = 0.0, box_max_step_ = 0.0, cone_max_step_ = 0.0;
  KdlJointLimits limits_;
  Eigen::VectorXd inverse_weight_;

  Rows J_, JW_;
  Eigen::LLT<RowMatrix> llt_;
  Eigen::VectorXd gradient_, weighted_gradient_, qdot_;
  // State carried from step to step, as in wbik's intervals and solver.
  Eigen::Vector3d box_displacement_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cone_command_ = Eigen::Vector3d::UnitZ();
  RowVector power_vector_;
};

struct KdlPouring {
  KdlRobot robot;
  Pool<KDL::JntArray> pool;
  KdlPouringStep hand_written;
  KDL::JntArray q;

  explicit KdlPouring(WbikPouring& w)
      : robot(w.model, kdlTree(modelPath("asimo21.urdf"), w.model)),
        pool(robot.toKdl(w.pool)),
        hand_written(w, robot.tree, robot),
        q(robot.tree.getNrOfJoints()) {}

  void step(const KDL::JntArray& q_start, double dt) {
    q = q_start;
    hand_written.step(q, dt);
  }
};

void pouringStepKdl(benchmark::State& state, KdlPouring& pouring_step, double dt) {
  for (auto _ : state) {
    pouring_step.step(pouring_step.pool.next(), dt);
    benchmark::DoNotOptimize(pouring_step.q.data.data());
    benchmark::ClobberMemory();
  }
}

/// KDL's weighted damped least squares on both tips (12-D): a velocity twist per tip toward its
/// pose in the standing posture, with the joint weights of wbik's W^-1 (the held-out joints at
/// zero). It knows no null-space criterion and no intervals; it is there for reference.
struct KdlTreeWdls {
  KDL::TreeFkSolverPos_recursive fk;
  KDL::TreeIkSolverVel_wdls ik;
  KDL::Frame bottle_target, glass_target, bottle, glass;
  KDL::Twists twists;
  KDL::JntArray q, qdot;

  KdlTreeWdls(WbikPouring& w, const KdlPouring& k)
      : fk(k.robot.tree),
        ik(k.robot.tree, {"bottle_tip", "glass_orifice"}),
        q(k.robot.tree.getNrOfJoints()),
        qdot(k.robot.tree.getNrOfJoints()) {
    Eigen::VectorXd weights = k.robot.toKdlOrder(w.scenario.solver().inverseWeights());
    // Mq weighs the norm of qdot as qdot^T Mq^-2 qdot: Mq = W^-1/2 gives wbik's weighted norm.
    Eigen::VectorXd held = Eigen::VectorXd::Zero(w.model.nv());
    for (int i = 0; i < w.model.nv(); ++i)
      held[i] = w.scenario.solver().heldOut(i) ? 1.0 : 0.0;
    const Eigen::VectorXd held_kdl = k.robot.toKdlOrder(held);
    for (Eigen::Index i = 0; i < weights.size(); ++i)
      weights[i] = held_kdl[i] != 0.0 ? 0.0 : std::sqrt(weights[i]);
    ik.setWeightJS(weights.asDiagonal());
    const KDL::JntArray standing = k.robot.toKdl(pouring::standingPosture(w.model));
    fk.JntToCart(standing, bottle_target, "bottle_tip");
    fk.JntToCart(standing, glass_target, "glass_orifice");
    twists["bottle_tip"] = KDL::Twist::Zero();
    twists["glass_orifice"] = KDL::Twist::Zero();
  }

  void step(const KDL::JntArray& q_start, double dt) {
    q = q_start;
    fk.JntToCart(q, bottle, "bottle_tip");
    fk.JntToCart(q, glass, "glass_orifice");
    twists["bottle_tip"] = KDL::diff(bottle, bottle_target, dt);
    twists["glass_orifice"] = KDL::diff(glass, glass_target, dt);
    ik.CartToJnt(q, twists, qdot);
    for (unsigned k = 0; k < q.rows(); ++k)
      q(k) += dt * qdot(k);
  }
};

void pouringStepKdlTreeWdls(benchmark::State& state, KdlTreeWdls& wdls, KdlPouring& kdl,
                            double dt) {
  for (auto _ : state) {
    wdls.step(kdl.pool.next(), dt);
    benchmark::DoNotOptimize(wdls.q.data.data());
    benchmark::ClobberMemory();
  }
}

enum class CheckRun {
  Pool,                    // every configuration of the pool, in order
  PoolWithoutSpeedLimits,  // the same without the joint speed limits
  ClosedLoop,              // 2000 steps from the pool's first configuration, each from the last
};

// Both steps side by side (the intervals and the damping estimate carry their state from one
// step to the next in both): joint velocities and the integrated configurations. Far from the
// task, as random configurations are, every step exceeds the joint speed limits and is scaled
// down uniformly, hence the run without the limits; the closed loop converges to the task and
// drives the intervals into their slow-down bands and onto their boundaries.
void checkAgainstHandWritten(WbikPouring& w, KdlPouring& k, CheckRun run) {
  const double dt = w.settings.dt;
  const wbik::SolverOptions options = w.scenario.solver().options();
  // wbik keeps the limits inside the solve (docs/limits.md), which the hand-written step does
  // not reproduce: where a limit is reached, the two differ by design. The pool with the limits
  // is compared only where none is reached; the other runs compare eq. 2 without limits.
  const bool limits = run == CheckRun::Pool;
  wbik::SolverOptions changed = options;
  changed.clamp_velocity = changed.clamp_position = limits;
  w.scenario.solver().setOptions(changed);
  k.hand_written.setVelocityClamping(limits);
  k.hand_written.setPositionClamping(limits);
  const int steps = run == CheckRun::ClosedLoop ? 2000 : static_cast<int>(w.pool.size());
  Eigen::VectorXd q_wbik = w.pool[0];
  KDL::JntArray q_kdl = k.pool[0];
  double qdot_difference = 0.0, q_difference = 0.0, largest_qdot = 0.0;
  double box_use = 0.0, cone_use = 0.0;
  int damped = 0, clamped = 0, saturated = 0;
  for (int i = 0; i < steps; ++i) {
    if (run != CheckRun::ClosedLoop) {
      q_wbik = w.pool[static_cast<std::size_t>(i)];
      q_kdl = k.pool[static_cast<std::size_t>(i)];
    }
    const wbik::SolverStatus status = w.step(q_wbik, dt);
    if (!status.ok()) fail(std::string("the pouring step fails: ") + wbik::toString(status.code));
    damped += status.damped;
    clamped += status.velocity_clamped;
    saturated += status.saturation.count;
    k.step(q_kdl, dt);
    if (status.saturation.active()) {
      q_wbik = w.q;
      q_kdl = k.q;
      continue;
    }
    const Eigen::VectorXd qdot = k.robot.toWbikOrder(k.hand_written.jointVelocity());
    const Eigen::VectorXd q = k.robot.toWbikOrder(k.q.data);
    qdot_difference = std::max(qdot_difference,
                               (w.scenario.solver().jointVelocity() - qdot).cwiseAbs().maxCoeff());
    q_difference = std::max(q_difference, (w.q - q).cwiseAbs().maxCoeff());
    largest_qdot = std::max(largest_qdot, qdot.cwiseAbs().maxCoeff());
    box_use = std::max(box_use, w.scenario.box()
                                    ->displacement()
                                    .cwiseQuotient(w.scenario.box()->upperLimits())
                                    .cwiseAbs()
                                    .maxCoeff());
    cone_use =
        std::max(cone_use, w.scenario.cone()->displacementAngle() / w.scenario.cone()->maxAngle());
    q_wbik = w.q;
    q_kdl = k.q;
  }
  w.scenario.solver().setOptions(options);
  k.hand_written.setVelocityClamping(options.clamp_velocity);
  k.hand_written.setPositionClamping(options.clamp_position);
  const char* names[] = {"pool", "pool without limits", "closed loop without limits"};
  std::fprintf(stderr,
               "wbik_bench: pouring steps, %s: %d steps, %d damped, %d at a speed limit, "
               "%.2f saturated coordinates per step, largest |qdot| %.2f; largest use of the box "
               "%.0f %%, of the cone %.0f %%\n",
               names[static_cast<int>(run)], steps, damped, clamped,
               static_cast<double>(saturated) / steps, largest_qdot, 100.0 * box_use,
               100.0 * cone_use);
  reportCheck("pouring step qdot, wbik vs KDL + Eigen by hand", qdot_difference, kTolerance);
  reportCheck("pouring step q + dt qdot, wbik vs KDL + Eigen by hand", q_difference, kTolerance);
}
#endif

// The whole example as the `pouring` binary runs it: the four cases of 10 s at 500 Hz, each
// with its own set-up (issue 7 asks for well under a second).
void pouringFourCases(benchmark::State& state, const wbik::Model& model) {
  const pouring::Settings settings;
  for (auto _ : state) {
    double peak = 0.0;
    for (const pouring::Intervals& intervals : pouring::paperCases())
      peak += pouring::run(model, intervals, settings).peak_cost;
    benchmark::DoNotOptimize(peak);
  }
  state.counters["steps"] = 4.0 * settings.duration / settings.dt;
}

// One sample of the pouring recording (pouring --trajectory): both frames' poses from Data, q, the
// cost, the box, the cone, the solver status and two status values. KDL has nothing like it.
void trajectoryRecordSample(benchmark::State& state, WbikPouring& pouring_step) {
  pouring::Scenario& s = pouring_step.scenario;
  wbik::TrajectoryRecorder recorder(pouring_step.model);
  const pouring::RecordingChannels c = pouring::prepareRecording(recorder, s.intervals(), 1 << 16);
  const wbik::SolverStatus status = s.step();
  const Eigen::Vector3d glass = s.point("glass_orifice"), tip = s.point("bottle_tip");
  const Eigen::Vector3d half(0.02, 0.02, 0.04), axis = s.axis("glass_orifice");
  double t = 0.0;
  for (auto _ : state) {
    if (recorder.size() == recorder.capacity()) recorder.clear();  // keeps the room
    recorder.record(t, s.q(), s.data(), status);
    recorder.setCost(c.cost, 0.5);
    recorder.setBox(c.box, glass, half, Eigen::Quaterniond::Identity(), tip, tip);
    recorder.setCone(c.cone, glass, Eigen::Vector3d::UnitZ(), 0.26, axis, axis);
    recorder.setStatusValue(c.phi_ref, t);
    recorder.setStatusValue(c.phi, t);
    t += 1e-3;
    benchmark::ClobberMemory();
  }
}

}  // namespace

void registerPouringBenchmarks() {
  static WbikPouring wbik_pouring;
  benchmark::RegisterBenchmark("BM_PouringStep/wbik", pouringStepWbik, std::ref(wbik_pouring));
  static WithinLimitsPouring within_limits;
  benchmark::RegisterBenchmark("BM_PouringStep/within_limits", pouringStepWithinLimits,
                               std::ref(within_limits));
  static WithinLimitsPouring within_limits_data_updated(true);
  benchmark::RegisterBenchmark("BM_PouringStep/within_limits_data_updated", pouringStepWithinLimits,
                               std::ref(within_limits_data_updated));
  benchmark::RegisterBenchmark("BM_PouringRun/four_cases", pouringFourCases,
                               std::cref(wbik_pouring.model))
      ->Unit(benchmark::kMillisecond);
  static WbikPouring recorded_pouring;
  benchmark::RegisterBenchmark("BM_TrajectoryRecord/pouring_sample", trajectoryRecordSample,
                               std::ref(recorded_pouring));
#ifdef WBIK_HAVE_KDL
  static KdlPouring kdl_pouring(wbik_pouring);
  checkAgainstHandWritten(wbik_pouring, kdl_pouring, CheckRun::PoolWithoutSpeedLimits);
  checkAgainstHandWritten(wbik_pouring, kdl_pouring, CheckRun::ClosedLoop);
  static KdlTreeWdls kdl_wdls(wbik_pouring, kdl_pouring);
  const double dt = wbik_pouring.settings.dt;
  benchmark::RegisterBenchmark("BM_PouringStep/kdl", pouringStepKdl, std::ref(kdl_pouring), dt);
  benchmark::RegisterBenchmark("BM_PouringStep/kdl_tree_wdls", pouringStepKdlTreeWdls,
                               std::ref(kdl_wdls), std::ref(kdl_pouring), dt);
#endif
}

}  // namespace wbik_bench
