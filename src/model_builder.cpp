#include "wbik/model_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "wbik/errors.hpp"

namespace wbik {
namespace {

bool finite(const Eigen::Isometry3d& T) {
  return T.matrix().allFinite();
}

const char* typeName(JointType t) {
  switch (t) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
    case JointType::Floating:
      return "floating";
    case JointType::Planar:
      return "planar";
  }
  return "?";
}

// Shortest text that reads back as the same double ("0.1", not "0.100000").
std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  for (int digits = 1; digits < 17; ++digits) {
    char shorter[32];
    std::snprintf(shorter, sizeof shorter, "%.*g", digits, x);
    if (std::strtod(shorter, nullptr) == x) return shorter;
  }
  return text;
}

bool isSingleDof(JointType t) {
  return t == JointType::Revolute || t == JointType::Continuous || t == JointType::Prismatic;
}

// Two unit vectors spanning the plane orthogonal to the unit vector n, with u x v = n.
void planeBasis(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  Eigen::Index smallest = 0;
  n.cwiseAbs().minCoeff(&smallest);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(smallest);
  u = (e - e.dot(n) * n).normalized();
  v = n.cross(u);
}

struct PendingMimic {
  int joint;  // elementary joint index
  std::string joint_name;
  MimicSpec spec;
};

}  // namespace

ModelBuilder& ModelBuilder::addLink(LinkSpec link) {
  spec_.links.push_back(std::move(link));
  return *this;
}

ModelBuilder& ModelBuilder::addJoint(JointSpec joint) {
  spec_.joints.push_back(std::move(joint));
  return *this;
}

ModelBuilder& ModelBuilder::addFrame(std::string name, std::string parent,
                                     const Eigen::Isometry3d& placement) {
  spec_.frames.push_back(FrameSpec{std::move(name), std::move(parent), placement});
  return *this;
}

ModelBuilder& ModelBuilder::setZeroPoint(std::string dof_name, double q0) {
  spec_.zero_points.emplace_back(std::move(dof_name), q0);
  return *this;
}

ModelBuilder& ModelBuilder::setPositionLimits(const std::string& joint_name, double lower,
                                              double upper) {
  for (JointSpec& j : spec_.joints) {
    if (j.name == joint_name) {
      j.lower = lower;
      j.upper = upper;
      return *this;
    }
  }
  std::vector<std::string> names;
  for (const JointSpec& j : spec_.joints)
    names.push_back(j.name);
  throw ModelError(unknownNameMessage("joint", joint_name, names));
}

Model ModelBuilder::build() const {
  const ModelSpec& s = spec_;
  const std::string prefix = s.source.empty() ? std::string() : s.source + ": ";
  auto fail = [&](const std::string& what) -> void { throw ModelError(prefix + what); };

  if (s.links.empty()) fail("the model has no links");

  // Links: unique names, physically meaningful inertials.
  std::unordered_map<std::string, std::size_t> link_of;
  std::vector<std::string> link_names;
  for (std::size_t i = 0; i < s.links.size(); ++i) {
    const LinkSpec& l = s.links[i];
    if (l.name.empty()) fail("a link has an empty name");
    if (!link_of.emplace(l.name, i).second) fail("link '" + l.name + "' is defined twice");
    if (!std::isfinite(l.mass) || !l.center_of_mass.allFinite() || !l.inertia.allFinite())
      fail("link '" + l.name + "' has a non-finite inertial value");
    if (l.mass < 0.0) fail("link '" + l.name + "' has a negative mass");
    link_names.push_back(l.name);
  }

  // Joints: unique names, existing links, a tree, finite numbers, usable axes and limits.
  std::unordered_set<std::string> joint_names;
  std::unordered_map<std::string, std::size_t> parent_joint_of_link;
  std::vector<std::vector<std::size_t>> children(s.links.size());
  std::vector<Eigen::Vector3d> unit_axes(s.joints.size(), Eigen::Vector3d::UnitX());
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    const JointSpec& j = s.joints[i];
    const std::string what = std::string(typeName(j.type)) + " joint '" + j.name + "'";
    if (j.name.empty()) fail("a joint has an empty name");
    if (!joint_names.insert(j.name).second) fail("joint '" + j.name + "' is defined twice");
    const auto parent = link_of.find(j.parent);
    if (parent == link_of.end())
      fail(what + ": parent " + unknownNameMessage("link", j.parent, link_names));
    const auto child = link_of.find(j.child);
    if (child == link_of.end())
      fail(what + ": child " + unknownNameMessage("link", j.child, link_names));
    if (j.parent == j.child) fail(what + " connects link '" + j.child + "' to itself");
    if (!parent_joint_of_link.emplace(j.child, i).second)
      fail(what + ": link '" + j.child + "' already has the parent joint '" +
           s.joints[parent_joint_of_link[j.child]].name + "'");
    children[parent->second].push_back(i);
    if (!finite(j.origin)) fail(what + " has a non-finite origin");
    if (!j.origin.linear().isUnitary(1e-6)) fail(what + " has an origin that is not a rotation");
    if (j.type != JointType::Fixed && j.type != JointType::Floating) {
      if (!j.axis.allFinite()) fail(what + " has a non-finite axis");
      const double n = j.axis.norm();
      if (n < 1e-12) fail(what + " has a zero axis");
      unit_axes[i] = j.axis / n;
    }
    if (std::isnan(j.lower) || std::isnan(j.upper) || std::isnan(j.velocity))
      fail(what + " has a NaN limit");
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper))
        fail(what + " needs finite position limits (use a continuous joint for none)");
      if (j.lower > j.upper)
        fail(what + " has lower limit " + number(j.lower) + " above upper limit " +
             number(j.upper));
    }
    if (j.velocity < 0.0) fail(what + " has a negative velocity limit");
    if (j.mimic) {
      if (!isSingleDof(j.type)) fail(what + " cannot mimic another joint");
      if (!std::isfinite(j.mimic->multiplier) || !std::isfinite(j.mimic->offset))
        fail(what + " has a non-finite mimic multiplier or offset");
    }
  }

  std::vector<std::string> roots;
  for (const LinkSpec& l : s.links)
    if (!parent_joint_of_link.count(l.name)) roots.push_back(l.name);
  if (roots.empty()) fail("the joints form a loop: every link has a parent");
  if (roots.size() > 1)
    fail("the model has " + std::to_string(roots.size()) + " root links ('" + roots[0] + "', '" +
         roots[1] + "'...); links must form one tree");

  Model m;
  m.spec_ = s;
  m.frames_.clear();

  std::unordered_map<std::string, int> single_dof_joint;  // URDF joint name -> elementary joint
  std::vector<PendingMimic> mimics;

  std::vector<int> floating_axis;  // per elementary joint: JointShortcut::floating_axis
  auto addElementary = [&](const std::string& name, ElementaryJointType type, int parent,
                           const Eigen::Isometry3d& placement, const Eigen::Vector3d& axis) {
    const int index = static_cast<int>(m.parents_.size());
    m.parents_.push_back(parent);
    m.joint_types_.push_back(type);
    m.placements_.push_back(placement);
    m.axes_.push_back(axis);
    m.joint_names_.push_back(name);
    m.mimic_multipliers_.push_back(1.0);
    m.mimic_offsets_.push_back(0.0);
    m.joint_dofs_.push_back(static_cast<int>(m.velocity_names_.size()));
    m.joint_position_indices_.push_back(static_cast<int>(m.dof_names_.size()));
    floating_axis.push_back(-1);
    return index;
  };
  std::vector<double> lower, upper, velocity;
  // URDF files often write velocity="0" for "not given"; treat it as no limit.
  auto velocityLimit = [](double v) {
    return v > 0.0 ? v : std::numeric_limits<double>::infinity();
  };
  auto addPositionCoordinate = [&](const std::string& name, bool bounded, double lo, double hi,
                                   int velocity_index) {
    m.dof_names_.push_back(name);
    m.bounded_.push_back(bounded);
    m.velocity_of_position_.push_back(velocity_index);
    lower.push_back(lo);
    upper.push_back(hi);
  };
  auto addVelocityCoordinate = [&](const std::string& name, double vel, int position_index) {
    m.velocity_names_.push_back(name);
    m.position_of_velocity_.push_back(position_index);
    velocity.push_back(velocityLimit(vel));
  };
  // An elementary joint with a coordinate of its own, on both sides.
  auto addDof = [&](const std::string& name, ElementaryJointType type, int parent,
                    const Eigen::Isometry3d& placement, const Eigen::Vector3d& axis, bool bounded,
                    double lo, double hi, double vel) {
    const int index = addElementary(name, type, parent, placement, axis);
    const int q_index = static_cast<int>(m.dof_names_.size());
    const int v_index = static_cast<int>(m.velocity_names_.size());
    addPositionCoordinate(name, bounded, lo, hi, v_index);
    addVelocityCoordinate(name, vel, q_index);
    return index;
  };

  const double inf = std::numeric_limits<double>::infinity();
  auto addBody = [&](std::size_t link, int parent_joint, const Eigen::Isometry3d& placement) {
    const LinkSpec& l = s.links[link];
    Frame f;
    f.name = l.name;
    f.parent_joint = parent_joint;
    f.placement = placement;
    f.type = FrameType::Body;
    f.mass = l.mass;
    f.center_of_mass = l.center_of_mass;
    f.inertia = l.inertia;
    m.frames_.push_back(f);
  };

  // Depth-first from the root with an explicit stack (a recursion would overflow the call stack on
  // long chains); children are pushed in reverse so that they are visited in declaration order.
  struct PendingJoint {
    std::size_t joint;
    int parent_joint;                  // elementary joint the parent link moves with
    Eigen::Isometry3d link_placement;  // parent link frame in that joint's frame
  };
  std::vector<PendingJoint> stack;
  auto pushChildren = [&](std::size_t link, int parent_joint, const Eigen::Isometry3d& placement) {
    for (auto it = children[link].rbegin(); it != children[link].rend(); ++it)
      stack.push_back(PendingJoint{*it, parent_joint, placement});
  };
  const std::size_t root = link_of.at(roots.front());
  addBody(root, -1, Eigen::Isometry3d::Identity());
  pushChildren(root, -1, Eigen::Isometry3d::Identity());
  while (!stack.empty()) {
    const PendingJoint pending = stack.back();
    stack.pop_back();
    const std::size_t ji = pending.joint;
    const JointSpec& j = s.joints[ji];
    const std::size_t child = link_of.at(j.child);
    const Eigen::Isometry3d T = pending.link_placement * j.origin;
    const Eigen::Vector3d& a = unit_axes[ji];
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    using E = ElementaryJointType;
    int last = pending.parent_joint;
    switch (j.type) {
      case JointType::Fixed:
        addBody(child, last, T);
        pushChildren(child, last, T);
        continue;
      case JointType::Revolute:
      case JointType::Continuous:
      case JointType::Prismatic: {
        const bool bounded = j.type != JointType::Continuous;
        const E type = j.type == JointType::Prismatic ? E::Prismatic : E::Revolute;
        if (j.mimic) {
          // A mimic joint has no coordinate of its own (and its own limits are not used).
          const int index = addElementary(j.name, type, last, T, a);
          m.joint_dofs_.back() = -1;
          m.joint_position_indices_.back() = -1;
          mimics.push_back(PendingMimic{index, j.name, *j.mimic});
          last = index;
        } else {
          last = addDof(j.name, type, last, T, a, bounded, bounded ? j.lower : -inf,
                        bounded ? j.upper : inf, j.velocity);
        }
        single_dof_joint[j.name] = last;
        break;
      }
      case JointType::Floating: {
        // Seven position coordinates, the base pose in the joint frame (x, y, z, qx, qy, qz, qw);
        // six velocity coordinates, the base's twist in its own frame. One elementary joint per
        // velocity coordinate: its axis is the base frame's x, y or z through the base origin.
        const int q_index = static_cast<int>(m.dof_names_.size());
        const char* positions[7] = {"_x", "_y", "_z", "_qx", "_qy", "_qz", "_qw"};
        const char* velocities[6] = {"_vx", "_vy", "_vz", "_wx", "_wy", "_wz"};
        for (int k = 0; k < 7; ++k)
          addPositionCoordinate(j.name + positions[k], false, -inf, inf, -1);
        for (int k = 0; k < 6; ++k) {
          last = addElementary(j.name + velocities[k], k < 3 ? E::Prismatic : E::Revolute, last,
                               k == 0 ? T : I, Eigen::Vector3d::Unit(k % 3));
          m.joint_position_indices_.back() = q_index;
          floating_axis.back() = k;
          addVelocityCoordinate(j.name + velocities[k], j.velocity, -1);
        }
        m.floating_joints_.push_back(last - 5);
        break;
      }
      case JointType::Planar: {
        Eigen::Vector3d u, v;
        planeBasis(a, u, v);
        last = addDof(j.name + "_tx", E::Prismatic, last, T, u, false, -inf, inf, j.velocity);
        last = addDof(j.name + "_ty", E::Prismatic, last, I, v, false, -inf, inf, j.velocity);
        last = addDof(j.name + "_rz", E::Revolute, last, I, a, false, -inf, inf, j.velocity);
        break;
      }
    }
    addBody(child, last, I);
    pushChildren(child, last, I);
  }
  if (m.frames_.size() != s.links.size()) fail("some links are not connected to the root");

  // Floating and planar joints name their coordinates "<joint>_x", "<joint>_tx" etc., which may
  // clash with the name of another joint; name look-ups must stay unambiguous.
  for (const auto* list : {&m.joint_names_, &m.dof_names_, &m.velocity_names_}) {
    std::unordered_set<std::string> names;
    for (const std::string& name : *list)
      if (!names.insert(name).second)
        fail("the joint coordinate name '" + name +
             "' is used twice (floating joints name theirs <joint>_x, _qw, _vx, _wx, ..., planar "
             "joints <joint>_tx, _ty, _rz)");
  }

  // Mimic joints follow their master's coordinate; chains of mimics are composed.
  std::unordered_map<std::string, const PendingMimic*> mimic_of;
  for (const PendingMimic& p : mimics)
    mimic_of[p.joint_name] = &p;
  for (const PendingMimic& p : mimics) {
    double multiplier = p.spec.multiplier, offset = p.spec.offset;
    std::string master = p.spec.joint;
    std::unordered_set<std::string> seen{p.joint_name};
    while (mimic_of.count(master)) {
      if (!seen.insert(master).second) fail("mimic joints form a loop through '" + master + "'");
      const MimicSpec& next = mimic_of[master]->spec;
      offset += multiplier * next.offset;
      multiplier *= next.multiplier;
      master = next.joint;
    }
    const auto it = single_dof_joint.find(master);
    if (it == single_dof_joint.end()) {
      for (const JointSpec& j : s.joints)
        if (j.name == master)
          fail("joint '" + p.joint_name + "' mimics the " + typeName(j.type) + " joint '" + master +
               "'; only revolute, continuous and prismatic joints can be mimicked");
      std::vector<std::string> candidates;
      for (const auto& kv : single_dof_joint)
        candidates.push_back(kv.first);
      std::sort(candidates.begin(), candidates.end());
      fail("joint '" + p.joint_name + "' mimics " +
           unknownNameMessage("single-DoF joint", master, candidates));
    }
    m.joint_dofs_[static_cast<std::size_t>(p.joint)] =
        m.joint_dofs_[static_cast<std::size_t>(it->second)];
    m.joint_position_indices_[static_cast<std::size_t>(p.joint)] =
        m.joint_position_indices_[static_cast<std::size_t>(it->second)];
    m.mimic_multipliers_[static_cast<std::size_t>(p.joint)] = multiplier;
    m.mimic_offsets_[static_cast<std::size_t>(p.joint)] = offset;
  }

  const Eigen::Index n = static_cast<Eigen::Index>(m.dof_names_.size());
  m.lower_ = Eigen::Map<const Eigen::VectorXd>(lower.data(), n);
  m.upper_ = Eigen::Map<const Eigen::VectorXd>(upper.data(), n);
  m.velocity_limits_ = Eigen::Map<const Eigen::VectorXd>(
      velocity.data(), static_cast<Eigen::Index>(m.velocity_names_.size()));
  m.zero_points_.setZero(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (m.bounded_[static_cast<std::size_t>(i)])
      m.zero_points_[i] = 0.5 * (m.lower_[i] + m.upper_[i]);
  for (int f : m.floating_joints_)  // the identity rotation: qw = 1
    m.zero_points_[m.joint_position_indices_[static_cast<std::size_t>(f)] + 6] = 1.0;

  // User frames, attached to links or to frames defined before them.
  for (const FrameSpec& fs : s.frames) {
    if (fs.name.empty()) fail("a frame has an empty name");
    if (m.hasFrame(fs.name)) fail("frame '" + fs.name + "' is defined twice (or names a link)");
    if (!finite(fs.placement) || !fs.placement.linear().isUnitary(1e-6))
      fail("frame '" + fs.name + "' has a placement that is not a finite rigid transform");
    int parent = -1;
    for (std::size_t i = 0; i < m.frames_.size(); ++i)
      if (m.frames_[i].name == fs.parent) parent = static_cast<int>(i);
    if (parent < 0)
      fail("frame '" + fs.name + "': parent " +
           unknownNameMessage("frame", fs.parent, m.frameNames()));
    Frame f;
    f.name = fs.name;
    f.parent_joint = m.frames_[static_cast<std::size_t>(parent)].parent_joint;
    f.placement = m.frames_[static_cast<std::size_t>(parent)].placement * fs.placement;
    f.type = FrameType::Operational;
    m.frames_.push_back(f);
  }

  for (const auto& [name, q0] : s.zero_points) {
    if (!m.hasDof(name))
      fail("zero point for an " + unknownNameMessage("joint coordinate", name, m.dof_names_));
    const int i = m.dofIndex(name);
    if (!std::isfinite(q0)) fail("zero point of '" + name + "' is not finite");
    if (m.bounded_[static_cast<std::size_t>(i)] && (q0 < m.lower_[i] || q0 > m.upper_[i]))
      fail("zero point " + number(q0) + " of '" + name + "' lies outside its limits [" +
           number(m.lower_[i]) + ", " + number(m.upper_[i]) + "]");
    m.zero_points_[i] = q0;
  }
  for (std::size_t j = 0; j < m.parents_.size(); ++j) {
    JointShortcut shortcut;
    const Eigen::Vector3d& a = m.axes_[j];
    for (int k = 0; k < 3; ++k)
      if (a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0 && std::abs(a[k]) == 1.0) {
        shortcut.axis_index = k;
        shortcut.negative_axis = a[k] < 0.0;
      }
    shortcut.identity_rotation = m.placements_[j].linear() == Eigen::Matrix3d::Identity();
    shortcut.zero_offset = m.placements_[j].translation() == Eigen::Vector3d::Zero();
    shortcut.floating_axis = floating_axis[j];
    m.joint_shortcuts_.push_back(shortcut);
    if (m.joint_types_[j] == ElementaryJointType::Revolute && floating_axis[j] < 0)
      m.revolute_joints_.push_back(static_cast<int>(j));
  }
  for (const Frame& f : m.frames_)
    m.frame_shortcuts_.push_back(
        FrameShortcut{f.placement.linear() == Eigen::Matrix3d::Identity(),
                      f.placement.translation() == Eigen::Vector3d::Zero()});
  return m;
}

}  // namespace wbik
