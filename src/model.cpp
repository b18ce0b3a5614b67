#include "wbik/model.hpp"

#include <algorithm>
#include <sstream>

#include "wbik/errors.hpp"

namespace wbik {
namespace {

template <typename Names>
int findIndex(const Names& names, std::string_view name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

Model::Model() {
  Frame world;
  world.name = "world";
  frames_.push_back(world);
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
    const std::string& leader = dof_names_[static_cast<std::size_t>(joint_dofs_[u])];
    std::ostringstream coupling;
    coupling << mimic_multipliers_[u] << " * " << leader << " + " << mimic_offsets_[u];
    throw ModelError("joint '" + std::string(name) + "' is a mimic of '" + leader + "' (" +
                     std::string(name) + " = " + coupling.str() +
                     ") and has no coordinate of its own; name its leader '" + leader + "'");
  }
  throw ModelError(unknownNameMessage("joint coordinate", name, dof_names_));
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
