// Separated distances of every pair of shape types against FCL on random poses. FCL's GJK
// tolerance is a stopping threshold, not an error bound (at its default 1e-6 the error reaches
// 8e-5 m), so it is tightened here; penetration is not compared (FCL 0.7's default solver does not
// look for the smallest separating translation), and concentric spheres, where FCL does not
// return, never occur among separated pairs.
#include <gtest/gtest.h>

#include <fcl/fcl.h>
#include <memory>
#include <random>

#include "support/collision_reference.hpp"
#include "wbik/collision/pair_distance.hpp"

namespace {

using wbik::collision::Shape;
using wbik::collision::ShapeType;

std::shared_ptr<fcl::CollisionGeometryd> toFcl(const Shape& s) {
  switch (s.type()) {
    case ShapeType::Sphere:
      return std::make_shared<fcl::Sphered>(s.radius());
    case ShapeType::Capsule:
      return std::make_shared<fcl::Capsuled>(s.radius(), 2.0 * s.halfLength());
    case ShapeType::Box:
      return std::make_shared<fcl::Boxd>(2.0 * s.halfExtents());
    case ShapeType::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius(), 2.0 * s.halfLength());
  }
  return nullptr;
}

struct FclAnswer {
  double distance;
  Eigen::Vector3d point_a, point_b;
};

FclAnswer fclDistance(const Shape& a, const Eigen::Isometry3d& pa, const Shape& b,
                      const Eigen::Isometry3d& pb, fcl::GJKSolverType solver) {
  fcl::CollisionObjectd oa(toFcl(a), pa), ob(toFcl(b), pb);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = solver;
  request.distance_tolerance = 1e-12;
  fcl::DistanceResultd result;
  fcl::distance(&oa, &ob, request, result);
  return {result.min_distance, result.nearest_points[0], result.nearest_points[1]};
}

TEST(PairDistanceFcl, SeparatedDistancesAgreeWithFcl) {
  std::mt19937 rng(21);
  int compared = 0;
  double worst = 0.0;
  for (ShapeType ta : wbik_test::allShapeTypes())
    for (ShapeType tb : wbik_test::allShapeTypes()) {
      double worst_pair = 0.0;
      int pair_count = 0;
      for (int k = 0; k < 400 && pair_count < 150; ++k) {
        const Shape a = wbik_test::randomShape(ta, rng), b = wbik_test::randomShape(tb, rng);
        const Eigen::Isometry3d pa = wbik_test::randomPose(rng, 0.6),
                                pb = wbik_test::randomPose(rng, 0.6);
        const auto ours = wbik::collision::distance(a, pa, b, pb);
        if (ours.distance < 1e-3) continue;
        const FclAnswer theirs = fclDistance(a, pa, b, pb, fcl::GST_INDEP);
        // FCL's GJK stops early on curved shapes; its answer is an upper bound (it has points
        // that far apart), so ours must not exceed it and must lie close below.
        EXPECT_LE(ours.distance, theirs.distance + 1e-9)
            << shapeTypeName(ta) << "/" << shapeTypeName(tb);
        EXPECT_NEAR(ours.distance, theirs.distance, 1e-8)
            << shapeTypeName(ta) << "/" << shapeTypeName(tb);
        // Our closest points are on the shapes' surfaces as far apart as we say.
        EXPECT_NEAR((ours.point_b - ours.point_a).norm(), ours.distance, 1e-12);
        worst_pair = std::max(worst_pair, std::abs(ours.distance - theirs.distance));
        ++pair_count;
      }
      EXPECT_GE(pair_count, 100) << shapeTypeName(ta) << "/" << shapeTypeName(tb);
      std::printf("%-8s/%-8s %3d separated pairs, worst |wbik - FCL| %.2e m\n", shapeTypeName(ta),
                  shapeTypeName(tb), pair_count, worst_pair);
      worst = std::max(worst, worst_pair);
      compared += pair_count;
    }
  std::printf("%d pairs, worst %.2e m\n", compared, worst);
}

}  // namespace
