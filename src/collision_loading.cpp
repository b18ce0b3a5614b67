#include "wbik/collision/collision_loading.hpp"

#include <tinyxml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>

#include "wbik/errors.hpp"

namespace wbik::collision {

namespace {

std::string readFile(const std::string& path, const char* what) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError(std::string("cannot open ") + what + " file '" + path + "'");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

TiXmlElement* parseRoot(TiXmlDocument& doc, const std::string& xml, const std::string& source,
                        const char* root) {
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw ModelError(source + ": not valid XML: " + doc.ErrorDesc() + " (line " +
                     std::to_string(doc.ErrorRow()) + ")");
  TiXmlElement* element = doc.FirstChildElement(root);
  if (!element) throw ModelError(source + ": no <" + std::string(root) + "> element");
  return element;
}

std::vector<double> numbers(const char* text, std::size_t count, const std::string& where) {
  std::vector<double> out;
  std::istringstream in(text ? text : "");
  double x;
  while (in >> x)
    out.push_back(x);
  if (!in.eof() || out.size() != count ||
      !std::all_of(out.begin(), out.end(), [](double v) { return std::isfinite(v); }))
    throw ModelError(where + ": expected " + std::to_string(count) + " finite numbers, got '" +
                     (text ? text : "") + "'");
  return out;
}

double number(const TiXmlElement* e, const char* attribute, const std::string& where) {
  const char* text = e->Attribute(attribute);
  if (!text) throw ModelError(where + ": missing attribute '" + attribute + "'");
  return numbers(text, 1, where + " attribute '" + attribute + "'")[0];
}

// URDF <origin xyz rpy>: rotation Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d origin(const TiXmlElement* parent, const std::string& where) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const TiXmlElement* o = parent->FirstChildElement("origin");
  if (!o) return T;
  if (const char* xyz = o->Attribute("xyz")) {
    const auto v = numbers(xyz, 3, where + " <origin xyz>");
    T.translation() << v[0], v[1], v[2];
  }
  if (const char* rpy = o->Attribute("rpy")) {
    const auto v = numbers(rpy, 3, where + " <origin rpy>");
    T.linear() = (Eigen::AngleAxisd(v[2], Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(v[1], Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(v[0], Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  }
  return T;
}

CollisionModel loadCollision(const Model& model, const std::string& xml,
                             const std::string& source) {
  TiXmlDocument doc;
  const TiXmlElement* robot = parseRoot(doc, xml, source, "robot");
  CollisionModel collision(model);
  for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* link_name = link->Attribute("name");
    if (!link_name) throw ModelError(source + ": a <link> without a name");
    int index = 0;
    for (const TiXmlElement* c = link->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"), ++index) {
      const std::string where =
          source + ": link '" + link_name + "' <collision> " + std::to_string(index);
      const char* given = c->Attribute("name");
      const std::string name = given && *given
                                   ? std::string(given)
                                   : std::string(link_name) + "/collision" + std::to_string(index);
      const TiXmlElement* geometry = c->FirstChildElement("geometry");
      const TiXmlElement* g = geometry ? geometry->FirstChildElement() : nullptr;
      if (!g) throw ModelError(where + ": no <geometry>");
      const std::string kind = g->Value();
      const Eigen::Isometry3d placement = origin(c, where);
      try {
        if (kind == "sphere") {
          collision.addShape(name, link_name, Shape::sphere(number(g, "radius", where)), placement);
        } else if (kind == "cylinder") {
          collision.addShape(
              name, link_name,
              Shape::cylinder(number(g, "radius", where), number(g, "length", where)), placement);
        } else if (kind == "box") {
          const auto s = numbers(g->Attribute("size"), 3, where + " <box size>");
          collision.addShape(name, link_name, Shape::box(Eigen::Vector3d(s[0], s[1], s[2])),
                             placement);
        } else if (kind == "mesh") {
          const char* file = g->Attribute("filename");
          collision.addSkippedGeometry(
              {link_name, std::string("mesh '") + (file ? file : "") + "'"});
        } else {
          collision.addSkippedGeometry({link_name, "unknown geometry <" + kind + ">"});
        }
      } catch (const std::invalid_argument& e) {
        throw ModelError(where + ": " + e.what());
      } catch (const ModelError& e) {
        throw ModelError(where + ": " + e.what());
      }
    }
  }
  return collision;
}

void applySrdf(CollisionModel& collision, const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  const TiXmlElement* robot = parseRoot(doc, xml, source, "robot");
  int index = 0;
  for (const TiXmlElement* d = robot->FirstChildElement("disable_collisions"); d;
       d = d->NextSiblingElement("disable_collisions"), ++index) {
    const char* a = d->Attribute("link1");
    const char* b = d->Attribute("link2");
    const std::string where = source + ": <disable_collisions> " + std::to_string(index);
    if (!a || !b) throw ModelError(where + ": needs attributes link1 and link2");
    try {
      collision.excludeFramePair(a, b);
    } catch (const ModelError& e) {
      throw ModelError(where + ": " + e.what());
    }
  }
}

}  // namespace

CollisionModel loadUrdfCollisionFile(const Model& model, const std::string& urdf_path) {
  return loadCollision(model, readFile(urdf_path, "URDF"), urdf_path);
}
CollisionModel loadUrdfCollisionString(const Model& model, const std::string& urdf_xml) {
  return loadCollision(model, urdf_xml, "<urdf string>");
}
void applySrdfFile(CollisionModel& collision, const std::string& srdf_path) {
  applySrdf(collision, readFile(srdf_path, "SRDF"), srdf_path);
}
void applySrdfString(CollisionModel& collision, const std::string& srdf_xml) {
  applySrdf(collision, srdf_xml, "<srdf string>");
}

}  // namespace wbik::collision
