#pragma once
// Tasks without kinematics, for testing intervals on their own: a vector command and an axis
// command whose auxiliary frame the test sets.

#include "wbik/task.hpp"

namespace wbik_test {

/// A VectorTask with `command_size` command entries and `dim` rows (default: as many).
class VectorCommandTask : public wbik::VectorTask {
 public:
  explicit VectorCommandTask(int command_size, int dim = -1)
      : VectorTask("vector", dim < 0 ? command_size : dim, command_size) {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
};

/// An AxisTask whose auxiliary rotation (the world directions of its two rows) the test sets.
class AxisCommandTask : public wbik::AxisTask {
 public:
  AxisCommandTask() : AxisTask("axis") {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
  void error(Eigen::Ref<Eigen::VectorXd> error) const override { error.setZero(); }
  void setAuxiliaryRotation(const Eigen::Matrix3d& aux) { aux_ = aux; }
};

}  // namespace wbik_test
