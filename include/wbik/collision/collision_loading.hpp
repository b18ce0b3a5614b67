#pragma once
// Collision shapes from a URDF file's <collision> primitives (sphere, box, cylinder), and
// exclusions from an SRDF file's <disable_collisions>. Meshes cannot be used: each one is listed
// in CollisionModel::skippedGeometry(), for the user to replace by a primitive with addShape().
// Every failure is a ModelError naming the file and the element.

#include <string>

#include "wbik/collision/collision_model.hpp"
#include "wbik/model.hpp"

namespace wbik::collision {

/// The <collision> primitives of the URDF `model` was loaded from, fixed to its link frames.
CollisionModel loadUrdfCollisionFile(const Model& model, const std::string& urdf_path);
CollisionModel loadUrdfCollisionString(const Model& model, const std::string& urdf_xml);

/// Excludes every <disable_collisions link1=".." link2=".."/> pair of an SRDF file.
void applySrdfFile(CollisionModel& collision, const std::string& srdf_path);
void applySrdfString(CollisionModel& collision, const std::string& srdf_xml);

}  // namespace wbik::collision
