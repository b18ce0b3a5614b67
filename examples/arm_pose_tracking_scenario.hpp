#pragma once
// A 7-DoF arm (the Franka Emika Panda of shared/urdf/panda.urdf) tracks a pose trajectory with
// its tool centre point: a horizontal circle with the gripper pointing straight down. Run twice:
// "exact", a full 6-D PoseTask; and "free", the same task without the rotation about the
// gripper's own axis and with a box interval around the circle, which hands both freedoms to
// the joint-limit cost. Shared by the `arm_pose_tracking` example and its integration test.
//
// The fingers are held out of the IK: no task uses them, and the joint-limit cost would
// otherwise pull them to mid-range (docs/tasks.md, "Coordinates no task uses"). The arm's zero
// points are its usual "ready" posture, so that the cost keeps the elbow up and the wrist
// unwound instead of pulling every joint to the middle of its range.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "wbik/intervals/box_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/urdf.hpp"

namespace wbik::arm_tracking {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kTool = "panda_hand_tcp";

/// The ready posture of the Panda's seven joints: the start and the joint-limit cost's zero
/// points.
inline std::vector<std::pair<std::string, double>> readyPosture() {
  return {{"panda_joint1", 0.0},          {"panda_joint2", -kPi / 4}, {"panda_joint3", 0.0},
          {"panda_joint4", -3 * kPi / 4}, {"panda_joint5", 0.0},      {"panda_joint6", kPi / 2},
          {"panda_joint7", kPi / 4}};
}

/// The Panda with the ready posture as its zero points. Throws ModelError for a file without
/// the Panda's joint names.
inline Model loadArm(const std::string& urdf_path) {
  ModelSpec spec = parseUrdfFile(urdf_path);
  for (const auto& [joint, value] : readyPosture())
    spec.zero_points.emplace_back(joint, value);
  return ModelBuilder(spec).build();
}

struct Settings {
  double radius = 0.1;  // m, of the circle, centred 0.1 m ahead (+x) of the start
  double period = 4.0;  // s per lap
  int laps = 2;
  double dt = 1e-3;  // s, the control period
  /// "free" only: half-sizes of the box around the circle point (m), eq. 10's rate (m^2/s,
  /// alpha = rate * dt) and the speed cap of the command (m/s; 0 keeps the interval's default,
  /// its narrowest width per 0.1 s).
  Eigen::Vector3d box_half_sizes = Eigen::Vector3d(0.02, 0.02, 0.0);
  double box_rate = 0.1;
  double box_max_speed = 0.01;
  /// Start in the ready posture even when the model's zero points are elsewhere (a model loaded
  /// without loadArm()); otherwise the run starts at the zero points.
  bool start_ready = false;
};

/// Figures of one run, measured at each step with a fresh forward kinematics of the new q.
struct Result {
  int steps = 0;
  int failed_steps = 0;
  double max_position_error = 0.0;    // m, |p_tcp - p_command| (the circle point + displacement)
  double max_circle_deviation = 0.0;  // m, |p_tcp - p_circle|: the box's excursion, or the error
  double max_rotation_error = 0.0;    // rad, of the controlled rotation rows
  double max_axis_tilt = 0.0;         // rad, gripper axis from straight down
  double final_free_rotation = 0.0;   // rad, rotation about the gripper axis from the start
  double mean_cost = 0.0;             // joint-limit cost H (eq. 4), averaged over the run
  double min_limit_margin = 0.0;      // rad, smallest distance of an arm joint to its limit
  double max_command_speed = 0.0;     // m/s, of the box's displacement (0 without the box)
  int velocity_clamped_steps = 0;     // steps in which a joint's velocity bound was active
};

/// Runs the circle; `free_axis`: the second variant (rotation about the gripper axis free and a
/// box interval around the circle point).
inline Result run(const Model& model, bool free_axis, const Settings& settings = {}) {
  TaskSet tasks;
  const Axes rotation_axes = free_axis ? Axes{Axis::X, Axis::Y} : Axes();
  auto& tool =
      tasks.add<PoseTask>(model, kTool, Eigen::Vector3d::Zero(), "", Axes(), rotation_axes);
  BoxInterval* box = nullptr;
  if (free_axis) {
    box = &tasks.attachInterval<BoxInterval>(tool, settings.box_half_sizes, settings.box_rate,
                                             settings.dt);
    if (settings.box_max_speed > 0.0) box->setMaxSpeed(settings.box_max_speed);
  }
  const JointLimitCost cost(model);
  Solver solver(model, tasks, &cost);
  std::vector<std::string> fingers;
  for (const std::string& name : model.dofNames())
    if (name.find("finger") != std::string::npos) fingers.push_back(name);
  solver.setHeldOut(fingers);

  Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  if (settings.start_ready)
    for (const auto& [joint, value] : readyPosture())
      q[model.dofIndex(joint)] = value;
  const int tool_frame = model.frameIndex(kTool);
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d start = data.frame_pose[static_cast<std::size_t>(tool_frame)];
  // Straight down: the start's rotation, whose z axis is -z of the world in the ready posture.
  const Eigen::Vector3d centre = start.translation() + Eigen::Vector3d(settings.radius, 0, 0);
  tool.setRotationReference(start.linear());

  Result result;
  result.min_limit_margin = 1e9;
  const int steps = static_cast<int>(std::lround(settings.laps * settings.period / settings.dt));
  double cost_sum = 0.0;
  for (int k = 1; k <= steps; ++k) {
    const double angle = 2.0 * kPi * k * settings.dt / settings.period;
    const Eigen::Vector3d circle =
        centre + settings.radius * Eigen::Vector3d(-std::cos(angle), std::sin(angle), 0.0);
    tool.setReference(circle);
    const Eigen::Vector3d displacement_before =
        box ? Eigen::Vector3d(box->displacement()) : Eigen::Vector3d::Zero();
    const SolverStatus status = solver.step(data, q, settings.dt);
    if (!status.ok()) {
      ++result.failed_steps;
      continue;
    }
    if (status.velocity_clamped) ++result.velocity_clamped_steps;
    if (box)
      result.max_command_speed =
          std::max(result.max_command_speed,
                   (box->displacement() - displacement_before).norm() / settings.dt);
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d& T = data.frame_pose[static_cast<std::size_t>(tool_frame)];
    const Eigen::Vector3d command = box ? Eigen::Vector3d(circle + box->displacement()) : circle;
    result.max_position_error =
        std::max(result.max_position_error, (T.translation() - command).norm());
    result.max_circle_deviation =
        std::max(result.max_circle_deviation, (T.translation() - circle).norm());
    const Eigen::AngleAxisd rotation_error(
        Eigen::Matrix3d(T.linear().transpose() * start.linear()));
    Eigen::Vector3d e = rotation_error.angle() * rotation_error.axis();
    if (free_axis) e.z() = 0.0;
    result.max_rotation_error = std::max(result.max_rotation_error, e.norm());
    const double tilt = std::acos(std::clamp(-T.linear().col(2).z(), -1.0, 1.0));
    result.max_axis_tilt = std::max(result.max_axis_tilt, tilt);
    const Eigen::Vector3d x = T.linear().col(0), x0 = start.linear().col(0);
    result.final_free_rotation = std::atan2(x0.cross(x).dot(T.linear().col(2)), x0.dot(x));
    cost_sum += cost.value(q);
    for (int i = 0; i < model.nq(); ++i)
      if (!solver.heldOut(i))
        result.min_limit_margin = std::min({result.min_limit_margin, q[i] - model.lowerLimits()[i],
                                            model.upperLimits()[i] - q[i]});
    ++result.steps;
  }
  result.mean_cost = result.steps ? cost_sum / result.steps : 0.0;
  return result;
}

}  // namespace wbik::arm_tracking
