#pragma once
// The collision model of wbik_test::makeArm: a capsule per link, a box and a cylinder on the tip,
// a ball and a table as obstacles.

#include <cmath>
#include <string>

#include "wbik/collision/collision_model.hpp"
#include "wbik/model.hpp"

namespace wbik_test {

// Capsules along each 0.25 m link of the arm (a capsule's axis is its z: turned onto x), a box on
// the tip, and two obstacles.
inline wbik::collision::CollisionModel armCollision(const wbik::Model& model, int links) {
  wbik::collision::CollisionModel c(model);
  Eigen::Isometry3d along_x = Eigen::Isometry3d::Identity();
  along_x.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  along_x.translation() << 0.125, 0.0, 0.0;
  for (int i = 0; i < links; ++i)
    c.addShape("capsule" + std::to_string(i), "link" + std::to_string(i),
               wbik::collision::Shape::capsule(0.04, 0.2), along_x);
  c.addShape("tip_box", "tip", wbik::collision::Shape::box({0.06, 0.05, 0.04}));
  c.addShape("tip_cylinder", "tip", wbik::collision::Shape::cylinder(0.02, 0.08),
             Eigen::Isometry3d(Eigen::Translation3d(0.05, 0, 0)));
  c.addObstacle("ball", wbik::collision::Shape::sphere(0.1),
                Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.3, 0.1)));
  c.addObstacle("table", wbik::collision::Shape::box({1.0, 1.0, 0.05}),
                Eigen::Isometry3d(Eigen::Translation3d(0.4, 0.0, -0.3)));
  return c;
}

}  // namespace wbik_test
