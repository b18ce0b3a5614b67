// wbik-info: what a URDF becomes in wbik. Prints the kinematic tree, the joints with their limits
// and the coordinates they drive, the mimic couplings, every frame with its mass and its world
// position at the zero points, the total mass and the collision geometry the URDF declares; with
// --json the same as one JSON document (for scripts and tests).
//
//   wbik-info robot.urdf [--json] [--root-joint none|floating|planar]

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <urdf_parser/urdf_parser.h>
#include <cmath>
#include <exception>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"
#include "wbik/urdf.hpp"

namespace {

using Json = nlohmann::ordered_json;

const char* typeName(wbik::JointType type) {
  switch (type) {
    case wbik::JointType::Revolute:
      return "revolute";
    case wbik::JointType::Continuous:
      return "continuous";
    case wbik::JointType::Prismatic:
      return "prismatic";
    case wbik::JointType::Fixed:
      return "fixed";
    case wbik::JointType::Floating:
      return "floating";
    case wbik::JointType::Planar:
      return "planar";
  }
  return "?";
}

// JSON has no infinity: an absent limit is null.
Json limit(double value) {
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

Json vector3(const Eigen::Vector3d& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

// The coordinates a URDF joint drives, by the naming rule of docs/model.md.
std::vector<std::string> coordinatesOf(const wbik::Model& model, const wbik::JointSpec& joint) {
  std::vector<std::string> names;
  if (joint.type == wbik::JointType::Fixed || joint.mimic) return names;
  if (joint.type == wbik::JointType::Floating)
    for (const char* suffix : {"_x", "_y", "_z", "_qx", "_qy", "_qz", "_qw"})
      names.push_back(joint.name + suffix);
  else if (joint.type == wbik::JointType::Planar)
    for (const char* suffix : {"_tx", "_ty", "_rz"})
      names.push_back(joint.name + suffix);
  else
    names.push_back(joint.name);
  for (const std::string& name : names)
    (void)model.dofIndex(name);  // a model that disagrees with the rule is a bug: throw
  return names;
}

Json geometryOf(const urdf::Geometry& geometry) {
  switch (geometry.type) {
    case urdf::Geometry::SPHERE:
      return {{"type", "sphere"}, {"radius", static_cast<const urdf::Sphere&>(geometry).radius}};
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(geometry).dim;
      return {{"type", "box"}, {"size", Json::array({d.x, d.y, d.z})}};
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      return {{"type", "cylinder"}, {"radius", c.radius}, {"length", c.length}};
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      return {{"type", "mesh"},
              {"filename", m.filename},
              {"scale", Json::array({m.scale.x, m.scale.y, m.scale.z})}};
    }
  }
  return {{"type", "unknown"}};
}

// The <collision> elements per link, in the order of the model's links.
Json collisionsOf(const std::string& path, const wbik::Model& model) {
  Json collisions = Json::array();
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(path);
  if (!urdf_model) return collisions;
  for (const wbik::LinkSpec& spec : model.spec().links) {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(spec.name);
    if (!link) continue;  // the "world" root added by --root-joint
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry) continue;
      double roll = 0, pitch = 0, yaw = 0;
      c->origin.rotation.getRPY(roll, pitch, yaw);
      const urdf::Vector3& p = c->origin.position;
      collisions.push_back(
          {{"link", spec.name},
           {"name", c->name},
           {"geometry", geometryOf(*c->geometry)},
           {"origin",
            {{"xyz", Json::array({p.x, p.y, p.z})}, {"rpy", Json::array({roll, pitch, yaw})}}}});
    }
  }
  return collisions;
}

Json describe(const std::string& path, const wbik::Model& model) {
  const wbik::ModelSpec& spec = model.spec();
  Json info;
  info["name"] = spec.name;
  info["source"] = spec.source;
  info["root"] = model.rootName();

  // The tree, from the root link through the URDF joints.
  std::multimap<std::string, const wbik::JointSpec*> children;
  for (const wbik::JointSpec& joint : spec.joints)
    children.emplace(joint.parent, &joint);
  std::function<Json(const std::string&)> subtree = [&](const std::string& link) {
    Json node{{"link", link}, {"children", Json::array()}};
    const auto range = children.equal_range(link);
    for (auto it = range.first; it != range.second; ++it)
      node["children"].push_back({{"joint", it->second->name},
                                  {"type", typeName(it->second->type)},
                                  {"child", subtree(it->second->child)}});
    return node;
  };
  info["tree"] = subtree(model.rootName());

  Json joints = Json::array(), mimics = Json::array();
  for (const wbik::JointSpec& joint : spec.joints) {
    Json j{{"name", joint.name},
           {"type", typeName(joint.type)},
           {"parent", joint.parent},
           {"child", joint.child}};
    if (joint.type != wbik::JointType::Fixed) j["axis"] = vector3(joint.axis);
    if (joint.type == wbik::JointType::Revolute || joint.type == wbik::JointType::Prismatic) {
      j["lower"] = limit(joint.lower);
      j["upper"] = limit(joint.upper);
    }
    j["velocity"] = limit(joint.velocity);
    j["coordinates"] = coordinatesOf(model, joint);
    joints.push_back(j);
  }
  // Mimic couplings as the model resolved them (chains composed): joint = m * leader + offset.
  for (const wbik::JointSpec& joint : spec.joints) {
    if (!joint.mimic) continue;
    const std::size_t e = static_cast<std::size_t>(model.jointIndex(joint.name));
    mimics.push_back(
        {{"joint", joint.name},
         {"leader", model.dofNames()[static_cast<std::size_t>(model.jointPositionIndices()[e])]},
         {"multiplier", model.mimicMultipliers()[e]},
         {"offset", model.mimicOffsets()[e]}});
  }
  info["joints"] = joints;
  info["mimic"] = mimics;

  Json coordinates = Json::array();
  for (int i = 0; i < model.nq(); ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    // A floating joint's position coordinates have no velocity coordinate of their own.
    const int v = model.velocityIndexOfPosition()[u];
    coordinates.push_back({{"index", i},
                           {"name", model.dofNames()[u]},
                           {"velocity_index", v >= 0 ? Json(v) : Json(nullptr)},
                           {"bounded", static_cast<bool>(model.bounded()[u])},
                           {"lower", limit(model.lowerLimits()[i])},
                           {"upper", limit(model.upperLimits()[i])},
                           {"velocity", v >= 0 ? limit(model.velocityLimits()[v]) : Json(nullptr)},
                           {"zero_point", model.zeroPoints()[i]}});
  }
  info["coordinates"] = coordinates;

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, model.zeroPoints());
  Json frames = Json::array();
  for (int f = 0; f < model.numFrames(); ++f) {
    const wbik::Frame& frame = model.frame(f);
    Json jf{{"index", f},
            {"name", frame.name},
            {"type", frame.type == wbik::FrameType::Body ? "body" : "operational"},
            {"moves_with",
             frame.parent_joint < 0
                 ? Json(nullptr)
                 : Json(model.jointNames()[static_cast<std::size_t>(frame.parent_joint)])},
            {"position_at_zero_points",
             vector3(data.frame_pose[static_cast<std::size_t>(f)].translation())}};
    if (frame.type == wbik::FrameType::Body) {
      jf["mass"] = frame.mass;
      if (frame.mass > 0.0) jf["center_of_mass"] = vector3(frame.center_of_mass);
    }
    frames.push_back(jf);
  }
  info["frames"] = frames;
  info["total_mass"] = model.totalMass();
  info["collisions"] = collisionsOf(path, model);

  info["counts"] = {{"links", spec.links.size()},
                    {"joints", spec.joints.size()},
                    {"coordinates", model.nq()},
                    {"velocity_coordinates", model.nv()},
                    {"elementary_joints", model.numJoints()},
                    {"mimic_joints", mimics.size()},
                    {"frames", model.numFrames()},
                    {"collisions", info["collisions"].size()}};
  return info;
}

std::string number(const Json& value, int precision = 4) {
  if (value.is_null()) return "-";
  const double v = value.get<double>();
  std::ostringstream out;
  out << std::setprecision(precision) << (std::abs(v) < 1e-12 ? 0.0 : v);  // no "-7e-17"
  return out.str();
}

std::string triple(const Json& v, int precision = 4) {
  return "(" + number(v[0], precision) + ", " + number(v[1], precision) + ", " +
         number(v[2], precision) + ")";
}

void printTree(const Json& node, const std::string& indent, std::ostream& out) {
  for (const Json& child : node["children"]) {
    out << indent << "+- " << child["joint"].get<std::string>() << " ["
        << child["type"].get<std::string>() << "] -> " << child["child"]["link"].get<std::string>()
        << '\n';
    printTree(child["child"], indent + "|  ", out);
  }
}

void printText(const Json& info, std::ostream& out) {
  const Json& n = info["counts"];
  out << "model " << info["name"].get<std::string>() << " (" << info["source"].get<std::string>()
      << "): " << n["links"] << " links, " << n["joints"] << " joints, " << n["coordinates"]
      << " coordinates (" << n["velocity_coordinates"] << " velocities), " << n["mimic_joints"]
      << " mimic joints, " << n["frames"] << " frames, total mass " << number(info["total_mass"])
      << " kg\n";

  out << "\ntree (joint [type] -> child link):\n" << info["root"].get<std::string>() << '\n';
  printTree(info["tree"], "", out);

  out << "\njoints (limits in rad or m, velocity in rad/s or m/s; '-' = none):\n";
  for (const Json& j : info["joints"]) {
    out << "  " << std::left << std::setw(28) << j["name"].get<std::string>() << ' '
        << std::setw(11) << j["type"].get<std::string>() << std::right;
    if (j.contains("axis")) out << " axis " << triple(j["axis"], 3);
    if (j.contains("lower"))
      out << "  [" << number(j["lower"]) << ", " << number(j["upper"]) << "]";
    if (j["type"] != "fixed") out << "  v " << number(j["velocity"]);
    if (!j["coordinates"].empty()) {
      out << "  coordinates";
      for (const Json& c : j["coordinates"])
        out << ' ' << c.get<std::string>();
    }
    out << '\n';
  }

  if (!info["mimic"].empty()) {
    out << "\nmimic joints (no coordinate of their own: joint = multiplier * leader + offset):\n";
    for (const Json& m : info["mimic"])
      out << "  " << m["joint"].get<std::string>() << " = " << number(m["multiplier"]) << " * "
          << m["leader"].get<std::string>() << " + " << number(m["offset"]) << '\n';
  }

  out << "\ncoordinates (index name [lower, upper] zero point):\n";
  for (const Json& c : info["coordinates"])
    out << "  " << std::setw(3) << c["index"].get<int>() << ' ' << std::left << std::setw(28)
        << c["name"].get<std::string>() << std::right << " [" << number(c["lower"]) << ", "
        << number(c["upper"]) << "]  q0 " << number(c["zero_point"]) << '\n';

  out << "\nframes (world position at the zero points [m]; mass [kg] of links):\n";
  for (const Json& f : info["frames"]) {
    out << "  " << std::setw(3) << f["index"].get<int>() << ' ' << std::left << std::setw(28)
        << f["name"].get<std::string>() << ' ' << std::setw(12) << f["type"].get<std::string>()
        << std::right << triple(f["position_at_zero_points"]);
    if (f.contains("mass") && f["mass"].get<double>() > 0.0) out << "  mass " << number(f["mass"]);
    out << '\n';
  }

  out << "\ncollision geometry:";
  if (info["collisions"].empty()) out << " none in the URDF";
  out << '\n';
  for (const Json& c : info["collisions"]) {
    const Json& g = c["geometry"];
    const std::string type = g["type"];
    out << "  " << std::left << std::setw(28) << c["link"].get<std::string>() << ' ' << std::setw(9)
        << type << std::right;
    if (type == "sphere") out << " r " << number(g["radius"]);
    if (type == "box") out << " size " << triple(g["size"]);
    if (type == "cylinder") out << " r " << number(g["radius"]) << " l " << number(g["length"]);
    if (type == "mesh") out << ' ' << g["filename"].get<std::string>();
    out << "  at " << triple(c["origin"]["xyz"]) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wbik-info: the tree, joints, coordinates, mimic couplings, frames, masses and "
      "collision geometry of a URDF as wbik loads it"};
  std::string path, root_joint = "none";
  bool json = false;
  app.add_option("urdf", path, "the URDF file")->required()->check(CLI::ExistingFile);
  app.add_flag("--json", json, "print one JSON document instead of text");
  app.add_option("--root-joint", root_joint,
                 "extra joint between a new root link 'world' and the URDF's root link")
      ->check(CLI::IsMember({"none", "floating", "planar"}));
  CLI11_PARSE(app, argc, argv);

  wbik::UrdfOptions options;
  options.root_joint = root_joint == "floating" ? wbik::RootJoint::Floating
                       : root_joint == "planar" ? wbik::RootJoint::Planar
                                                : wbik::RootJoint::None;
  try {
    const wbik::Model model = wbik::loadUrdfFile(path, options);
    const Json info = describe(path, model);
    if (json)
      std::cout << info.dump(2) << '\n';
    else
      printText(info, std::cout);
  } catch (const std::exception& e) {
    std::cerr << "wbik-info: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
