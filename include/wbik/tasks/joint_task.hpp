#pragma once
// Joint coordinates as a task: a posture to hold or reach, for some coordinates or all of them.

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/task.hpp"

namespace wbik {

/// x = (q_i1, ..., q_ik) for the chosen coordinates; J is the matching rows of the identity.
/// The command is a vector of coordinate values; error() is x_cmd - x.
class JointTask : public VectorTask {
 public:
  /// The coordinates by name (Model::dofNames()), in the order given. Unknown names throw
  /// ModelError with suggestions; an empty list, a repeated name or a floating joint's coordinate
  /// (its pose is a frame's: use a PoseTask) throws std::invalid_argument.
  JointTask(const Model& model, const std::vector<std::string>& coordinates);
  /// Every coordinate of the model but those of floating joints, in the model's order: a
  /// whole-body posture.
  explicit JointTask(const Model& model) : JointTask(model, scalarCoordinateNames(model)) {}

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  /// Reads only the joint positions.
  bool framesRead(std::vector<int>&) const override { return true; }
  /// Row i has its only entry in column coordinates()[i].
  bool columnsWritten(const Model&, std::vector<int>& columns) const override;

  /// The position coordinate (index into q) of each row.
  const std::vector<int>& coordinates() const { return dofs_; }
  /// The velocity coordinate (Jacobian column) of each row.
  const std::vector<int>& columns() const { return columns_; }

  /// The names of the coordinates that are not a floating joint's.
  static std::vector<std::string> scalarCoordinateNames(const Model& model);

 private:
  static std::string makeName(const std::vector<std::string>& coordinates);

  std::vector<int> dofs_, columns_;
  // The elementary joint whose position is multiplier * q + offset, read back as q.
  std::vector<int> joints_;
  std::vector<double> multipliers_, offsets_;
};

}  // namespace wbik
