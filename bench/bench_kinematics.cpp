// BM_ForwardKinematics and BM_HandJacobians: the world poses and 6 x nv Jacobians of both hand
// reference frames of asimo21, with wbik and with KDL (TreeFkSolverPos_recursive and
// TreeJntToJacSolver per tip), on the same pool of configurations.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <algorithm>
#include <memory>

#include "bench_support.hpp"
#include "wbik/data.hpp"
#include "wbik/kinematics.hpp"

#ifdef WBIK_HAVE_KDL
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include "kdl_support.hpp"
#endif

namespace wbik_bench {
namespace {

constexpr unsigned kSeed = 20240501;
constexpr double kTolerance = 1e-9;

using Jacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;

struct WbikHands {
  const wbik::Model& model = asimo();
  wbik::Data data{model};
  Pool<Eigen::VectorXd> pool = configurationPool(model, kSeed);
  int left = model.frameIndex("l_hand_ref");
  int right = model.frameIndex("r_hand_ref");
  Jacobian6 J_left = Jacobian6::Zero(6, model.nv());
  Jacobian6 J_right = Jacobian6::Zero(6, model.nv());
  // Both hands and the joints on their paths, as KDL's per-tip solvers compute.
  wbik::KinematicSubset hands{model, {left, right}};

  void poses(const Eigen::VectorXd& q) { wbik::forwardKinematics(model, data, q, hands); }
  void jacobians(const Eigen::VectorXd& q) {
    wbik::forwardKinematics(model, data, q, hands);
    wbik::frameJacobian(model, data, left, J_left);
    wbik::frameJacobian(model, data, right, J_right);
  }
};

void forwardKinematicsWbik(benchmark::State& state, WbikHands& hands) {
  for (auto _ : state) {
    hands.poses(hands.pool.next());
    benchmark::DoNotOptimize(hands.data.frame_pose[static_cast<std::size_t>(hands.left)]);
    benchmark::DoNotOptimize(hands.data.frame_pose[static_cast<std::size_t>(hands.right)]);
    benchmark::ClobberMemory();
  }
}

void handJacobiansWbik(benchmark::State& state, WbikHands& hands) {
  for (auto _ : state) {
    hands.jacobians(hands.pool.next());
    benchmark::DoNotOptimize(hands.J_left.data());
    benchmark::DoNotOptimize(hands.J_right.data());
    benchmark::ClobberMemory();
  }
}

#ifdef WBIK_HAVE_KDL
struct KdlHands {
  KdlRobot robot;
  Pool<KDL::JntArray> pool;
  KDL::TreeFkSolverPos_recursive fk;
  KDL::TreeJntToJacSolver jacobian_solver;
  KDL::Frame pose_left, pose_right;
  KDL::Jacobian J_left, J_right;

  explicit KdlHands(const WbikHands& hands)
      : robot(hands.model, kdlTree(modelPath("asimo21.urdf"))),
        pool(robot.toKdl(hands.pool)),
        fk(robot.tree),
        jacobian_solver(robot.tree),
        J_left(robot.tree.getNrOfJoints()),
        J_right(robot.tree.getNrOfJoints()) {}

  void poses(const KDL::JntArray& q) {
    fk.JntToCart(q, pose_left, "l_hand_ref");
    fk.JntToCart(q, pose_right, "r_hand_ref");
  }
  void jacobians(const KDL::JntArray& q) {
    poses(q);
    jacobian_solver.JntToJac(q, J_left, "l_hand_ref");
    jacobian_solver.JntToJac(q, J_right, "r_hand_ref");
  }
};

void forwardKinematicsKdl(benchmark::State& state, KdlHands& hands) {
  for (auto _ : state) {
    hands.poses(hands.pool.next());
    benchmark::DoNotOptimize(hands.pose_left);
    benchmark::DoNotOptimize(hands.pose_right);
    benchmark::ClobberMemory();
  }
}

void handJacobiansKdl(benchmark::State& state, KdlHands& hands) {
  for (auto _ : state) {
    hands.jacobians(hands.pool.next());
    benchmark::DoNotOptimize(hands.J_left.data.data());
    benchmark::DoNotOptimize(hands.J_right.data.data());
    benchmark::ClobberMemory();
  }
}

// Both libraries on every configuration of the pool: the poses, and the Jacobians with KDL's
// columns put in wbik's order (both give the frame origin's velocity and the angular velocity
// in world coordinates, rows 0-2 linear).
void checkAgainstKdl(WbikHands& wbik_hands, KdlHands& kdl_hands) {
  double pose_difference = 0.0, jacobian_difference = 0.0;
  Jacobian6 J_kdl = Jacobian6::Zero(6, wbik_hands.model.nv());
  for (std::size_t i = 0; i < wbik_hands.pool.size(); ++i) {
    wbik_hands.jacobians(wbik_hands.pool[i]);
    kdl_hands.jacobians(kdl_hands.pool[i]);
    const auto& frame_pose = wbik_hands.data.frame_pose;
    const auto pose_error = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
      return std::max((a.linear() - b.linear()).cwiseAbs().maxCoeff(),
                      (a.translation() - b.translation()).cwiseAbs().maxCoeff());
    };
    pose_difference = std::max({pose_difference,
                                pose_error(frame_pose[static_cast<std::size_t>(wbik_hands.left)],
                                           toEigen(kdl_hands.pose_left)),
                                pose_error(frame_pose[static_cast<std::size_t>(wbik_hands.right)],
                                           toEigen(kdl_hands.pose_right))});
    kdl_hands.robot.toWbikColumns(kdl_hands.J_left, J_kdl);
    jacobian_difference =
        std::max(jacobian_difference, (wbik_hands.J_left - J_kdl).cwiseAbs().maxCoeff());
    kdl_hands.robot.toWbikColumns(kdl_hands.J_right, J_kdl);
    jacobian_difference =
        std::max(jacobian_difference, (wbik_hands.J_right - J_kdl).cwiseAbs().maxCoeff());
  }
  reportCheck("hand poses, wbik vs KDL, 1024 configurations", pose_difference, kTolerance);
  reportCheck("hand 6 x nv Jacobians, wbik vs KDL, 1024 configurations", jacobian_difference,
              kTolerance);
}
#endif

}  // namespace

void registerKinematicsBenchmarks() {
  // The fixtures live as long as the program: Google Benchmark runs the cases after main's
  // registration returns.
  static WbikHands wbik_hands;
  benchmark::RegisterBenchmark("BM_ForwardKinematics/wbik", forwardKinematicsWbik,
                               std::ref(wbik_hands));
#ifdef WBIK_HAVE_KDL
  static KdlHands kdl_hands(wbik_hands);
  checkAgainstKdl(wbik_hands, kdl_hands);
  benchmark::RegisterBenchmark("BM_ForwardKinematics/kdl", forwardKinematicsKdl,
                               std::ref(kdl_hands));
#endif
  benchmark::RegisterBenchmark("BM_HandJacobians/wbik", handJacobiansWbik, std::ref(wbik_hands));
#ifdef WBIK_HAVE_KDL
  benchmark::RegisterBenchmark("BM_HandJacobians/kdl", handJacobiansKdl, std::ref(kdl_hands));
#endif
}

}  // namespace wbik_bench
