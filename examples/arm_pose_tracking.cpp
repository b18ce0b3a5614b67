// arm_pose_tracking: the Panda's tool centre point follows a horizontal circle with the gripper
// pointing down, first as an exact 6-D pose, then with the gripper free about its own axis and a
// box interval around the circle (examples/arm_pose_tracking_scenario.hpp, docs/examples.md).
//
//   arm_pose_tracking --model path/to/panda.urdf [--radius 0.1] [--period 4] [--laps 2]

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "arm_pose_tracking_scenario.hpp"

int main(int argc, char** argv) {
  namespace arm = wbik::arm_tracking;
  CLI::App app{"The Panda's gripper tracks a circle: exact pose, then free about its axis"};
  std::string model_path;
  arm::Settings settings;
  app.add_option("--model", model_path, "the Panda URDF (shared/urdf/panda.urdf)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--radius", settings.radius, "circle radius [m]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.3));
  app.add_option("--period", settings.period, "seconds per lap")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--laps", settings.laps, "number of laps")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);

  try {
    const wbik::Model model = arm::loadArm(model_path);
    std::printf(
        "model %s: %d coordinates; tool frame %s; circle r = %.3f m, %.1f s per lap, "
        "%d laps at %.0f Hz\n",
        model.spec().name.c_str(), model.nq(), arm::kTool, settings.radius, settings.period,
        settings.laps, 1.0 / settings.dt);
    // After each step, with a fresh forward kinematics of the new q: the largest position and
    // rotation errors to the command (the rows the task controls), the largest distance from the
    // circle point, the gripper axis's tilt from straight down, its final turn about its own
    // axis, the mean joint-limit cost and the smallest distance of an arm joint to a limit.
    std::printf("%-5s %11s %11s %11s %11s %10s %8s %10s\n", "case", "pos err [m]", "rot err [r]",
                "circle [mm]", "tilt [rad]", "spin [deg]", "mean H", "margin [r]");
    for (bool free_axis : {false, true}) {
      const arm::Result r = arm::run(model, free_axis, settings);
      if (r.failed_steps > 0) {
        std::fprintf(stderr, "arm_pose_tracking: %d steps failed\n", r.failed_steps);
        return 1;
      }
      std::printf("%-5s %11.2e %11.2e %11.2f %11.2e %10.2f %8.4f %10.3f\n",
                  free_axis ? "free" : "exact", r.max_position_error, r.max_rotation_error,
                  1e3 * r.max_circle_deviation, r.max_axis_tilt,
                  r.final_free_rotation * 180.0 / arm::kPi, r.mean_cost, r.min_limit_margin);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arm_pose_tracking: %s\n", e.what());
    return 1;
  }
  return 0;
}
