#pragma once
// A small serial arm built in code, for tests that should not depend on a URDF file.

#include <string>

#include "wbik/model_builder.hpp"

namespace wbik_test {

/// n revolute joints j0..j{n-1} with axes cycling z, y, x, links of 0.25 m along x, limits
/// [-2, 2.5] rad, velocity limit 3 rad/s; a frame "tip" 0.1 m beyond the last link.
inline wbik::Model makeArm(int n) {
  wbik::ModelBuilder b;
  b.addLink({"base"});
  for (int i = 0; i < n; ++i) {
    const std::string link = "link" + std::to_string(i);
    b.addLink({link, 1.0, Eigen::Vector3d(0.1, 0, 0), Eigen::Matrix3d::Identity() * 0.01});
    wbik::JointSpec j;
    j.name = "j" + std::to_string(i);
    j.type = wbik::JointType::Revolute;
    j.parent = i == 0 ? "base" : "link" + std::to_string(i - 1);
    j.child = link;
    j.origin.translation() = Eigen::Vector3d(i == 0 ? 0.0 : 0.25, 0, 0);
    j.axis = Eigen::Vector3d::Unit(i % 3 == 0 ? 2 : i % 3 == 1 ? 1 : 0);
    j.lower = -2.0;
    j.upper = 2.5;
    j.velocity = 3.0;
    b.addJoint(j);
  }
  b.addFrame("tip", "link" + std::to_string(n - 1),
             Eigen::Isometry3d(Eigen::Translation3d(0.35, 0, 0)));
  return b.build();
}

/// A 4-DoF arm: yaw (z), shoulder pitch (y), forearm roll (x, along the forearm) and wrist pitch
/// (y), limits +-3 rad, with a frame `frame` on the hand 0.05 m out and 0.05 m up. At q = 0 every
/// frame has the world orientation, so the frame's z axis points exactly up.
inline wbik::Model wristArm(const std::string& frame) {
  wbik::ModelBuilder b;
  b.addLink({"base"});
  const char* links[] = {"turret", "upper_arm", "forearm", "hand"};
  const char* joints[] = {"yaw", "pitch", "roll", "wrist"};
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY(),
                                  Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  const Eigen::Vector3d offsets[] = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.3),
                                     Eigen::Vector3d(0.25, 0, 0), Eigen::Vector3d(0.2, 0, 0)};
  for (int i = 0; i < 4; ++i) {
    b.addLink({links[i], 1.0, Eigen::Vector3d(0.05, 0, 0), Eigen::Matrix3d::Identity() * 0.01});
    wbik::JointSpec j;
    j.name = joints[i];
    j.type = wbik::JointType::Revolute;
    j.parent = i == 0 ? "base" : links[i - 1];
    j.child = links[i];
    j.origin = Eigen::Isometry3d(Eigen::Translation3d(offsets[i]));
    j.axis = axes[i];
    j.lower = -3.0;
    j.upper = 3.0;
    j.velocity = 4.0;
    b.addJoint(j);
  }
  b.addFrame(frame, "hand", Eigen::Isometry3d(Eigen::Translation3d(0.05, 0, 0.05)));
  return b.build();
}

}  // namespace wbik_test
