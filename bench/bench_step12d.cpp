// BM_Step12D: the two-hand stack on asimo21, a PositionTask and an OrientationTask per hand (12
// rows), with the joint-limit cost in the null space and default solver options: one
// Solver::step per iteration (/asimo21), and the same step written by hand on KDL chains and
// Eigen (/kdl), checked at start-up against wbik's q-dot; /asimo21_three_levels is the same stack
// on three priority levels (Task::setLevel).
//
// Each entry of the pool is a configuration and both hands' targets one tracking step away from
// it: the hands' poses moved by up to kMaxHandSpeed * dt and kMaxHandTurnRate * dt at 500 Hz.
// The configurations are drawn in the middle of the joint ranges, and entries whose step would
// reach a joint limit or be damped near a singularity are redrawn; the start-up pass then
// checks that no step of the pool reaches a limit, so that the case times eq. 2 plus the check
// of the q-dot box, and fails otherwise.

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "wbik/data.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

#ifdef WBIK_HAVE_KDL
#include "kdl_support.hpp"
#endif

namespace wbik_bench {
namespace {

constexpr unsigned kSeed = 20240512;
constexpr double kDt = 0.002;  // the pouring example's 500 Hz
// Configurations in the middle 30 % of each joint range: toward the ends of the short trunk
// ranges (ub_x, ub_y +-0.1 m) the null-space term alone asks for more than their speed limits.
// About half of the draws are kept; most of the others saturate ub_x, ub_y or a shoulder
// joint (the middle of the shoulder roll range, 1.4 rad, is near the shoulder's singularity).
constexpr double kRangeMargin = 0.35;
// The targets: up to 0.25 m/s and 1 rad/s of hand motion in one step (0.5 mm, 0.11 deg). With
// the default gain of 1, q-dot is the whole error over dt: a few centimetres in one step would
// ask for metres per second and saturate every step.
constexpr double kMaxHandSpeed = 0.25;
constexpr double kMaxHandTurnRate = 1.0;

const char* const kLeftHand = "l_hand_ref";
const char* const kRightHand = "r_hand_ref";

/// A configuration and both hands' targets.
struct TwoHandSample {
  Eigen::VectorXd q;
  Eigen::Vector3d left_position, right_position;
  Eigen::Quaterniond left_rotation, right_rotation;
};

Eigen::Vector3d randomUnitVector(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

/// A pose moved by at most `distance` and `angle` (uniform length, uniform direction).
void moveTarget(const Eigen::Isometry3d& pose, std::mt19937& rng, Eigen::Vector3d& position,
                Eigen::Quaterniond& rotation) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  position = pose.translation() + kMaxHandSpeed * kDt * unit(rng) * randomUnitVector(rng);
  const Eigen::AngleAxisd turn(kMaxHandTurnRate * kDt * unit(rng), randomUnitVector(rng));
  rotation = Eigen::Quaterniond(turn.toRotationMatrix() * pose.linear()).normalized();
}

/// The wbik side: the model, the four tasks, the cost, the solver, and the pool.
struct WbikStep12D {
  wbik::Model model = wbik::loadUrdfFile(modelPath("asimo21.urdf"));
  wbik::Data data{model};
  wbik::JointLimitCost cost{model};
  wbik::TaskSet tasks;
  wbik::PositionTask& left_position = tasks.add<wbik::PositionTask>(model, kLeftHand);
  wbik::OrientationTask& left_orientation = tasks.add<wbik::OrientationTask>(model, kLeftHand);
  wbik::PositionTask& right_position = tasks.add<wbik::PositionTask>(model, kRightHand);
  wbik::OrientationTask& right_orientation = tasks.add<wbik::OrientationTask>(model, kRightHand);
  wbik::Solver solver{model, tasks, &cost};
  Pool<TwoHandSample> pool{drawPool()};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());

  WbikStep12D() {
    int limited = 0, damped = 0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      const wbik::SolverStatus status = step(pool[i]);
      if (!status.ok())
        fail(std::string("BM_Step12D: a step fails: ") + wbik::toString(status.code));
      limited += status.saturation.active() || status.velocity_clamped || status.position_clamped;
      damped += status.damped;
    }
    std::fprintf(stderr,
                 "wbik_bench: BM_Step12D pool: %d of %zu steps reach a joint limit, %d damped\n",
                 limited, pool.size(), damped);
    if (limited > 0) fail("BM_Step12D: the pool reaches a joint limit");
    if (damped > 0) fail("BM_Step12D: the pool has damped steps");
  }

  void setTargets(const TwoHandSample& s) {
    left_position.setReference(s.left_position);
    left_orientation.setReference(s.left_rotation);
    right_position.setReference(s.right_position);
    right_orientation.setReference(s.right_rotation);
  }

  wbik::SolverStatus step(const TwoHandSample& s) {
    setTargets(s);
    q = s.q;
    return solver.step(data, q, kDt);
  }

 private:
  std::vector<TwoHandSample> drawPool() {
    std::mt19937 rng(kSeed);
    std::vector<TwoHandSample> samples;
    int drawn = 0;
    const int left = model.frameIndex(kLeftHand), right = model.frameIndex(kRightHand);
    while (samples.size() < Pool<TwoHandSample>::kSize) {
      if (++drawn > 20 * static_cast<int>(Pool<TwoHandSample>::kSize))
        fail("BM_Step12D: too few configurations stay inside the limits");
      TwoHandSample s;
      s.q = wbik::randomConfiguration(model, rng, kRangeMargin);
      wbik::forwardKinematics(model, data, s.q);
      moveTarget(data.frame_pose[static_cast<std::size_t>(left)], rng, s.left_position,
                 s.left_rotation);
      moveTarget(data.frame_pose[static_cast<std::size_t>(right)], rng, s.right_position,
                 s.right_rotation);
      const wbik::SolverStatus status = step(s);
      if (status.ok() && !status.saturation.active() && !status.velocity_clamped &&
          !status.position_clamped && !status.damped)
        samples.push_back(std::move(s));
    }
    std::fprintf(stderr,
                 "wbik_bench: BM_Step12D pool: %d configurations drawn for %zu, the others' "
                 "steps reach a joint limit or are damped\n",
                 drawn, samples.size());
    return samples;
  }
};

void step12DWbik(benchmark::State& state, WbikStep12D& w) {
  double saturated = 0.0;
  for (auto _ : state) {
    const wbik::SolverStatus status = w.step(w.pool.next());
    saturated += status.saturation.count;
    benchmark::DoNotOptimize(w.q.data());
    benchmark::ClobberMemory();
  }
  state.counters["saturated_per_step"] =
      benchmark::Counter(saturated, benchmark::Counter::kAvgIterations);
}

#ifdef WBIK_HAVE_KDL
constexpr double kCheckTolerance = 1e-9;  // relative to the largest |q-dot|

/// The same step as written by hand on KDL + Eigen, in KDL's joint order: a chain from the root
/// to each hand (ChainFkSolverPos_recursive, ChainJntToJacSolver), the rows of both hands'
/// Jacobians scattered into a 12 x nv J (position, then angular velocity, per hand, as wbik's
/// task order), the errors p_target - p and log(R_target R^T), the weighted pseudo-inverse with
/// W^-1 the joint ranges and the joint-limit gradient in the null space (eq. 2-4), the damping
/// near singularities, and the speed and position limits. Every parameter is read from the
/// wbik solver, so that both solve the same problem.
class KdlStep12D {
 public:
  static constexpr int kRows = 12;
  using Rows = Eigen::Matrix<double, kRows, Eigen::Dynamic>;
  using RowVector = Eigen::Matrix<double, kRows, 1>;
  using RowMatrix = Eigen::Matrix<double, kRows, kRows>;

  KdlStep12D(const WbikStep12D& w, const KdlRobot& robot)
      : left_(robot.tree, kLeftHand),
        right_(robot.tree, kRightHand),
        limits_(w.model, robot, Eigen::VectorXd::Zero(w.model.nv())),
        inverse_weight_(robot.toKdlOrder(w.solver.inverseWeights())) {
    const wbik::SolverOptions& options = w.solver.options();
    gain_ = options.gain;
    alpha_ = options.null_space_step;
    singular_threshold_ = options.singular_threshold;
    max_damping_ = options.max_damping;
    const int n = robot.numJoints();
    J_.setZero(kRows, n);
    JW_.setZero(kRows, n);
    gradient_.setZero(n);
    weighted_gradient_.setZero(n);
    qdot_.setZero(n);
    power_vector_ = RowVector::Ones().normalized();
  }

  /// One step from q (changed in place) toward the targets, as wbik::Solver::step.
  void step(KDL::JntArray& q, const Eigen::Vector3d& left_position,
            const Eigen::Matrix3d& left_rotation, const Eigen::Vector3d& right_position,
            const Eigen::Matrix3d& right_rotation, double dt) {
    left_.update(q);
    right_.update(q);
    left_.scatterJacobian(J_.topRows<6>());
    right_.scatterJacobian(J_.bottomRows<6>());

    RowVector error;
    handError(left_.pose(), left_position, left_rotation, error.head<6>());
    handError(right_.pose(), right_position, right_rotation, error.tail<6>());

    limits_.gradient(q.data, gradient_);
    JW_.noalias() = J_ * inverse_weight_.asDiagonal();
    RowMatrix A;
    A.noalias() = JW_ * J_.transpose();
    dampedFactorization(A, singular_threshold_, max_damping_, power_vector_, llt_);

    // Eq. 2-3 without forming J# or N: qdot = W^-1 J^T A^-1 (xdot + alpha J W^-1 g) - alpha W^-1 g.
    weighted_gradient_ = inverse_weight_.cwiseProduct(gradient_);
    RowVector rhs = (gain_ / dt) * error;
    rhs.noalias() += alpha_ * (J_ * weighted_gradient_);
    const RowVector y = llt_.solve(rhs);
    qdot_.noalias() = JW_.transpose() * y;
    qdot_ -= alpha_ * weighted_gradient_;

    limits_.integrate(qdot_, dt, q);
  }

  const Eigen::VectorXd& jointVelocity() const { return qdot_; }

 private:
  // The position error and the rotation vector e with exp([e]x) R = R_target, in world axes.
  template <typename Out>
  static void handError(const KDL::Frame& pose, const Eigen::Vector3d& position,
                        const Eigen::Matrix3d& rotation, Out&& error) {
    const Eigen::Map<const Eigen::Vector3d> p(pose.p.data);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(pose.M.data);
    error.template head<3>() = position - p;
    const Eigen::AngleAxisd turn(Eigen::Matrix3d(rotation * R.transpose()));
    error.template tail<3>() = turn.angle() * turn.axis();
  }

  KdlTipChain left_, right_;
  KdlJointLimits limits_;
  Eigen::VectorXd inverse_weight_;
  double gain_ = 1.0, alpha_ = 0.0, singular_threshold_ = 0.0, max_damping_ = 0.0;
  Rows J_, JW_;
  Eigen::LLT<RowMatrix> llt_;
  Eigen::VectorXd gradient_, weighted_gradient_, qdot_;
  RowVector power_vector_;
};

/// The pool in KDL's terms: joint arrays in KDL's order, the target rotations as matrices (the
/// ones wbik's OrientationTask stores for the quaternions).
struct KdlSample {
  KDL::JntArray q;
  Eigen::Vector3d left_position, right_position;
  Eigen::Matrix3d left_rotation, right_rotation;
};

std::vector<KdlSample> kdlSamples(const WbikStep12D& w, const KdlRobot& robot) {
  std::vector<KdlSample> samples;
  for (std::size_t i = 0; i < w.pool.size(); ++i) {
    const TwoHandSample& s = w.pool[i];
    samples.push_back({robot.toKdl(s.q), s.left_position, s.right_position,
                       s.left_rotation.normalized().toRotationMatrix(),
                       s.right_rotation.normalized().toRotationMatrix()});
  }
  return samples;
}

struct KdlTwoHands {
  KdlRobot robot;
  Pool<KdlSample> pool;
  KdlStep12D hand_written;
  KDL::JntArray q;

  explicit KdlTwoHands(const WbikStep12D& w)
      : robot(w.model, kdlTree(modelPath("asimo21.urdf"))),
        pool(kdlSamples(w, robot)),
        hand_written(w, robot),
        q(robot.tree.getNrOfJoints()) {}

  void step(const KdlSample& s) {
    q = s.q;
    hand_written.step(q, s.left_position, s.left_rotation, s.right_position, s.right_rotation, kDt);
  }
};

void step12DKdl(benchmark::State& state, KdlTwoHands& k) {
  for (auto _ : state) {
    k.step(k.pool.next());
    benchmark::DoNotOptimize(k.q.data.data());
    benchmark::ClobberMemory();
  }
}

// Both steps over the whole pool, in the order the cases take it: q-dot (relative to the largest
// |q-dot| of the step) and the integrated q.
void checkAgainstHandWritten(WbikStep12D& w, KdlTwoHands& k) {
  double qdot_difference = 0.0, q_difference = 0.0, largest_qdot = 0.0;
  for (std::size_t i = 0; i < w.pool.size(); ++i) {
    if (!w.step(w.pool[i]).ok()) fail("BM_Step12D: a step fails");
    k.step(k.pool[i]);
    const Eigen::VectorXd qdot = k.robot.toWbikOrder(k.hand_written.jointVelocity());
    const Eigen::VectorXd& qdot_wbik = w.solver.jointVelocity();
    const double scale = qdot_wbik.cwiseAbs().maxCoeff();
    qdot_difference = std::max(qdot_difference, (qdot_wbik - qdot).cwiseAbs().maxCoeff() / scale);
    q_difference =
        std::max(q_difference, (w.q - k.robot.toWbikOrder(k.q.data)).cwiseAbs().maxCoeff());
    largest_qdot = std::max(largest_qdot, scale);
  }
  std::fprintf(stderr, "wbik_bench: BM_Step12D pool: %zu steps, largest |qdot| %.2f\n",
               w.pool.size(), largest_qdot);
  reportCheck("two-hand step qdot (relative), wbik vs KDL + Eigen by hand", qdot_difference,
              kCheckTolerance);
  reportCheck("two-hand step q + dt qdot, wbik vs KDL + Eigen by hand", q_difference,
              kCheckTolerance);
}
#endif

}  // namespace

void registerStep12DBenchmarks() {
  static WbikStep12D wbik_step;
  benchmark::RegisterBenchmark("BM_Step12D/asimo21", step12DWbik, std::ref(wbik_step));
  // The same stack and pool on three priority levels: both positions, then the left hand's
  // orientation, then the right hand's.
  static WbikStep12D leveled;
  leveled.left_orientation.setLevel(1);
  leveled.right_orientation.setLevel(2);
  benchmark::RegisterBenchmark("BM_Step12D/asimo21_three_levels", step12DWbik, std::ref(leveled));
#ifdef WBIK_HAVE_KDL
  static KdlTwoHands kdl_step(wbik_step);
  checkAgainstHandWritten(wbik_step, kdl_step);
  benchmark::RegisterBenchmark("BM_Step12D/kdl", step12DKdl, std::ref(kdl_step));
#endif
}

}  // namespace wbik_bench
