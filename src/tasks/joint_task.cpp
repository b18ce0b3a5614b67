#include "wbik/tasks/joint_task.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/task.hpp"

namespace wbik {

bool JointTask::columnsWritten(const Model&, std::vector<int>& columns) const {
  columns.insert(columns.end(), columns_.begin(), columns_.end());
  return true;
}

std::vector<std::string> JointTask::scalarCoordinateNames(const Model& model) {
  std::vector<std::string> names;
  for (int i = 0; i < model.nq(); ++i)
    if (model.velocityIndexOfPosition()[static_cast<std::size_t>(i)] >= 0)
      names.push_back(model.dofNames()[static_cast<std::size_t>(i)]);
  return names;
}

std::string JointTask::makeName(const std::vector<std::string>& coordinates) {
  std::string name = "joint(";
  for (std::size_t i = 0; i < coordinates.size(); ++i)
    name += (i ? "," : "") + coordinates[i];
  return name + ")";
}

JointTask::JointTask(const Model& model, const std::vector<std::string>& coordinates)
    : VectorTask(makeName(coordinates), static_cast<int>(coordinates.size()),
                 static_cast<int>(coordinates.size())) {
  setModel(model);
  if (coordinates.empty())
    throw std::invalid_argument("JointTask: give at least one joint coordinate");
  for (const std::string& c : coordinates) {
    const int dof = model.dofIndex(c);
    if (std::find(dofs_.begin(), dofs_.end(), dof) != dofs_.end())
      throw std::invalid_argument("task '" + name() + "': coordinate '" + c + "' is listed twice");
    const int column = model.velocityIndexOfPosition()[static_cast<std::size_t>(dof)];
    if (column < 0)
      throw std::invalid_argument("task '" + name() + "': '" + c +
                                  "' is a coordinate of a floating joint; hold its pose with a "
                                  "PoseTask on the base frame");
    dofs_.push_back(dof);
    columns_.push_back(column);
  }
  // Data holds joint positions, not q; the master joint of a coordinate has multiplier 1 and
  // offset 0, a mimic joint is inverted only when no master exists.
  const auto& joint_dofs = model.jointPositionIndices();
  for (int dof : dofs_) {
    int best = -1;
    for (int j = 0; j < model.numJoints(); ++j) {
      const std::size_t u = static_cast<std::size_t>(j);
      if (joint_dofs[u] != dof || model.mimicMultipliers()[u] == 0.0) continue;
      if (best < 0 || (model.mimicMultipliers()[u] == 1.0 && model.mimicOffsets()[u] == 0.0))
        best = j;
    }
    if (best < 0)
      throw std::invalid_argument("task '" + name() + "': coordinate '" +
                                  model.dofNames()[static_cast<std::size_t>(dof)] +
                                  "' drives no joint");
    joints_.push_back(best);
    multipliers_.push_back(model.mimicMultipliers()[static_cast<std::size_t>(best)]);
    offsets_.push_back(model.mimicOffsets()[static_cast<std::size_t>(best)]);
  }
}

void JointTask::update(const Model& /*model*/, const Data& data,
                       Eigen::Ref<Eigen::MatrixXd> jacobian) {
  jacobian.setZero();
  for (int k = 0; k < dim(); ++k) {
    const std::size_t u = static_cast<std::size_t>(k);
    value_[k] = (data.joint_position[joints_[u]] - offsets_[u]) / multipliers_[u];
    jacobian(k, columns_[u]) = 1.0;
  }
}

}  // namespace wbik
