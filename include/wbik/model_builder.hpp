#pragma once
// Turns a ModelSpec (URDF-like links and joints) into an immutable Model, validating everything.

#include <string>

#include "wbik/model.hpp"
#include "wbik/model_spec.hpp"

namespace wbik {

class ModelBuilder {
 public:
  ModelBuilder() = default;
  explicit ModelBuilder(ModelSpec spec) : spec_(std::move(spec)) {}
  /// Starts from the description `model` was built from, e.g. to add frames to a loaded URDF.
  explicit ModelBuilder(const Model& model) : spec_(model.spec()) {}

  ModelBuilder& addLink(LinkSpec link);
  ModelBuilder& addJoint(JointSpec joint);
  /// A named frame rigidly attached to `parent` (a link or another frame), e.g. a hand tip.
  ModelBuilder& addFrame(std::string name, std::string parent,
                         const Eigen::Isometry3d& placement = Eigen::Isometry3d::Identity());
  /// Overrides the joint-limit cost's zero point of one coordinate (must lie inside its limits).
  ModelBuilder& setZeroPoint(std::string dof_name, double q0);
  /// Replaces the position limits of a revolute or prismatic joint.
  ModelBuilder& setPositionLimits(const std::string& joint_name, double lower, double upper);

  const ModelSpec& spec() const { return spec_; }

  /// Validates and builds. Throws ModelError naming the offending element.
  Model build() const;

 private:
  ModelSpec spec_;
};

}  // namespace wbik
