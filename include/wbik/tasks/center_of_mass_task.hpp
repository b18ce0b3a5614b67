#pragma once
// The whole-body centre of mass from the links' inertial data, all of it or its horizontal part:
// the quantity a balance controller shifts (Section II.B), here available as a task.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

/// x = (1/M) sum_i m_i c_i over the Body frames (c_i: world centre of mass of link i), restricted
/// to the selected axes; J = (1/M) sum_i m_i J_ci. The command is a world position; error() is
/// x_cmd - x.
class CenterOfMassTask : public VectorTask {
 public:
  /// Throws ModelError if the model's total mass is not positive.
  explicit CenterOfMassTask(const Model& model, Axes axes = Axes());

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;

  double totalMass() const { return total_mass_; }
  /// The full 3-D centre of mass cached by the last update().
  const Eigen::Vector3d& centerOfMass() const { return center_of_mass_; }
  Axes axes() const { return axes_; }

 private:
  Axes axes_;
  std::array<int, 3> rows_;
  double total_mass_;
  std::vector<int> bodies_;           // frames with mass
  std::vector<double> subtree_mass_;  // per joint: mass moved by it
  Eigen::Matrix3Xd subtree_moment_;   // per joint: sum of m_i c_i of the links it moves
  Eigen::Matrix3Xd jacobian_;         // 3 x nv
  Eigen::Vector3d center_of_mass_ = Eigen::Vector3d::Zero();
};

}  // namespace wbik
