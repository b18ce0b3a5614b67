#pragma once
// A robot description in URDF terms (links, joints, extra frames): what ModelBuilder turns into a
// Model. The URDF loader fills one of these; tests and users may fill one by hand.

#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace wbik {

enum class JointType { Revolute, Continuous, Prismatic, Fixed, Floating, Planar };

struct LinkSpec {
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();         // about the com, link axes
};

struct MimicSpec {
  std::string joint;  // the master joint
  double multiplier = 1.0;
  double offset = 0.0;
};

struct JointSpec {
  std::string name;
  JointType type = JointType::Revolute;
  std::string parent;                                        // parent link
  std::string child;                                         // child link
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child joint frame in the parent link
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // revolute/prismatic axis; planar: plane normal
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  std::optional<MimicSpec> mimic;
};

struct FrameSpec {
  std::string name;
  std::string parent;  // any existing frame (a link or another frame)
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
};

struct ModelSpec {
  std::string name;
  std::string source;  // where it came from, for error messages (a file path, "<string>", ...)
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;
  std::vector<FrameSpec> frames;
  std::vector<std::pair<std::string, double>> zero_points;  // coordinate name -> q0 overrides
};

}  // namespace wbik
