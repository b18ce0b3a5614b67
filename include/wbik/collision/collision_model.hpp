#pragma once
// The shapes of a robot and of its world, and the pairs of them that are checked: a separate
// object beside the kinematic Model (as Pinocchio's GeometryModel), built at set-up. Robot shapes
// are fixed to frames; obstacles are shapes in the world whose poses may change between steps.

#include <Eigen/Geometry>
#include <string>
#include <string_view>
#include <vector>

#include "wbik/collision/shape.hpp"
#include "wbik/model.hpp"

namespace wbik::collision {

struct GeometryObject {
  std::string name;
  int frame = -1;  // the frame it is fixed to; -1 for a world obstacle
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  // in the frame (obstacle: world)
  Shape shape = Shape::sphere(0.0);
};

/// A checked pair of shapes (indices into shapes()), first < second.
struct CollisionPair {
  int first = 0, second = 0;
};

/// Shapes that move together (those of one frame, or one obstacle) with a sphere holding them all:
/// the broad phase compares these spheres before any pair distance.
struct ShapeGroup {
  int frame = -1;                                    // -1: an obstacle
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // in the frame (obstacle: its own pose)
  double radius = 0.0;
  std::vector<int> shapes;
};

/// The pairs between two groups: pairs()[begin, end).
struct GroupPair {
  int first_group = 0, second_group = 0;
  int begin = 0, end = 0;
};

/// A URDF <collision> element that gave no shape (a mesh), for the user to replace by a primitive.
struct SkippedGeometry {
  std::string link;
  std::string reason;
};

class CollisionModel {
 public:
  /// No shapes yet; `model` gives the frames and which links are adjacent. The model must outlive
  /// nothing here: names and topology are copied.
  explicit CollisionModel(const Model& model);

  /// A shape fixed to frame `frame` at `placement` in it. Returns its index.
  int addShape(const std::string& name, std::string_view frame, const Shape& shape,
               const Eigen::Isometry3d& placement = Eigen::Isometry3d::Identity());
  /// A world obstacle at `pose`; checked against every robot shape. Returns its index.
  int addObstacle(const std::string& name, const Shape& shape, const Eigen::Isometry3d& pose);
  /// Moves obstacle `shape` (an index returned by addObstacle). No allocation; for the hot loop.
  /// Returns false, and changes nothing, if `shape` is not an obstacle or `pose` is not finite.
  bool setObstaclePose(int shape, const Eigen::Isometry3d& pose);

  /// Leaves out every pair between the shapes of two frames (e.g. from an SRDF file).
  void excludeFramePair(std::string_view frame_a, std::string_view frame_b);
  /// Leaves out one pair of shapes, by name.
  void excludeShapePair(std::string_view shape_a, std::string_view shape_b);

  const std::vector<GeometryObject>& shapes() const { return shapes_; }
  int shapeIndex(std::string_view name) const;
  /// Every pair of shapes on different frames, minus frames adjacent across one joint (or rigidly
  /// joined through fixed joints, whose distance cannot change), minus exclusions; obstacles
  /// against every robot shape. Sorted by group pair.
  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  const std::vector<ShapeGroup>& groups() const { return groups_; }
  const std::vector<GroupPair>& groupPairs() const { return group_pairs_; }
  /// The frames the shapes are fixed to (ascending): what distances read of Data.
  std::vector<int> framesWithShapes() const;

  /// <collision> elements the URDF loader could not use, and links of the model with no shape.
  const std::vector<SkippedGeometry>& skippedGeometry() const { return skipped_; }
  void addSkippedGeometry(SkippedGeometry s) { skipped_.push_back(std::move(s)); }
  std::vector<std::string> linksWithoutShapes() const;
  /// "N shapes on M links, P pairs; links without shapes: ...; skipped: ..." for logs.
  std::string summary() const;

  const std::vector<std::string>& frameNames() const { return frame_names_; }

 private:
  void rebuildPairs();
  bool excludedFrames(int a, int b) const;

  std::vector<std::string> frame_names_;
  std::vector<bool> frame_is_body_;
  std::vector<int>
      frame_body_;  // a rigid-body id per frame: frames moved by the same joint share it
  std::vector<std::pair<int, int>> adjacent_bodies_;  // (parent body, child body) across one joint
  std::vector<std::pair<int, int>> excluded_frames_;
  std::vector<std::pair<int, int>> excluded_shapes_;
  std::vector<GeometryObject> shapes_;
  std::vector<CollisionPair> pairs_;
  std::vector<ShapeGroup> groups_;
  std::vector<GroupPair> group_pairs_;
  std::vector<SkippedGeometry> skipped_;
};

/// World pose of shape i at the forward kinematics in `frame_poses` (Data::frame_pose).
Eigen::Isometry3d shapePose(const GeometryObject& g,
                            const std::vector<Eigen::Isometry3d>& frame_poses);

}  // namespace wbik::collision
