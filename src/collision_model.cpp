#include "wbik/collision/collision_model.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "wbik/errors.hpp"

namespace wbik::collision {

namespace {

std::pair<int, int> ordered(int a, int b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

}  // namespace

CollisionModel::CollisionModel(const Model& model) {
  for (const Frame& f : model.frames()) {
    frame_names_.push_back(f.name);
    frame_is_body_.push_back(f.type == FrameType::Body);
    frame_body_.push_back(f.parent_joint);
  }
  for (const JointSpec& j : model.spec().joints) {
    if (!model.hasFrame(j.parent) || !model.hasFrame(j.child)) continue;
    const int parent = frame_body_[static_cast<std::size_t>(model.frameIndex(j.parent))];
    const int child = frame_body_[static_cast<std::size_t>(model.frameIndex(j.child))];
    if (parent != child) adjacent_bodies_.push_back(ordered(parent, child));
  }
}

int CollisionModel::addShape(const std::string& name, std::string_view frame, const Shape& shape,
                             const Eigen::Isometry3d& placement) {
  const auto it = std::find(frame_names_.begin(), frame_names_.end(), frame);
  if (it == frame_names_.end())
    throw ModelError("collision shape '" + name +
                     "': " + unknownNameMessage("frame", frame, frame_names_));
  if (!placement.matrix().allFinite())
    throw ModelError("collision shape '" + name + "': placement is not finite");
  if (std::any_of(shapes_.begin(), shapes_.end(),
                  [&](const GeometryObject& g) { return g.name == name; }))
    throw ModelError("collision shape '" + name + "' already exists");
  shapes_.push_back({name, static_cast<int>(it - frame_names_.begin()), placement, shape});
  rebuildPairs();
  return static_cast<int>(shapes_.size()) - 1;
}

int CollisionModel::addObstacle(const std::string& name, const Shape& shape,
                                const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) throw ModelError("obstacle '" + name + "': pose is not finite");
  if (std::any_of(shapes_.begin(), shapes_.end(),
                  [&](const GeometryObject& g) { return g.name == name; }))
    throw ModelError("collision shape '" + name + "' already exists");
  shapes_.push_back({name, -1, pose, shape});
  rebuildPairs();
  return static_cast<int>(shapes_.size()) - 1;
}

bool CollisionModel::setObstaclePose(int shape, const Eigen::Isometry3d& pose) {
  if (shape < 0 || shape >= static_cast<int>(shapes_.size()) ||
      shapes_[static_cast<std::size_t>(shape)].frame >= 0 || !pose.matrix().allFinite())
    return false;
  shapes_[static_cast<std::size_t>(shape)].placement = pose;
  return true;
}

void CollisionModel::excludeFramePair(std::string_view frame_a, std::string_view frame_b) {
  auto index = [&](std::string_view name) {
    const auto it = std::find(frame_names_.begin(), frame_names_.end(), name);
    if (it == frame_names_.end())
      throw ModelError("collision exclusion: " + unknownNameMessage("frame", name, frame_names_));
    return static_cast<int>(it - frame_names_.begin());
  };
  excluded_frames_.push_back(ordered(index(frame_a), index(frame_b)));
  rebuildPairs();
}

int CollisionModel::shapeIndex(std::string_view name) const {
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    if (shapes_[i].name == name) return static_cast<int>(i);
  std::vector<std::string> names;
  for (const auto& g : shapes_)
    names.push_back(g.name);
  throw ModelError(unknownNameMessage("collision shape", name, names));
}

void CollisionModel::excludeShapePair(std::string_view shape_a, std::string_view shape_b) {
  excluded_shapes_.push_back(ordered(shapeIndex(shape_a), shapeIndex(shape_b)));
  rebuildPairs();
}

bool CollisionModel::excludedFrames(int a, int b) const {
  const int body_a = frame_body_[static_cast<std::size_t>(a)];
  const int body_b = frame_body_[static_cast<std::size_t>(b)];
  if (body_a == body_b) return true;
  const auto bodies = ordered(body_a, body_b);
  if (std::find(adjacent_bodies_.begin(), adjacent_bodies_.end(), bodies) != adjacent_bodies_.end())
    return true;
  return std::find(excluded_frames_.begin(), excluded_frames_.end(), ordered(a, b)) !=
         excluded_frames_.end();
}

void CollisionModel::rebuildPairs() {
  // Groups: one per frame with shapes, one per obstacle.
  groups_.clear();
  std::map<int, int> group_of_frame;
  std::vector<int> group_of_shape(shapes_.size());
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    const int frame = shapes_[i].frame;
    int g;
    if (frame >= 0 && group_of_frame.count(frame)) {
      g = group_of_frame[frame];
    } else {
      g = static_cast<int>(groups_.size());
      groups_.push_back({frame, Eigen::Vector3d::Zero(), 0.0, {}});
      if (frame >= 0) group_of_frame[frame] = g;
    }
    groups_[static_cast<std::size_t>(g)].shapes.push_back(static_cast<int>(i));
    group_of_shape[i] = g;
  }
  // Each group's sphere: about the mean of its shapes' origins, holding every bounding sphere.
  for (ShapeGroup& g : groups_) {
    if (g.frame < 0) {  // an obstacle: its own origin, in its own (moving) pose
      g.center.setZero();
      g.radius = shapes_[static_cast<std::size_t>(g.shapes.front())].shape.boundingRadius();
      continue;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int s : g.shapes)
      c += shapes_[static_cast<std::size_t>(s)].placement.translation();
    c /= static_cast<double>(g.shapes.size());
    double r = 0.0;
    for (int s : g.shapes) {
      const auto& shape = shapes_[static_cast<std::size_t>(s)];
      r = std::max(r, (shape.placement.translation() - c).norm() + shape.shape.boundingRadius());
    }
    g.center = c;
    g.radius = r;
  }
  pairs_.clear();
  group_pairs_.clear();
  for (std::size_t ga = 0; ga < groups_.size(); ++ga)
    for (std::size_t gb = ga + 1; gb < groups_.size(); ++gb) {
      const ShapeGroup &A = groups_[ga], &B = groups_[gb];
      if (A.frame < 0 && B.frame < 0) continue;  // obstacle against obstacle
      if (A.frame >= 0 && B.frame >= 0 && excludedFrames(A.frame, B.frame)) continue;
      GroupPair gp{static_cast<int>(ga), static_cast<int>(gb), static_cast<int>(pairs_.size()), 0};
      for (int sa : A.shapes)
        for (int sb : B.shapes) {
          const auto key = ordered(sa, sb);
          if (std::find(excluded_shapes_.begin(), excluded_shapes_.end(), key) !=
              excluded_shapes_.end())
            continue;
          pairs_.push_back({key.first, key.second});
        }
      gp.end = static_cast<int>(pairs_.size());
      if (gp.end > gp.begin) group_pairs_.push_back(gp);
    }
}

std::vector<int> CollisionModel::framesWithShapes() const {
  std::set<int> frames;
  for (const auto& g : shapes_)
    if (g.frame >= 0) frames.insert(g.frame);
  return {frames.begin(), frames.end()};
}

std::vector<std::string> CollisionModel::linksWithoutShapes() const {
  std::vector<bool> has(frame_names_.size(), false);
  for (const auto& g : shapes_)
    if (g.frame >= 0) has[static_cast<std::size_t>(g.frame)] = true;
  std::vector<std::string> out;
  // Frame 0 is the world (or the root link of a fixed-base model): reported like any link.
  for (std::size_t f = 0; f < frame_names_.size(); ++f)
    if (frame_is_body_[f] && !has[f]) out.push_back(frame_names_[f]);
  return out;
}

std::string CollisionModel::summary() const {
  std::ostringstream s;
  s << shapes_.size() << " shapes on " << framesWithShapes().size() << " frames, " << pairs_.size()
    << " pairs checked";
  const auto missing = linksWithoutShapes();
  if (!missing.empty()) {
    s << "; links without shapes:";
    for (const auto& l : missing)
      s << " " << l;
  }
  if (!skipped_.empty()) {
    s << "; skipped <collision> elements:";
    for (const auto& k : skipped_)
      s << " " << k.link << " (" << k.reason << ")";
  }
  return s.str();
}

}  // namespace wbik::collision

namespace wbik {

namespace collision {

Eigen::Isometry3d shapePose(const GeometryObject& g,
                            const std::vector<Eigen::Isometry3d>& frame_poses) {
  if (g.frame < 0) return g.placement;
  return frame_poses[static_cast<std::size_t>(g.frame)] * g.placement;
}

}  // namespace collision
}  // namespace wbik
