// The pouring example of the paper's Section V: runs the four interval cases (or one, or a custom
// one) and prints what the paper's Fig. 9 and text claim: the peak joint-limit cost per case and
// its ratio to the fully constrained case 1, with the tracking quality of every case.

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pouring_scenario.hpp"

namespace {

using namespace wbik::pouring;

struct Arguments {
  std::string model = std::string(WBIK_MODELS_DIR) + "/asimo21.urdf";
  std::optional<int> single_case;
  std::optional<Intervals> custom;
  std::string csv_dir, summary_json, trajectory;
  bool sensitivity = false;
  Settings settings;
};

const char* kUsage =
    "usage: pouring [options]\n"
    "Runs the bottle-pouring scenario of Gienger et al., Section V, on models/asimo21.urdf and\n"
    "prints per case the peak joint-limit cost, its ratio to case 1 and the tracking errors.\n"
    "\n"
    "  --case N            run only case N (1: no intervals, 2: +-15 deg glass cone,\n"
    "                      3: + +-20 mm horizontally, 4: + +-40 mm vertically)\n"
    "  --cone-deg X --xy-mm Y --z-mm Z\n"
    "                      run one custom case with these interval half-sizes (0 = exact)\n"
    "  --dt S              control period in seconds (default 0.002)\n"
    "  --duration S        length of the run in seconds (default 10)\n"
    "  --csv DIR           write DIR/case<N>.csv (time series) and DIR/case<N>_joints.csv\n"
    "                      (world positions of every joint origin) per case\n"
    "  --summary-json FILE write the per-case figures as JSON\n"
    "  --trajectory FILE   write the cases run (all four, or the one of --case) as a trajectory\n"
    "                      file for the viewer (viewer/index.html, docs/viewer.md)\n"
    "  --sensitivity       print the case-4 ratio under the main model and step-width choices\n"
    "  --model FILE        another URDF with the same joint and frame names\n"
    "  --help              this text\n";

[[noreturn]] void usageError(const std::string& message) {
  std::cerr << "pouring: " << message << "\n(see pouring --help)\n";
  std::exit(2);
}

double number(const std::string& flag, const char* text) {
  if (!text) usageError(flag + " needs a value");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    usageError(flag + ": '" + text + "' is not a number");
  return v;
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  Intervals custom;
  bool has_custom = false;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    const char* next = i + 1 < argc ? argv[i + 1] : nullptr;
    auto value = [&] {
      ++i;
      return number(f, next);
    };
    auto text = [&] {
      if (!next) usageError(f + " needs a value");
      ++i;
      return std::string(next);
    };
    if (f == "--help" || f == "-h") {
      std::cout << kUsage;
      std::exit(0);
    } else if (f == "--case") {
      const double n = value();
      if (n != 1 && n != 2 && n != 3 && n != 4) usageError("--case must be 1, 2, 3 or 4");
      a.single_case = static_cast<int>(n);
    } else if (f == "--cone-deg" || f == "--xy-mm" || f == "--z-mm") {
      const double v = value();
      if (v < 0.0) usageError(f + " must be >= 0");
      if (f == "--cone-deg" && v > 180.0) usageError("--cone-deg must be at most 180");
      (f == "--cone-deg" ? custom.cone_deg : f == "--xy-mm" ? custom.xy_mm : custom.z_mm) = v;
      has_custom = true;
    } else if (f == "--dt") {
      a.settings.dt = value();
      if (!(a.settings.dt > 0.0 && a.settings.dt <= 0.05)) usageError("--dt must be in (0, 0.05]");
    } else if (f == "--duration") {
      a.settings.duration = value();
      if (!(a.settings.duration > 0.0 && a.settings.duration <= 600.0))
        usageError("--duration must be in (0, 600]");
    } else if (f == "--csv") {
      a.csv_dir = text();
    } else if (f == "--summary-json") {
      a.summary_json = text();
    } else if (f == "--trajectory") {
      a.trajectory = text();
    } else if (f == "--sensitivity") {
      a.sensitivity = true;
    } else if (f == "--model") {
      a.model = text();
    } else {
      usageError("unknown option '" + f + "'");
    }
  }
  if (has_custom && a.single_case) usageError("--case and a custom interval exclude each other");
  if (has_custom) a.custom = custom;
  return a;
}

void writeCsv(const std::string& dir, int index, const wbik::Model& model,
              const std::vector<Sample>& samples) {
  const std::string base = dir + "/case" + std::to_string(index);
  std::ofstream ts(base + ".csv"), joints(base + "_joints.csv");
  if (!ts || !joints) {
    std::cerr << "pouring: cannot write '" << base << ".csv'\n";
    std::exit(2);
  }
  ts << "t,phi_ref_deg,phi_deg,cost,glass_x,glass_y,glass_z,bottle_x,bottle_y,bottle_z,"
        "rel_x,rel_y,rel_z,disp_x,disp_y,disp_z,cone_angle_deg,glass_axis_x,glass_axis_y,"
        "glass_axis_z,bottle_axis_x,bottle_axis_y,bottle_axis_z";
  for (const std::string& n : model.dofNames())
    ts << ",q_" << n;
  ts << "\n";
  joints << "t";
  for (const std::string& n : model.jointNames())
    joints << "," << n << "_x," << n << "_y," << n << "_z";
  joints << "\n";
  for (const Sample& s : samples) {
    ts << s.t << "," << s.phi_ref / kDeg << "," << s.phi / kDeg << "," << s.cost;
    for (const Eigen::Vector3d* v : {&s.glass, &s.bottle, &s.relative, &s.displacement})
      ts << "," << v->x() << "," << v->y() << "," << v->z();
    ts << "," << s.cone_angle_deg;
    for (const Eigen::Vector3d* v : {&s.glass_axis, &s.bottle_axis})
      ts << "," << v->x() << "," << v->y() << "," << v->z();
    for (Eigen::Index i = 0; i < s.q.size(); ++i)
      ts << "," << s.q[i];
    ts << "\n";
    joints << s.t;
    for (const Eigen::Vector3d& p : s.joint_origins)
      joints << "," << p.x() << "," << p.y() << "," << p.z();
    joints << "\n";
  }
}

std::string json(const wbik::Model& model, const std::vector<std::pair<int, CaseResult>>& results,
                 double reference_peak) {
  std::ostringstream o;
  o.precision(10);
  auto vector = [&o](const Eigen::Vector3d& v) {
    o << "[" << v.x() << "," << v.y() << "," << v.z() << "]";
  };
  o << "{\"cases\":[";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const CaseResult& r = results[i].second;
    const std::string closest =
        r.closest_limit_coordinate < 0
            ? ""
            : model.dofNames()[static_cast<std::size_t>(r.closest_limit_coordinate)];
    o << (i ? "," : "") << "{\"case\":" << results[i].first << ",\"peak_cost\":" << r.peak_cost
      << ",\"peak_cost_time\":" << r.peak_cost_time
      << ",\"peak_cost_ratio\":" << r.peak_cost / reference_peak
      << ",\"max_relpos_error_mm\":" << r.max_relpos_error_mm
      << ",\"max_inclination_error_deg\":" << r.max_inclination_error_deg
      << ",\"max_glass_axis_error_deg\":" << r.max_glass_axis_error_deg
      << ",\"max_interval_violation\":" << r.max_interval_violation
      << ",\"joint_limit_violations\":" << r.joint_limit_violations
      << ",\"min_limit_distance\":" << r.min_limit_distance << ",\"closest_limit_coordinate\":\""
      << closest << "\""
      << ",\"closest_limit_time\":" << r.closest_limit_time
      << ",\"max_joint_accel_rad_s2\":" << r.max_joint_accel
      << ",\"max_glass_tilt_deg\":" << r.max_glass_tilt_deg << ",\"max_box_use\":";
    vector(r.max_box_use);
    o << ",\"glass_travel_mm\":";
    vector(r.glass_travel_mm);
    o << ",\"glass_height_min\":" << r.glass_height_min
      << ",\"glass_height_max\":" << r.glass_height_max << "}";
  }
  o << "]}\n";
  return o.str();
}

void printTable(const std::vector<std::pair<int, CaseResult>>& results, double reference_peak) {
  std::printf(
      "case  cone  xy    z     peak cost  ratio   relpos err  incl err  glass err  interval  "
      "limit    max|qdd|   glass tilt\n"
      "      [deg] [mm]  [mm]             to 1    [mm]        [deg]     [deg]      viol.     "
      "dist.    [rad/s^2]  [deg]\n");
  for (const auto& [index, r] : results)
    std::printf(
        "%-5d %-5.0f %-5.0f %-5.0f %-10.4f %-7.3f %-11.4f %-9.4f %-10.4f %-9.2g %-8.4f %-10.2f "
        "%.1f\n",
        index, r.intervals.cone_deg, r.intervals.xy_mm, r.intervals.z_mm, r.peak_cost,
        r.peak_cost / reference_peak, r.max_relpos_error_mm, r.max_inclination_error_deg,
        r.max_glass_axis_error_deg, r.max_interval_violation, r.min_limit_distance,
        r.max_joint_accel, r.max_glass_tilt_deg);
}

void sensitivity(const Arguments& a) {
  std::printf("%-34s %s\n", "variant", "case 4 peak / case 1 peak");
  for (const SensitivityVariant& v : sensitivityVariants(a.settings))
    std::printf("%-34s %.3f\n", v.name.c_str(), caseFourRatio(a.model, v));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string caseDescription(int index, const Intervals& i) {
  if (index == 1) return "case 1: no intervals (exact tracking)";
  std::ostringstream o;
  o << (index == 0 ? "custom case" : "case " + std::to_string(index)) << ": +-" << i.cone_deg
    << " deg glass cone, +-" << i.xy_mm << " mm horizontally, +-" << i.z_mm << " mm vertically";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments a = parse(argc, argv);
  try {
    if (a.sensitivity) {
      sensitivity(a);
      return 0;
    }
    const wbik::Model model = makeModel(a.model);
    std::vector<std::pair<int, Intervals>> cases;
    const auto paper = paperCases();
    if (a.custom) {
      cases.emplace_back(0, *a.custom);
    } else {
      for (int i = 0; i < 4; ++i)
        if (!a.single_case || *a.single_case == i + 1)
          cases.emplace_back(i + 1, paper[static_cast<std::size_t>(i)]);
    }
    if (!a.csv_dir.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(a.csv_dir, ec);
      if (ec) {
        std::cerr << "pouring: cannot create '" << a.csv_dir << "': " << ec.message() << "\n";
        return 2;
      }
    }
    // Ratios are always to case 1, which is run (without logging) when not among the cases.
    double reference_peak = 0.0;
    std::vector<std::pair<int, CaseResult>> results;
    // One recorder per case, kept in a list that never moves them (each refers to the model).
    std::vector<std::unique_ptr<wbik::TrajectoryRecorder>> recordings;
    const std::string urdf = a.trajectory.empty() ? std::string() : readFile(a.model);
    for (const auto& [index, intervals] : cases) {
      std::vector<Sample> log;
      wbik::TrajectoryRecorder* recording = nullptr;
      if (!a.trajectory.empty()) {
        recordings.push_back(std::make_unique<wbik::TrajectoryRecorder>(
            model, index == 0 ? "custom" : "case " + std::to_string(index)));
        recording = recordings.back().get();
        recording->setUrdfText(urdf);
        recording->setDescription(caseDescription(index, intervals));
      }
      const CaseResult r =
          run(model, intervals, a.settings, a.csv_dir.empty() ? nullptr : &log, 10, recording);
      if (index == 1) reference_peak = r.peak_cost;
      if (!a.csv_dir.empty()) writeCsv(a.csv_dir, index, model, log);
      results.emplace_back(index, r);
    }
    if (reference_peak == 0.0) reference_peak = run(model, paper[0], a.settings).peak_cost;
    printTable(results, reference_peak);
    if (!a.summary_json.empty()) {
      std::ofstream out(a.summary_json);
      if (!out) {
        std::cerr << "pouring: cannot write '" << a.summary_json << "'\n";
        return 2;
      }
      out << json(model, results, reference_peak);
    }
    if (!a.trajectory.empty()) {
      std::vector<const wbik::TrajectoryRecorder*> list;
      for (const auto& r : recordings)
        list.push_back(r.get());
      wbik::TrajectoryRecorder::writeFile(a.trajectory, list);
    }
    for (const auto& [index, r] : results)
      if (!r.finite || r.failed_steps > 0) return 1;
  } catch (const std::exception& e) {
    std::cerr << "pouring: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
