#include "wbik/urdf.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <fstream>
#include <mutex>
#include <sstream>

#include "wbik/errors.hpp"
#include "wbik/model_builder.hpp"

namespace wbik {
namespace {

// Collects urdfdom's console messages so that they become part of the ModelError's text instead
// of going to stderr. console_bridge has one global handler, hence the mutex.
class MessageCollector : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

std::mutex& parserMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  const double n = q.norm();
  // A non-finite or zero quaternion gives a non-finite origin, which ModelBuilder reports.
  if (std::isfinite(n) && n > 0.0) {
    T.linear() = Eigen::Quaterniond(q.coeffs() / n).toRotationMatrix();
  } else {
    T.linear().setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

ModelSpec toSpec(const urdf::ModelInterface& urdf_model, const std::string& source,
                 const UrdfOptions& options) {
  ModelSpec spec;
  spec.name = urdf_model.getName();
  spec.source = source;
  for (const auto& [name, link] : urdf_model.links_) {
    LinkSpec l;
    l.name = name;
    if (link->inertial) {
      const urdf::Inertial& in = *link->inertial;
      const Eigen::Isometry3d T = toIsometry(in.origin);
      l.mass = in.mass;
      l.center_of_mass = T.translation();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      l.inertia = T.linear() * I * T.linear().transpose();
    }
    spec.links.push_back(l);
  }
  for (const auto& [name, joint] : urdf_model.joints_) {
    JointSpec j;
    j.name = name;
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::Fixed;
        break;
      case urdf::Joint::FLOATING:
        j.type = JointType::Floating;
        break;
      case urdf::Joint::PLANAR:
        j.type = JointType::Planar;
        break;
      default:
        throw ModelError(source + ": joint '" + name + "' has an unknown type");
    }
    j.parent = joint->parent_link_name;
    j.child = joint->child_link_name;
    j.origin = toIsometry(joint->parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    if (joint->limits) {
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        j.lower = joint->limits->lower;
        j.upper = joint->limits->upper;
      }
      j.velocity = joint->limits->velocity;
    }
    if (joint->mimic)
      j.mimic = MimicSpec{joint->mimic->joint_name, joint->mimic->multiplier, joint->mimic->offset};
    spec.joints.push_back(j);
  }
  if (options.root_joint != RootJoint::None) {
    std::string world = "world";
    while (urdf_model.links_.count(world))
      world += "_root";
    spec.links.insert(spec.links.begin(), LinkSpec{world});
    JointSpec j;
    j.name = options.root_joint_name;
    j.type = options.root_joint == RootJoint::Floating ? JointType::Floating : JointType::Planar;
    j.parent = world;
    j.child = urdf_model.getRoot() ? urdf_model.getRoot()->name : std::string();
    j.axis = options.planar_normal;
    spec.joints.push_back(j);
  }
  return spec;
}

ModelSpec parse(const std::string& xml, const std::string& source, const UrdfOptions& options) {
  std::lock_guard<std::mutex> lock(parserMutex());
  MessageCollector collector;
  console_bridge::useOutputHandler(&collector);
  urdf::ModelInterfaceSharedPtr parsed;
  try {
    parsed = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw ModelError(source + ": " + e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!parsed)
    throw ModelError(
        source + ": not a valid URDF" +
        (collector.messages.empty() ? std::string() : " (" + collector.messages + ")"));
  return toSpec(*parsed, source, options);
}

}  // namespace

ModelSpec parseUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::ifstream file(path);
  if (!file) throw ModelError("cannot open URDF file '" + path + "'");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return parse(buffer.str(), path, options);
}

ModelSpec parseUrdfString(const std::string& xml, const UrdfOptions& options) {
  return parse(xml, "<urdf string>", options);
}

Model loadUrdfFile(const std::string& path, const UrdfOptions& options) {
  return ModelBuilder(parseUrdfFile(path, options)).build();
}

Model loadUrdfString(const std::string& xml, const UrdfOptions& options) {
  return ModelBuilder(parseUrdfString(xml, options)).build();
}

}  // namespace wbik
