// humanoid_reach_gaze: TALOS reaches forward with both hands while its head camera looks at the
// midpoint between them (examples/humanoid_reach_gaze_scenario.hpp, docs/examples.md).
//
//   humanoid_reach_gaze --model path/to/talos_full_v2.urdf

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

#include "humanoid_reach_gaze_scenario.hpp"

int main(int argc, char** argv) {
  namespace rg = wbik::reach_gaze;
  CLI::App app{"TALOS reaches with both hands and looks at them"};
  std::string model_path;
  rg::Settings settings;
  app.add_option("--model", model_path, "the TALOS URDF (shared/urdf/talos_full_v2.urdf)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--reach-time", settings.reach_time, "seconds to reach")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    const wbik::Model model = wbik::loadUrdfFile(model_path);
    const rg::Result r = rg::run(model, settings);
    if (r.failed_steps > 0) {
      std::fprintf(stderr, "humanoid_reach_gaze: %d steps failed\n", r.failed_steps);
      return 1;
    }
    std::printf("model %s: %d coordinates, legs and grippers held out; %d steps at %.0f Hz\n",
                model.spec().name.c_str(), model.nq(), r.steps, 1.0 / settings.dt);
    std::printf("hands moved %.3f m; hand error max %.2e m, final %.2e m\n", r.hands_moved,
                r.max_hand_error, r.final_hand_error);
    std::printf("gaze at the hands' midpoint: %.3f rad at the start, max %.2e rad after 0.5 s\n",
                r.start_gaze_angle, r.max_gaze_angle_late);
    std::printf("smallest distance of a driven joint to a limit %.3f rad; held-out motion %.1e\n",
                r.min_limit_margin, r.max_held_motion);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "humanoid_reach_gaze: %s\n", e.what());
    return 1;
  }
  return 0;
}
