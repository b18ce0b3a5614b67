#pragma once
// The displacement cone of Fig. 6 for the 2-D attitude task (eq. 8): the commanded axis a_cmd
// may move on the unit sphere within the angle phi_max of the reference axis a_ref. The cost
// gradient about the auxiliary x and y axes turns a_cmd (eq. 11); an axis that leaves the cone
// is put back on its rim (eq. 12-13). Both updates are exact rotations, so a_cmd stays unit.

#include <Eigen/Core>
#include <limits>
#include <stdexcept>
#include <string>

#include "wbik/intervals/displacement_interval.hpp"
#include "wbik/intervals/unit_sphere.hpp"
#include "wbik/task.hpp"

namespace wbik {

class ConeInterval : public DisplacementInterval {
 public:
  /// Half-angle `max_angle` in [0, pi] (0: exact tracking, pi: the whole sphere); alpha of
  /// eq. 11 = rate * dt (`rate` per second, `dt` the control period in s).
  ConeInterval(double max_angle, double rate, double dt);

  /// Throws std::invalid_argument unless `task` is an AxisTask. Starts at a_cmd = a_ref.
  void bind(Task& task) override;

  /// One step of eq. 11-13 with `task_gradient` = (dH/dw_x, dH/dw_y). Follows a moved reference
  /// first. A non-finite gradient, or one with fewer than two entries, moves nothing. Does
  /// nothing before bind(). No allocation.
  void apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) override;

  /// The angle cache needs no undoing: it is keyed by the axes it was measured for.
  void rollback() override;

  /// a_cmd = a_ref again; the task's command is its reference.
  void reset() override;

  double maxAngle() const { return max_angle_; }
  /// Throws std::invalid_argument, keeping the previous cone, unless `max_angle` is in [0, pi].
  /// A narrower cone puts the command axis on its rim at once.
  void setMaxAngle(double max_angle);

  /// a_cmd after the last apply(): the axis the task is driven toward.
  const Eigen::Vector3d& commandAxis() const { return command_; }
  /// The reference axis the command was last related to.
  const Eigen::Vector3d& referenceAxis() const { return reference_; }
  /// Angle between a_cmd and a_ref, in [0, maxAngle()].
  double displacementAngle() const { return unit_sphere::angleBetween(reference_, command_); }

 private:
  /// A moved reference takes the command along by the smallest rotation between the two
  /// references; an undisplaced command stays exactly on the reference.
  void followReference();

  /// Slows steps that open the angle to a_ref (step . a_ref < 0) inside the band at the rim.
  void slowDown(Eigen::Vector3d& step);

  /// Eq. 12-13, exact: an axis outside the cone becomes a_ref rotated by exactly phi_max about
  /// a_rot = a_ref x a_cmd, the point of the rim closest to it. When a_cmd is (nearly) opposite
  /// to a_ref, a_rot has no direction; the side of the previous axis, then that of the motion,
  /// then any side is taken.
  void clip(const Eigen::Vector3d& previous, const Eigen::Vector3d& motion);

  /// The angle between a_ref and a_cmd, measured once per pair of axes: the clip of one step and
  /// the slow-down of the next ask for the same one.
  double angleToReference();

  AxisTask* task_ = nullptr;
  double max_angle_ = 0.0, sin_max_angle_ = 0.0, cos_max_angle_ = 1.0;
  double angle_ = 0.0;
  Eigen::Vector3d angle_command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d angle_reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d command_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d previous_reference_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d previous_command_ = Eigen::Vector3d::UnitZ();
};

}  // namespace wbik
