// Forward kinematics and Jacobians run per control step: after Data and the output matrices
// exist they must not touch the heap. Two counters watch: allocation_counter.hpp (malloc and
// operator new; only operator new under AddressSanitizer) and Eigen's runtime malloc guard, which
// sees Eigen's heap blocks in every build. Eigen reports a forbidden allocation through
// eigen_assert, compiled out in release builds, so this binary routes eigen_assert to a counter;
// that also checks Eigen's size preconditions. Both macros must precede every Eigen include.

#include <atomic>
#include <cstring>

namespace wbik_test {
struct EigenAssertions {
  std::atomic<long> refused_allocations{0};
  std::atomic<long> other_failures{0};
};
inline EigenAssertions& eigenAssertions() {
  static EigenAssertions counts;
  return counts;
}
inline void eigenAssert(bool holds, const char* expression) {
  if (holds) return;
  if (std::strstr(expression, "heap allocation is forbidden"))
    eigenAssertions().refused_allocations.fetch_add(1);
  else
    eigenAssertions().other_failures.fetch_add(1);
}
}  // namespace wbik_test

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) ::wbik_test::eigenAssert(static_cast<bool>(x), #x)

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/test_support.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/urdf.hpp"

namespace {

// Floating, planar, revolute, continuous, prismatic, fixed and mimic joints in one tree.
const char* const kEveryJointTypeUrdf = R"(<?xml version="1.0"?>
<robot name="every_joint_type">
  <link name="world"/>
  <link name="body"/>
  <link name="sled"/>
  <link name="upper"/>
  <link name="lower"/>
  <link name="slider"/>
  <link name="tool"/>
  <link name="follower"/>
  <joint name="free" type="floating">
    <parent link="world"/><child link="body"/>
    <origin xyz="0.1 0 0.5" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="plane" type="planar">
    <parent link="body"/><child link="sled"/>
    <origin xyz="0 0.1 0.2" rpy="0.3 0 0"/>
    <axis xyz="0 1 1"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="sled"/><child link="upper"/>
    <axis xyz="2 0 0"/>
    <limit lower="-1.2" upper="0.8" effort="10" velocity="2"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="upper"/><child link="lower"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="rail" type="prismatic">
    <parent link="lower"/><child link="slider"/>
    <axis xyz="1 1 1"/>
    <limit lower="-0.2" upper="0.3" effort="10" velocity="1"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="slider"/><child link="tool"/>
    <origin xyz="0 0.05 0.05" rpy="0.7 -0.2 0.1"/>
  </joint>
  <joint name="copy" type="revolute">
    <parent link="body"/><child link="follower"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
    <mimic joint="hinge" multiplier="-0.5" offset="0.2"/>
  </joint>
</robot>
)";

// While alive: counts operator new calls, and forbids (and counts) Eigen heap allocations.
class NoHeapScope {
 public:
  NoHeapScope()
      : refused_before_(wbik_test::eigenAssertions().refused_allocations.load()),
        failures_before_(wbik_test::eigenAssertions().other_failures.load()) {
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoHeapScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;

  long operatorNewCalls() const { return operator_new_.count(); }
  long eigenAllocations() const {
    return wbik_test::eigenAssertions().refused_allocations.load() - refused_before_;
  }
  long eigenAssertionFailures() const {
    return wbik_test::eigenAssertions().other_failures.load() - failures_before_;
  }

 private:
  wbik_test::AllocationScope operator_new_;
  long refused_before_, failures_before_;
};

std::vector<Eigen::VectorXd> configurations(const wbik::Model& model, unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < count; ++k)
    qs.push_back(wbik_test::randomConfiguration(model, rng));
  return qs;
}

// Every per-step kinematics call at many configurations and for every frame, into outputs
// allocated beforehand: plain matrices, and rows of a larger stacked matrix.
void expectNoAllocation(const wbik::Model& model, unsigned seed) {
  const int nv = model.nv();
  const std::vector<Eigen::VectorXd> qs = configurations(model, seed, 200);
  wbik::Data data(model);
  Eigen::Matrix3Xd Jp(3, nv), Jr(3, nv);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J6(6, nv);
  Eigen::MatrixXd stacked(9, nv);
  const int nq = model.nq();
  Eigen::VectorXd padded = Eigen::VectorXd::Zero(nq + 4);  // q as a segment of a longer vector
  const Eigen::Vector3d offset(0.05, -0.02, 0.1);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  ASSERT_EQ(wbik_test::missedControlAllocations(), 0)
      << "the counter must count, or a zero proves nothing";

  NoHeapScope scope;
  for (const Eigen::VectorXd& q : qs) {
    wbik::forwardKinematics(model, data, q);
    for (int f = 0; f < model.numFrames(); ++f) {
      wbik::pointJacobian(model, data, f, offset, Jp);
      wbik::rotationJacobian(model, data, f, Jr);
      wbik::frameJacobian(model, data, f, J6);
      wbik::pointJacobian(model, data, f, offset, stacked.middleRows<3>(0));
      wbik::frameJacobian(model, data, f, stacked.middleRows<6>(3));
      wbik::expressInFrame(data.frame_pose[static_cast<std::size_t>(f)].linear(), Jp);
      sum += wbik::framePoint(data, f, offset) + Jp.col(0) + Jr.col(0) + J6.col(0).head<3>();
    }
    padded.segment(2, nq) = q;
    wbik::forwardKinematics(model, data, padded.segment(2, nq));
  }
  const long operator_new_calls = scope.operatorNewCalls();
  const long eigen_allocations = scope.eigenAllocations();
  const long eigen_failures = scope.eigenAssertionFailures();
  EXPECT_EQ(operator_new_calls, 0);
  EXPECT_EQ(eigen_allocations, 0);
  EXPECT_EQ(eigen_failures, 0) << "an Eigen precondition (e.g. a size) was violated";
  EXPECT_TRUE(sum.allFinite());  // keeps the work observable
}

// The counters must count, or a zero below would prove nothing.
std::vector<double>* volatile escaped_vector = nullptr;

TEST(KinematicsAllocation, CountersSeeAllocations) {
  long operator_new_calls = 0, eigen_allocations = 0;
  double total = 0.0;
  {
    NoHeapScope scope;
    escaped_vector = new std::vector<double>(100, 1.0);
    total += escaped_vector->back();
    delete escaped_vector;
    operator_new_calls = scope.operatorNewCalls();
    Eigen::VectorXd v = Eigen::VectorXd::Ones(100);  // forbidden here: counted, then allowed
    total += v.sum();
    eigen_allocations = scope.eigenAllocations();
  }
  EXPECT_GE(operator_new_calls, 2);
  EXPECT_EQ(eigen_allocations, 1);
  EXPECT_EQ(total, 101.0);
}

TEST(KinematicsAllocation, AsimoModel) {
  expectNoAllocation(wbik_test::asimo(), 1);
}

TEST(KinematicsAllocation, AsimoModelOnAFloatingRoot) {
  wbik::UrdfOptions options;
  options.root_joint = wbik::RootJoint::Floating;
  expectNoAllocation(wbik::loadUrdfFile(wbik_test::modelPath("asimo21.urdf"), options), 2);
}

TEST(KinematicsAllocation, EveryJointType) {
  expectNoAllocation(wbik::loadUrdfString(kEveryJointTypeUrdf), 3);
}

}  // namespace
