// BM_Distance/<pair>: one signed distance with closest points, per pair type, over 256 random
// poses of random shapes (about half overlapping); BM_Distance/<pair>/separated on separated poses
// only, with FCL's distance on the same poses beside it when FCL is found
// (BM_Distance/<pair>/separated_fcl; FCL's GJK tolerance tightened to 1e-10 as in the tests).
// BM_SelfCollision/h1: the closest pair of unitree_h1's 219 checked pairs with the broad phase, on
// random configurations, per configuration.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "wbik/collision/collision_loading.hpp"
#include "wbik/collision/pair_distance.hpp"
#include "wbik/collision/pair_search.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/urdf.hpp"
#ifdef WBIK_HAVE_FCL
#include <fcl/fcl.h>
#endif

namespace wbik_bench {
namespace {

using wbik::collision::Shape;
using wbik::collision::ShapeType;

Shape randomShape(ShapeType type, std::mt19937& rng) {
  std::uniform_real_distribution<double> s(0.05, 0.5);
  switch (type) {
    case ShapeType::Sphere:
      return Shape::sphere(s(rng));
    case ShapeType::Capsule:
      return Shape::capsule(s(rng), 2.0 * s(rng));
    case ShapeType::Box:
      return Shape::box(Eigen::Vector3d(2 * s(rng), 2 * s(rng), 2 * s(rng)));
    case ShapeType::Cylinder:
      return Shape::cylinder(s(rng), 2.0 * s(rng));
  }
  return Shape::sphere(0.1);
}

Eigen::Isometry3d randomPose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-extent, extent);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  pose.translation() << u(rng), u(rng), u(rng);
  return pose;
}

struct PairCases {
  std::vector<Shape> a, b;
  std::vector<Eigen::Isometry3d> pose_a, pose_b;
};

PairCases makeCases(ShapeType ta, ShapeType tb, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  PairCases c;
  for (int k = 0; k < 256; ++k) {
    c.a.push_back(randomShape(ta, rng));
    c.b.push_back(randomShape(tb, rng));
    c.pose_a.push_back(randomPose(rng, extent));
    c.pose_b.push_back(randomPose(rng, extent));
  }
  return c;
}

void distanceWbik(benchmark::State& state, const PairCases& c) {
  std::size_t k = 0;
  for (auto _ : state) {
    const auto r = wbik::collision::distance(c.a[k], c.pose_a[k], c.b[k], c.pose_b[k]);
    benchmark::DoNotOptimize(r.distance);
    k = (k + 1) % c.a.size();
  }
}

#ifdef WBIK_HAVE_FCL
std::shared_ptr<fcl::CollisionGeometryd> toFcl(const Shape& s) {
  switch (s.type()) {
    case ShapeType::Sphere:
      return std::make_shared<fcl::Sphered>(s.radius());
    case ShapeType::Capsule:
      return std::make_shared<fcl::Capsuled>(s.radius(), 2 * s.halfLength());
    case ShapeType::Box:
      return std::make_shared<fcl::Boxd>(2.0 * s.halfExtents());
    case ShapeType::Cylinder:
      return std::make_shared<fcl::Cylinderd>(s.radius(), 2 * s.halfLength());
  }
  return nullptr;
}

struct FclCases {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> a, b;
};

void distanceFcl(benchmark::State& state, const FclCases& c) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-10;
  std::size_t k = 0;
  for (auto _ : state) {
    fcl::DistanceResultd result;
    fcl::distance(c.a[k].get(), c.b[k].get(), request, result);
    benchmark::DoNotOptimize(result.min_distance);
    k = (k + 1) % c.a.size();
  }
}
#endif

struct SelfCollision {
  wbik::Model model;
  wbik::collision::CollisionModel collision;
  std::vector<Eigen::VectorXd> configurations;
  std::vector<wbik::Data> data;
};

void selfCollision(benchmark::State& state, SelfCollision& s) {
  std::size_t k = 0;
  long checked = 0;
  for (auto _ : state) {
    const auto closest = wbik::collision::closestPair(s.collision, s.data[k].frame_pose);
    benchmark::DoNotOptimize(closest.result.distance);
    checked += closest.checked;
    k = (k + 1) % s.data.size();
  }
  state.counters["pairs"] = static_cast<double>(s.collision.pairs().size());
  state.counters["narrow_phase"] =
      benchmark::Counter(static_cast<double>(checked), benchmark::Counter::kAvgIterations);
}

}  // namespace

void registerCollisionBenchmarks() {
  static std::vector<std::unique_ptr<PairCases>> cases;
  const std::vector<ShapeType> types = {ShapeType::Sphere, ShapeType::Capsule, ShapeType::Box,
                                        ShapeType::Cylinder};
  for (std::size_t i = 0; i < types.size(); ++i)
    for (std::size_t j = i; j < types.size(); ++j) {
      const std::string name =
          std::string("BM_Distance/") + shapeTypeName(types[i]) + "_" + shapeTypeName(types[j]);
      cases.push_back(
          std::make_unique<PairCases>(makeCases(types[i], types[j], 0.4, 17 + 4 * i + j)));
      benchmark::RegisterBenchmark(name.c_str(), distanceWbik, std::ref(*cases.back()));
      // The same pair type on separated poses only, for wbik and FCL side by side (FCL's
      // penetration is not a reference, and it hangs on concentric spheres).
      static std::vector<std::unique_ptr<PairCases>> separated;
      const PairCases spread = makeCases(types[i], types[j], 1.0, 99 + 4 * i + j);
      auto apart = std::make_unique<PairCases>();
      for (std::size_t k = 0; k < spread.a.size(); ++k)
        if (wbik::collision::distance(spread.a[k], spread.pose_a[k], spread.b[k], spread.pose_b[k])
                .distance > 1e-3) {
          apart->a.push_back(spread.a[k]);
          apart->b.push_back(spread.b[k]);
          apart->pose_a.push_back(spread.pose_a[k]);
          apart->pose_b.push_back(spread.pose_b[k]);
        }
      separated.push_back(std::move(apart));
      benchmark::RegisterBenchmark((name + "/separated").c_str(), distanceWbik,
                                   std::ref(*separated.back()));
#ifdef WBIK_HAVE_FCL
      static std::vector<std::unique_ptr<FclCases>> fcl_cases;
      auto f = std::make_unique<FclCases>();
      const PairCases& c = *separated.back();
      for (std::size_t k = 0; k < c.a.size(); ++k) {
        f->a.push_back(std::make_unique<fcl::CollisionObjectd>(toFcl(c.a[k]), c.pose_a[k]));
        f->b.push_back(std::make_unique<fcl::CollisionObjectd>(toFcl(c.b[k]), c.pose_b[k]));
      }
      fcl_cases.push_back(std::move(f));
      benchmark::RegisterBenchmark((name + "/separated_fcl").c_str(), distanceFcl,
                                   std::ref(*fcl_cases.back()));
#endif
    }
  const std::string h1 = std::string(WBIK_SHARED_URDF_DIR) + "/unitree_h1.urdf";
  if (!std::filesystem::exists(h1)) {
    std::fprintf(stderr, "wbik_bench: %s not found, BM_SelfCollision/h1 skipped\n", h1.c_str());
    return;
  }
  static std::unique_ptr<SelfCollision> s;
  wbik::Model model = wbik::loadUrdfFile(h1);
  wbik::collision::CollisionModel collision = wbik::collision::loadUrdfCollisionFile(model, h1);
  s = std::make_unique<SelfCollision>(
      SelfCollision{std::move(model), std::move(collision), {}, {}});
  std::mt19937 rng(5);
  for (int k = 0; k < 64; ++k) {
    s->configurations.push_back(wbik::randomConfiguration(s->model, rng));
    s->data.emplace_back(s->model);
    wbik::forwardKinematics(s->model, s->data.back(), s->configurations.back());
  }
  benchmark::RegisterBenchmark("BM_SelfCollision/h1", selfCollision, std::ref(*s));
}

}  // namespace wbik_bench
