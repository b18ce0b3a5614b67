#pragma once
// Tasks without kinematics: a vector command and an axis command whose auxiliary frame the test
// sets, for testing intervals on their own, a task that keeps Task::framesRead's default and a
// wrapper that keeps Task::columnsWritten's.

#include <memory>
#include <utility>
#include <vector>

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

/// One row of nothing (zero Jacobian, zero error) that does not override Task::framesRead, so
/// that it may read any frame: a solver that holds it runs full forward kinematics.
class AnyFrameTask : public wbik::Task {
 public:
  AnyFrameTask() : Task("any_frame", 1) {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd> J) override {
    J.setZero();
  }
  void error(Eigen::Ref<Eigen::VectorXd> e) const override { e.setZero(); }
  bool referenceIsValid() const override { return true; }
  void resetCommand() override {}
};

/// Another task in every respect but Task::columnsWritten, whose default it keeps: a solver that
/// holds it packs every active column.
class AnyColumnsTask : public wbik::Task {
 public:
  explicit AnyColumnsTask(std::unique_ptr<wbik::Task> inner)
      : Task(inner->name(), inner->dim()), inner_(std::move(inner)) {}
  void update(const wbik::Model& model, const wbik::Data& data,
              Eigen::Ref<Eigen::MatrixXd> J) override {
    inner_->update(model, data, J);
  }
  void error(Eigen::Ref<Eigen::VectorXd> e) const override { inner_->error(e); }
  void rowSoftness(Eigen::Ref<Eigen::VectorXd> s) const override { inner_->rowSoftness(s); }
  bool framesRead(std::vector<int>& frames) const override { return inner_->framesRead(frames); }
  bool referenceIsValid() const override { return inner_->referenceIsValid(); }
  void resetCommand() override { inner_->resetCommand(); }
  void rollback() override { inner_->rollback(); }
  wbik::Task& inner() { return *inner_; }

 private:
  std::unique_ptr<wbik::Task> inner_;
};

}  // namespace wbik_test
