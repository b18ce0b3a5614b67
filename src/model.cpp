#include "wbik/model.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <sstream>
#include <utility>

#include "wbik/errors.hpp"

namespace wbik {
namespace {

template <typename Names>
int findIndex(const Names& names, std::string_view name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

std::uint64_t Model::nextId() {
  // Models are built concurrently (one URDF per thread); relaxed order is enough for uniqueness.
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

Model::Model(Model&& other) : id_(0) {
  moveFrom(other);
}

Model& Model::operator=(Model&& other) {
  if (this != &other) moveFrom(other);
  return *this;
}

void Model::moveFrom(Model& other) {
  id_ = std::exchange(other.id_, nextId());
  spec_ = std::move(other.spec_);
  parents_ = std::move(other.parents_);
  joint_types_ = std::move(other.joint_types_);
  placements_ = std::move(other.placements_);
  axes_ = std::move(other.axes_);
  joint_dofs_ = std::move(other.joint_dofs_);
  joint_position_indices_ = std::move(other.joint_position_indices_);
  floating_joints_ = std::move(other.floating_joints_);
  velocity_names_ = std::move(other.velocity_names_);
  velocity_of_position_ = std::move(other.velocity_of_position_);
  position_of_velocity_ = std::move(other.position_of_velocity_);
  mimic_multipliers_ = std::move(other.mimic_multipliers_);
  mimic_offsets_ = std::move(other.mimic_offsets_);
  joint_names_ = std::move(other.joint_names_);
  joint_shortcuts_ = std::move(other.joint_shortcuts_);
  revolute_joints_ = std::move(other.revolute_joints_);
  dof_names_ = std::move(other.dof_names_);
  lower_ = std::move(other.lower_);
  upper_ = std::move(other.upper_);
  velocity_limits_ = std::move(other.velocity_limits_);
  zero_points_ = std::move(other.zero_points_);
  bounded_ = std::move(other.bounded_);
  frames_ = std::move(other.frames_);
  frame_shortcuts_ = std::move(other.frame_shortcuts_);
  // The source becomes the empty model (only the world frame), whatever the moves left in it.
  other.spec_ = ModelSpec();
  for (auto* v : {&other.parents_, &other.joint_dofs_, &other.revolute_joints_,
                  &other.joint_position_indices_, &other.floating_joints_,
                  &other.velocity_of_position_, &other.position_of_velocity_})
    v->clear();
  other.velocity_names_.clear();
  other.joint_types_.clear();
  other.placements_.clear();
  other.axes_.clear();
  other.mimic_multipliers_.clear();
  other.mimic_offsets_.clear();
  other.joint_names_.clear();
  other.joint_shortcuts_.clear();
  other.dof_names_.clear();
  for (auto* v : {&other.lower_, &other.upper_, &other.velocity_limits_, &other.zero_points_})
    v->resize(0);
  other.bounded_.clear();
  other.frames_.assign(1, worldFrame());
  other.frame_shortcuts_.clear();
}

Frame Model::worldFrame() {
  Frame world;
  world.name = "world";
  return world;
}

Model::Model() : id_(nextId()) {
  frames_.push_back(worldFrame());
}

std::vector<std::string> Model::frameNames() const {
  std::vector<std::string> names;
  names.reserve(frames_.size());
  for (const Frame& f : frames_)
    names.push_back(f.name);
  return names;
}

bool Model::hasFrame(std::string_view name) const {
  return std::any_of(frames_.begin(), frames_.end(),
                     [&](const Frame& f) { return f.name == name; });
}

bool Model::hasDof(std::string_view name) const {
  return findIndex(dof_names_, name) >= 0;
}

int Model::frameIndex(std::string_view name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return static_cast<int>(i);
  throw ModelError(unknownNameMessage("frame", name, frameNames()));
}

int Model::dofIndex(std::string_view name) const {
  const int i = findIndex(dof_names_, name);
  if (i >= 0) return i;
  // A mimic joint is an elementary joint whose coordinate is its leader's.
  const int j = findIndex(joint_names_, name);
  if (j >= 0) {
    const std::size_t u = static_cast<std::size_t>(j);
    const std::string& leader = dof_names_[static_cast<std::size_t>(joint_position_indices_[u])];
    std::ostringstream coupling;
    coupling << mimic_multipliers_[u] << " * " << leader << " + " << mimic_offsets_[u];
    throw ModelError("joint '" + std::string(name) + "' is a mimic of '" + leader + "' (" +
                     std::string(name) + " = " + coupling.str() +
                     ") and has no coordinate of its own; name its leader '" + leader + "'");
  }
  throw ModelError(unknownNameMessage("joint coordinate", name, dof_names_));
}

int Model::velocityIndex(std::string_view name) const {
  const int i = findIndex(velocity_names_, name);
  if (i >= 0) return i;
  const int p = findIndex(dof_names_, name);
  if (p >= 0 && velocity_of_position_[static_cast<std::size_t>(p)] >= 0)
    return velocity_of_position_[static_cast<std::size_t>(p)];
  if (p >= 0)
    throw ModelError("'" + std::string(name) +
                     "' is a position coordinate of a floating joint and has no velocity "
                     "coordinate of its own (those are <joint>_vx, _vy, _vz, _wx, _wy, _wz)");
  throw ModelError(unknownNameMessage("velocity coordinate", name, velocity_names_));
}

double Model::lowerLimitOfVelocity(int i) const {
  const int p = position_of_velocity_[static_cast<std::size_t>(i)];
  return p >= 0 ? lower_[p] : -std::numeric_limits<double>::infinity();
}

double Model::upperLimitOfVelocity(int i) const {
  const int p = position_of_velocity_[static_cast<std::size_t>(i)];
  return p >= 0 ? upper_[p] : std::numeric_limits<double>::infinity();
}

int Model::jointIndex(std::string_view name) const {
  const int i = findIndex(joint_names_, name);
  if (i < 0) throw ModelError(unknownNameMessage("joint", name, joint_names_));
  return i;
}

double Model::totalMass() const {
  double m = 0.0;
  for (const Frame& f : frames_)
    m += f.mass;
  return m;
}

}  // namespace wbik
