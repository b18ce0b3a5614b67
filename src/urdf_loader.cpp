#include "wbik/urdf.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "wbik/errors.hpp"
#include "wbik/model_builder.hpp"

namespace wbik {
namespace {

// Receives urdfdom's console messages during a parse so that they end up in the ModelError's text
// instead of on stderr. console_bridge keeps one global handler and one "previous" slot, which
// still points here after a parse; so this object lives for the whole program and, outside a
// parse, prints like console_bridge's default handler.
class UrdfdomConsole : public console_bridge::OutputHandler {
 public:
  static UrdfdomConsole& instance() {
    static UrdfdomConsole* console = new UrdfdomConsole;  // never destroyed, see above
    return *console;
  }

  void log(const std::string& text, console_bridge::LogLevel level, const char* filename,
           int line) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!capturing_) {
      fallback_.log(text, level, filename, line);
      return;
    }
    // urdfdom runs in the parsing thread; other threads' messages are not about this file.
    if (std::this_thread::get_id() != parsing_thread_) {
      if (application_handler_) application_handler_->log(text, level, filename, line);
      return;
    }
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) had_error_ = true;
    messages_ += (messages_.empty() ? "" : "; ") + text;
  }

  void startCapture(console_bridge::OutputHandler* application_handler) {
    std::lock_guard<std::mutex> lock(mutex_);
    capturing_ = true;
    parsing_thread_ = std::this_thread::get_id();
    // The application may have switched back to this handler (console_bridge's previous slot).
    application_handler_ = application_handler == this ? &fallback_ : application_handler;
    had_error_ = false;
    messages_.clear();
  }
  void stopCapture() {
    std::lock_guard<std::mutex> lock(mutex_);
    capturing_ = false;
    application_handler_ = nullptr;
  }
  std::string messages() {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  bool hadError() {
    std::lock_guard<std::mutex> lock(mutex_);
    return had_error_;
  }

 private:
  UrdfdomConsole() = default;
  std::mutex mutex_;  // console_bridge may call log() from any thread
  console_bridge::OutputHandlerSTD fallback_;
  console_bridge::OutputHandler* application_handler_ = nullptr;
  std::thread::id parsing_thread_;
  bool capturing_ = false;
  bool had_error_ = false;
  std::string messages_;
};

// Captures urdfdom's messages while it lives and then puts back the application's console_bridge
// handler and log level. Only one may exist at a time (hold parserMutex()).
class CapturedConsole {
 public:
  CapturedConsole()
      : saved_handler_(console_bridge::getOutputHandler()),
        saved_level_(console_bridge::getLogLevel()) {
    UrdfdomConsole::instance().startCapture(saved_handler_);
    console_bridge::useOutputHandler(&UrdfdomConsole::instance());
    // Debug chatter is not needed; warnings and errors must arrive even if the application
    // silenced console_bridge.
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  }
  ~CapturedConsole() {
    console_bridge::setLogLevel(saved_level_);
    console_bridge::useOutputHandler(saved_handler_);
    UrdfdomConsole::instance().stopCapture();
  }
  CapturedConsole(const CapturedConsole&) = delete;
  CapturedConsole& operator=(const CapturedConsole&) = delete;

  std::string messages() const { return UrdfdomConsole::instance().messages(); }
  bool hadError() const { return UrdfdomConsole::instance().hadError(); }

 private:
  console_bridge::OutputHandler* saved_handler_;
  console_bridge::LogLevel saved_level_;
};

// Limits far beyond any robot description (the largest in common use are a few hundred KB and
// nest elements 5 deep) that keep hostile text away from the XML parser, which recurses once per
// nesting level and would overflow the call stack.
constexpr std::size_t kMaxUrdfBytes = std::size_t{32} << 20;
constexpr int kMaxXmlDepth = 64;

// Skips from `i` past the first occurrence of `end`; npos when it never comes.
std::size_t skipPast(const std::string& xml, std::size_t i, const char* end) {
  const std::size_t at = xml.find(end, i);
  return at == std::string::npos ? at : at + std::strlen(end);
}

// A linear scan of the element structure (comments, CDATA, declarations and quoted attribute
// values skipped): throws ModelError when the text is too large or nests elements too deeply.
// Malformed text is left to the parser to report.
void checkXmlShape(const std::string& xml, const std::string& source) {
  if (xml.size() > kMaxUrdfBytes)
    throw ModelError(source + ": " + std::to_string(xml.size()) + " bytes, more than the " +
                     std::to_string(kMaxUrdfBytes) + " a URDF may have");
  int depth = 0;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skipPast(xml, i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skipPast(xml, i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skipPast(xml, i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skipPast(xml, i + 2, ">");
    } else {
      const bool closing = xml.compare(i, 2, "</") == 0;
      // The tag runs to the first '>' outside a quoted attribute value.
      char quote = 0;
      std::size_t k = i + 1;
      for (; k < xml.size(); ++k) {
        const char c = xml[k];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      if (k >= xml.size()) return;
      if (closing) {
        depth = depth > 0 ? depth - 1 : 0;
      } else if (xml[k - 1] != '/' && ++depth > kMaxXmlDepth) {
        throw ModelError(source + ": elements nested more than " + std::to_string(kMaxXmlDepth) +
                         " deep (at byte " + std::to_string(i) + "); not a robot description");
      }
      i = k + 1;
    }
    if (i == std::string::npos) return;
  }
}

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
      // A continuous joint's lower/upper are meaningless (urdfdom defaults them to 0); only its
      // velocity limit counts. velocity="0", often written for "unknown", means no limit (see
      // ModelBuilder).
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        j.lower = joint->limits->lower;
        j.upper = joint->limits->upper;
      }
      j.velocity = joint->limits->velocity;
      // urdfdom accepts any number here; wbik does not use effort, but a negative or NaN one is
      // a broken file.
      const double effort = joint->limits->effort;
      if (!(effort >= 0.0))
        throw ModelError(source + ": joint '" + name + "' has effort limit " +
                         std::to_string(effort) + "; it must be a number >= 0");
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
  checkXmlShape(xml, source);
  std::lock_guard<std::mutex> lock(parserMutex());
  urdf::ModelInterfaceSharedPtr parsed;
  CapturedConsole console;
  auto details = [&] {
    return console.messages().empty() ? std::string() : " (" + console.messages() + ")";
  };
  try {
    parsed = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw ModelError(source + ": not a valid URDF: " + e.what() + details());
  }
  // urdfdom skips some broken elements (an <inertial> without <mass>, an unparsable number in
  // one) with an error message but still returns a model; that model would be silently wrong.
  if (!parsed || console.hadError()) throw ModelError(source + ": not a valid URDF" + details());
  return toSpec(*parsed, source, options);
}

}  // namespace

ModelSpec parseUrdfFile(const std::string& path, const UrdfOptions& options) {
  std::error_code error;
  if (!std::filesystem::exists(path, error))
    throw ModelError("cannot open URDF file '" + path +
                     "': " + (error ? error.message() : std::string("no such file")));
  if (std::filesystem::is_directory(path, error))
    throw ModelError("cannot open URDF file '" + path + "': it is a directory");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxUrdfBytes)
    throw ModelError(path + ": " + std::to_string(size) + " bytes, more than the " +
                     std::to_string(kMaxUrdfBytes) + " a URDF may have");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError("cannot open URDF file '" + path + "': " + std::strerror(errno));
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw ModelError("cannot read URDF file '" + path + "'");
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
