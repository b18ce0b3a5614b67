#pragma once
// A humanoid (PAL Robotics' TALOS, shared/urdf/talos_full_v2.urdf, fixed at its base link) reaches
// forward with both hands while its head camera keeps the midpoint of the hands in the middle of
// its view: two PositionTasks and a LookAtTask whose target is carried by the hands. Shared by the
// `humanoid_reach_gaze` example and its integration test.
//
// The legs and the grippers are held out: no task uses them, and the joint-limit cost would
// otherwise pull them to mid-range (docs/tasks.md, "Coordinates no task uses"); on the real robot
// a balance controller and the grippers' own controller own them.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/solver.hpp"
#include "wbik/task_set.hpp"
#include "wbik/tasks/look_at_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/urdf.hpp"

namespace wbik::reach_gaze {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kLeftHand = "gripper_left_base_link";
constexpr const char* kRightHand = "gripper_right_base_link";
constexpr const char* kCamera = "rgbd_optical_frame";  // optical axis: its z axis

struct Settings {
  /// Each hand moves by this much from the start (the right hand mirrored in y), along a smooth
  /// (1 - cos) / 2 blend over `reach_time`, then holds for `hold_time`.
  Eigen::Vector3d reach = Eigen::Vector3d(0.15, -0.08, 0.15);
  double reach_time = 2.0;  // s
  double hold_time = 1.0;   // s
  double dt = 1e-3;         // s
};

struct Result {
  int steps = 0;
  int failed_steps = 0;
  double start_gaze_angle = 0.0;     // rad, between the optical axis and the hands' midpoint
  double max_gaze_angle_late = 0.0;  // rad, after the first 0.5 s
  double max_hand_error = 0.0;       // m, either hand to its reference, after every step
  double final_hand_error = 0.0;     // m
  double hands_moved = 0.0;          // m, how far the left hand went
  double min_limit_margin = 0.0;     // rad, smallest distance of a driven joint to its limit
  double max_held_motion = 0.0;      // rad, largest change of a held-out coordinate (must be 0)
};

/// Frame indices of the two hands and the camera.
struct Frames {
  std::size_t left, right, camera;
  explicit Frames(const Model& model)
      : left(static_cast<std::size_t>(model.frameIndex(kLeftHand))),
        right(static_cast<std::size_t>(model.frameIndex(kRightHand))),
        camera(static_cast<std::size_t>(model.frameIndex(kCamera))) {}
};

/// The angle between the optical axis and the line of sight to the hands' midpoint, from the
/// frame poses alone.
inline double gazeAngle(const Frames& f, const Data& data) {
  const Eigen::Isometry3d& camera = data.frame_pose[f.camera];
  const Eigen::Vector3d mid =
      0.5 * (data.frame_pose[f.left].translation() + data.frame_pose[f.right].translation());
  const Eigen::Vector3d sight = (mid - camera.translation()).normalized();
  return std::acos(std::clamp(camera.linear().col(2).dot(sight), -1.0, 1.0));
}

inline Result run(const Model& model, const Settings& settings = {}) {
  TaskSet tasks;
  auto& left = tasks.add<PositionTask>(model, kLeftHand);
  auto& right = tasks.add<PositionTask>(model, kRightHand);
  tasks.add<LookAtTask>(model, kCamera, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero(),
                        std::vector<FramePoint>{{kLeftHand}, {kRightHand}});
  const JointLimitCost cost(model);
  Solver solver(model, tasks, &cost);
  std::vector<std::string> held;
  for (const std::string& name : model.dofNames())
    if (name.rfind("leg_", 0) == 0 || name.rfind("gripper_", 0) == 0) held.push_back(name);
  solver.setHeldOut(held);

  const Frames frames(model);
  Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  const Eigen::VectorXd q_start = q;
  forwardKinematics(model, data, q);
  const Eigen::Vector3d left0 = data.frame_pose[frames.left].translation();
  const Eigen::Vector3d right0 = data.frame_pose[frames.right].translation();
  const Eigen::Vector3d mirror(1.0, -1.0, 1.0);

  Result result;
  result.start_gaze_angle = gazeAngle(frames, data);
  result.min_limit_margin = 1e9;
  const int steps =
      static_cast<int>(std::lround((settings.reach_time + settings.hold_time) / settings.dt));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * settings.dt;
    const double blend = 0.5 * (1.0 - std::cos(kPi * std::min(1.0, t / settings.reach_time)));
    const Eigen::Vector3d left_ref = left0 + blend * settings.reach;
    const Eigen::Vector3d right_ref = right0 + blend * settings.reach.cwiseProduct(mirror);
    left.setReference(left_ref);
    right.setReference(right_ref);
    if (!solver.step(data, q, settings.dt).ok()) {
      ++result.failed_steps;
      continue;
    }
    forwardKinematics(model, data, q);
    const Eigen::Vector3d l = data.frame_pose[frames.left].translation();
    const Eigen::Vector3d r = data.frame_pose[frames.right].translation();
    const double hand_error = std::max((l - left_ref).norm(), (r - right_ref).norm());
    result.max_hand_error = std::max(result.max_hand_error, hand_error);
    result.final_hand_error = hand_error;
    result.hands_moved = (l - left0).norm();
    if (t > 0.5)
      result.max_gaze_angle_late = std::max(result.max_gaze_angle_late, gazeAngle(frames, data));
    for (int i = 0; i < model.nq(); ++i) {
      if (solver.heldOut(i)) {
        result.max_held_motion = std::max(result.max_held_motion, std::abs(q[i] - q_start[i]));
      } else if (model.bounded()[static_cast<std::size_t>(i)]) {
        result.min_limit_margin = std::min({result.min_limit_margin, q[i] - model.lowerLimits()[i],
                                            model.upperLimits()[i] - q[i]});
      }
    }
    ++result.steps;
  }
  return result;
}

}  // namespace wbik::reach_gaze
