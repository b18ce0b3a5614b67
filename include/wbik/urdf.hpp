#pragma once
// Loading a Model from URDF (urdfdom). Meshes, transmissions and simulator extension tags are
// ignored; mimic joints are honoured. Every failure is a ModelError naming the file and element.

#include <string>

#include "wbik/model.hpp"
#include "wbik/model_spec.hpp"

namespace wbik {

/// An extra joint placed between a new root link "world" and the URDF's root link, e.g. to give a
/// fixed-base humanoid file a floating base.
enum class RootJoint { None, Floating, Planar };

struct UrdfOptions {
  RootJoint root_joint = RootJoint::None;
  std::string root_joint_name = "root_joint";
  /// Planar root joint: the plane's normal in the URDF root link's frame.
  Eigen::Vector3d planar_normal = Eigen::Vector3d::UnitZ();
};

/// The URDF as a ModelSpec, for adding frames or zero points before building.
ModelSpec parseUrdfFile(const std::string& path, const UrdfOptions& options = {});
ModelSpec parseUrdfString(const std::string& xml, const UrdfOptions& options = {});

Model loadUrdfFile(const std::string& path, const UrdfOptions& options = {});
Model loadUrdfString(const std::string& xml, const UrdfOptions& options = {});

}  // namespace wbik
