// Signed distances of every pair of shape types: closed-form cases, an independent reference
// (the support-function optimisation in support/collision_reference.hpp) on random poses, apart
// and overlapping, degenerate inputs, and no allocation.
#include <gtest/gtest.h>

#include <random>

#include "support/allocation_counter.hpp"
#include "support/collision_reference.hpp"
#include "wbik/collision/pair_distance.hpp"

namespace {

// The reference is slow under the sanitizers (a debug build): fewer random poses there.
#if defined(__SANITIZE_ADDRESS__)
constexpr int kPosesPerPairType = 6, kZeroSizePoses = 2;
#else
constexpr int kPosesPerPairType = 30, kZeroSizePoses = 4;
#endif

using wbik::collision::distance;
using wbik::collision::DistanceResult;
using wbik::collision::segmentClosestPoints;
using wbik::collision::Shape;
using wbik::collision::ShapeType;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() << x, y, z;
  return p;
}

void expectConsistent(const DistanceResult& r) {
  ASSERT_TRUE(std::isfinite(r.distance));
  ASSERT_TRUE(r.point_a.allFinite() && r.point_b.allFinite() && r.normal.allFinite());
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(r.normal.dot(r.point_b - r.point_a), r.distance, 1e-9 + r.error_bound);
}

TEST(SegmentClosestPoints, MatchesAGridSearch) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p1(u(rng), u(rng), u(rng)), q1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d p2(u(rng), u(rng), u(rng)), q2(u(rng), u(rng), u(rng));
    const auto c = segmentClosestPoints(p1, q1, p2, q2);
    const double d = (c.on_first - c.on_second).norm();
    double best = 1e9;
    for (int i = 0; i <= 100; ++i)
      for (int j = 0; j <= 100; ++j)
        best = std::min(best, (p1 + i / 100.0 * (q1 - p1) - p2 - j / 100.0 * (q2 - p2)).norm());
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GE(d, best - 0.04);  // the grid is 1/100 of the segments' lengths coarse
  }
}

TEST(SegmentClosestPoints, DegenerateSegmentsGiveFiniteExactAnswers) {
  const Eigen::Vector3d o = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::UnitX();
  // Parallel, overlapping in x: distance 1 along y, whichever pair is chosen.
  auto c = segmentClosestPoints(o, x, Eigen::Vector3d(0.5, 1, 0), Eigen::Vector3d(1.5, 1, 0));
  EXPECT_NEAR((c.on_first - c.on_second).norm(), 1.0, 1e-15);
  // Parallel and disjoint in x.
  c = segmentClosestPoints(o, x, Eigen::Vector3d(2, 1, 0), Eigen::Vector3d(3, 1, 0));
  EXPECT_NEAR((c.on_first - c.on_second).norm(), std::sqrt(2.0), 1e-15);
  // Antiparallel.
  c = segmentClosestPoints(o, x, Eigen::Vector3d(3, 1, 0), Eigen::Vector3d(2, 1, 0));
  EXPECT_NEAR((c.on_first - c.on_second).norm(), std::sqrt(2.0), 1e-15);
  // Points.
  c = segmentClosestPoints(o, o, x, x);
  EXPECT_NEAR((c.on_first - c.on_second).norm(), 1.0, 0.0);
  c = segmentClosestPoints(o, o, Eigen::Vector3d(-1, 1, 0), Eigen::Vector3d(1, 1, 0));
  EXPECT_NEAR((c.on_first - c.on_second).norm(), 1.0, 1e-15);
  c = segmentClosestPoints(Eigen::Vector3d(-1, 1, 0), Eigen::Vector3d(1, 1, 0), o, o);
  EXPECT_NEAR((c.on_first - c.on_second).norm(), 1.0, 1e-15);
  // Crossing.
  c = segmentClosestPoints(-x, x, -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY());
  EXPECT_NEAR((c.on_first - c.on_second).norm(), 0.0, 1e-15);
}

TEST(PairDistance, ClosedFormCases) {
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // Spheres apart, touching, overlapping, concentric.
  EXPECT_NEAR(distance(Shape::sphere(0.5), I, Shape::sphere(0.25), at(1, 0, 0)).distance, 0.25,
              1e-15);
  EXPECT_NEAR(distance(Shape::sphere(0.5), I, Shape::sphere(0.5), at(1, 0, 0)).distance, 0.0,
              1e-15);
  EXPECT_NEAR(distance(Shape::sphere(0.5), I, Shape::sphere(0.5), at(0.6, 0, 0)).distance, -0.4,
              1e-15);
  auto r = distance(Shape::sphere(0.5), I, Shape::sphere(0.2), I);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.7, 1e-15);
  // Crossing capsules: the way out is across both axes, r1 + r2.
  Eigen::Isometry3d crossed = Eigen::Isometry3d::Identity();
  crossed.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  r = distance(Shape::capsule(0.1, 1.0), I, Shape::capsule(0.2, 1.0), crossed);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.3, 1e-15);
  EXPECT_NEAR(std::abs(r.normal.x()), 1.0, 1e-15);
  // Parallel capsules side by side.
  r = distance(Shape::capsule(0.1, 1.0), I, Shape::capsule(0.1, 2.0), at(0.5, 0, 0.3));
  EXPECT_NEAR(r.distance, 0.3, 1e-15);
  // Identical boxes: the way out is across the thinnest side.
  r = distance(Shape::box({0.4, 1.0, 2.0}), I, Shape::box({0.4, 1.0, 2.0}), I);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.4, 1e-9);
  // Identical cylinders: across the diameter (0.6) rather than along the length (1.0).
  r = distance(Shape::cylinder(0.3, 1.0), I, Shape::cylinder(0.3, 1.0), I);
  expectConsistent(r);
  EXPECT_NEAR(r.distance, -0.6, 1e-6);
  // Coaxial: the deepest direction is a whole circle and EPA stops at its capacity, saying so.
  EXPECT_GT(r.error_bound, 1e-9);
  EXPECT_LT(r.error_bound, 1e-3);
  // Box face to face, touching, and a sphere on a box corner.
  EXPECT_NEAR(distance(Shape::box({1, 1, 1}), I, Shape::box({1, 1, 1}), at(1, 0.3, 0)).distance,
              0.0, 1e-9);
  EXPECT_NEAR(distance(Shape::box({1, 1, 1}), I, Shape::sphere(0.1), at(1, 1, 1)).distance,
              std::sqrt(0.75) - 0.1, 1e-9);
  // Cylinder rim to a sphere beyond it in the radial-axial diagonal.
  EXPECT_NEAR(distance(Shape::cylinder(0.3, 1.0), I, Shape::sphere(0.1), at(0.6, 0, 0.9)).distance,
              0.5 - 0.1, 1e-9);
}

TEST(PairDistance, ZeroSizeShapesAreFinite) {
  const std::vector<Shape> shapes = {Shape::sphere(0.0),        Shape::capsule(0.0, 0.0),
                                     Shape::capsule(0.0, 1.0),  Shape::box({0, 0, 0}),
                                     Shape::box({1, 0, 0}),     Shape::box({1, 1, 0}),
                                     Shape::cylinder(0.0, 1.0), Shape::cylinder(0.5, 0.0),
                                     Shape::cylinder(0.0, 0.0), Shape::sphere(0.3)};
  std::mt19937 rng(11);
  for (const Shape& a : shapes)
    for (const Shape& b : shapes)
      for (int k = 0; k < kZeroSizePoses; ++k) {
        const Eigen::Isometry3d pa =
            k == 0 ? Eigen::Isometry3d::Identity() : wbik_test::randomPose(rng, 0.3);
        const Eigen::Isometry3d pb =
            k == 0 ? Eigen::Isometry3d::Identity() : wbik_test::randomPose(rng, 0.3);
        const DistanceResult r = distance(a, pa, b, pb);
        expectConsistent(r);
        EXPECT_NEAR(r.distance, wbik_test::referenceSignedDistance(a, pa, b, pb), 1e-5)
            << shapeTypeName(a.type()) << "/" << shapeTypeName(b.type()) << " pose " << k;
      }
}

// Every pair type on random poses (about half of them overlapping): the distance agrees with the
// independent reference, and the reported normal realises it (h_A(n) + h_B(-n) = -distance).
TEST(PairDistance, MatchesTheSupportFunctionReferenceOnRandomPoses) {
  std::mt19937 rng(7);
  double worst = 0.0, worst_bound = 0.0;
  int overlapping = 0, total = 0;
  for (ShapeType ta : wbik_test::allShapeTypes())
    for (ShapeType tb : wbik_test::allShapeTypes())
      for (int k = 0; k < kPosesPerPairType; ++k) {
        const Shape a = wbik_test::randomShape(ta, rng), b = wbik_test::randomShape(tb, rng);
        const Eigen::Isometry3d pa = wbik_test::randomPose(rng, 0.4),
                                pb = wbik_test::randomPose(rng, 0.4);
        const DistanceResult r = distance(a, pa, b, pb);
        expectConsistent(r);
        const double reference = wbik_test::referenceSignedDistance(a, pa, b, pb);
        const double along_normal = -wbik_test::supportSum(a, pa, b, pb, r.normal);
        // The normal's support sum is exact and >= the minimum: the result must not beat it by
        // more than its stated bound, nor be beaten by the reference.
        EXPECT_NEAR(r.distance, along_normal, r.error_bound + 1e-9);
        EXPECT_NEAR(r.distance, reference, 1e-8)
            << shapeTypeName(ta) << "/" << shapeTypeName(tb) << " pose " << k;
        EXPECT_LE(r.error_bound, 1e-9);
        worst = std::max(worst, std::abs(r.distance - reference));
        worst_bound = std::max(worst_bound, r.error_bound);
        overlapping += r.distance < 0.0;
        ++total;
      }
  EXPECT_GT(overlapping, total / 4);
  EXPECT_LT(overlapping, 3 * total / 4);
  std::printf(
      "worst |distance - reference| %.3g m, worst error bound %.3g m, %d of %d overlapping\n",
      worst, worst_bound, overlapping, total);
}

TEST(PairDistance, DoesNotAllocate) {
  std::mt19937 rng(5);
  std::vector<Shape> shapes;
  std::vector<Eigen::Isometry3d> poses;
  for (int k = 0; k < 8; ++k)
    for (ShapeType t : wbik_test::allShapeTypes()) {
      shapes.push_back(wbik_test::randomShape(t, rng));
      poses.push_back(wbik_test::randomPose(rng, 0.4));
    }
  double sum = 0.0;
  wbik_test::AllocationScope scope;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j)
      sum += distance(shapes[i], poses[i], shapes[j], poses[j]).distance;
  EXPECT_EQ(scope.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(Shape, RejectsBadSizes) {
  EXPECT_THROW(Shape::sphere(-1.0), std::invalid_argument);
  EXPECT_THROW(Shape::capsule(0.1, std::nan("")), std::invalid_argument);
  EXPECT_THROW(Shape::box({1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(Shape::cylinder(INFINITY, 1.0), std::invalid_argument);
}

}  // namespace
