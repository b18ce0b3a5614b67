// The exact motions of unit axes that the cone interval is built from: great-circle steps against
// the rotation they stand for, the renormalization, the angle and the minimal rotation.

#include "wbik/intervals/unit_sphere.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace {

using Eigen::Vector3d;
namespace unit_sphere = wbik::unit_sphere;

Vector3d randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(UnitSphere, GreatCircleStepIsTheRotationAboutTheAxisNormalToTheStep) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> log_length(-12.0, std::log10(3.0));
  for (int trial = 0; trial < 20000; ++trial) {
    const Vector3d a = randomUnit(rng);
    Vector3d tangent = randomUnit(rng);
    tangent = (tangent - tangent.dot(a) * a).normalized();
    // Lengths from 1e-12 to 3 rad: both sides of pi/4, where the square-root-free series ends.
    const double length = trial == 0 ? 0.25 * unit_sphere::kPi : std::pow(10.0, log_length(rng));
    const Vector3d step = length * tangent;
    const Vector3d moved = unit_sphere::greatCircleStep(a, step);
    const Vector3d expected = Eigen::AngleAxisd(length, a.cross(tangent)) * a;
    ASSERT_LT((moved - expected).norm(), 3e-15) << "length " << length;  // a few ulp
    ASSERT_NEAR(moved.norm(), 1.0, 4e-16) << "length " << length;
  }
  const Vector3d a = Vector3d::UnitZ();
  EXPECT_EQ(unit_sphere::greatCircleStep(a, Vector3d::Zero()), a);
}

TEST(UnitSphere, RenormalizedTakesAnAlmostUnitVectorToUnitLength) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> off(-1e-8, 1e-8);
  for (int trial = 0; trial < 10000; ++trial) {
    const Vector3d u = randomUnit(rng);
    const double e = trial % 2 == 0 ? off(rng) : 4e-16 * off(rng) * 1e8;
    const Vector3d v = (1.0 + e) * u;
    const Vector3d r = unit_sphere::renormalized(v);
    // One Newton step: what is left of e is of the order of e^2, plus rounding.
    EXPECT_LE(std::abs(r.norm() - 1.0), 1.5 * e * e + 4e-16);
    EXPECT_LT((r - u).norm(), 1.5 * e * e + 4e-16);
  }
}

TEST(UnitSphere, AngleBetweenAndRotateMinimally) {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vector3d from = randomUnit(rng), to = randomUnit(rng), v = randomUnit(rng);
    const double angle = unit_sphere::angleBetween(from, to);
    EXPECT_NEAR(angle, std::acos(std::clamp(from.dot(to), -1.0, 1.0)), 1e-7);
    EXPECT_LT((unit_sphere::rotateMinimally(from, to, from) - to).norm(), 1e-14);
    // A rotation: lengths and angles to the axis of rotation are kept.
    const Vector3d turned = unit_sphere::rotateMinimally(from, to, v);
    EXPECT_NEAR(turned.norm(), 1.0, 1e-15);
    const Vector3d axis = from.cross(to).normalized();
    EXPECT_NEAR(turned.dot(axis), v.dot(axis), 1e-14);
  }
}

}  // namespace
