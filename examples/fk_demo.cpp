// fk_demo: loads the 21-DoF ASIMO-like model, puts it in its natural standing posture (the bottle
// in the left hand and the glass in the right, both upright in front of the body; docs/model.md)
// and prints the world pose of the hands, the bottle tip and the glass orifice. Any other URDF:
// the world pose of every frame at the model's zero points (the middle of each joint's range).
//
//   fk_demo [model.urdf]      (default: asimo21.urdf in the bundled models directory)

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <string>
#include <utility>

#include "wbik/data.hpp"
#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model.hpp"
#include "wbik/urdf.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;

// The standing posture of docs/model.md; coordinates not listed are zero. The upper arms hang,
// the elbows are bent by 90 deg so that the forearms are horizontal (which makes the bottle and
// the glass upright), and the shoulders turn the forearms inwards until the hands are 0.1 m apart.
constexpr std::pair<const char*, double> kStandingPosture[] = {
    {"l_shoulder_yaw", -0.56},
    {"l_elbow", -kPi / 2},  //
    {"r_shoulder_yaw", 0.56},
    {"r_elbow", -kPi / 2},
};

void printUsage(std::ostream& out) {
  out << "usage: fk_demo [model.urdf]\n"
         "  Forward kinematics of the ASIMO-like model in its standing posture; of any other\n"
         "  model, every frame's world pose at the zero points (mid-range).\n"
         "  Default model: "
      << WBIK_MODELS_DIR << "/asimo21.urdf\n";
}

// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll), the URDF convention.
Eigen::Vector3d rollPitchYaw(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

// Round-off such as -1e-17 would print as "-0.000".
double tidy(double v) {
  return std::abs(v) < 1e-9 ? 0.0 : v;
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

void printPose(const std::string& name, const Eigen::Isometry3d& pose, int width = 14) {
  const Eigen::Vector3d p = pose.translation().unaryExpr(&tidy);
  const Eigen::Vector3d rpy = (rollPitchYaw(pose.linear()) * kDeg).unaryExpr(&tidy);
  const Eigen::Vector3d z = pose.linear().col(2).unaryExpr(&tidy);
  std::cout << "  " << std::left << std::setw(width) << name << std::right << std::fixed
            << std::setprecision(3) << "position [m] (" << std::setw(6) << p.x() << ", "
            << std::setw(6) << p.y() << ", " << std::setw(6) << p.z() << ")   rpy [deg] ("
            << std::setprecision(1) << std::setw(6) << rpy.x() << ", " << std::setw(6) << rpy.y()
            << ", " << std::setw(6) << rpy.z() << ")   z axis (" << std::setprecision(3)
            << std::setw(6) << z.x() << ", " << std::setw(6) << z.y() << ", " << std::setw(6)
            << z.z() << ")\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
    const bool help =
        argc == 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0);
    printUsage(help ? std::cout : std::cerr);
    return help ? 0 : 1;
  }
  const std::string path = argc == 2 ? argv[1] : std::string(WBIK_MODELS_DIR) + "/asimo21.urdf";

  wbik::Model model;
  try {
    model = wbik::loadUrdfFile(path);
  } catch (const wbik::ModelError& e) {
    std::cerr << "fk_demo: cannot load the model: " << e.what() << '\n';
    return 1;
  }

  // The ASIMO demo needs these names; any other model gets every frame at its zero points.
  bool asimo_like = model.hasFrame("l_hand_ref") && model.hasFrame("r_hand_ref") &&
                    model.hasFrame("bottle_tip") && model.hasFrame("glass_orifice");
  for (const auto& posture : kStandingPosture)
    asimo_like = asimo_like && model.hasDof(posture.first);
  if (!asimo_like) {
    wbik::Data data(model);
    wbik::forwardKinematics(model, data, model.zeroPoints());
    std::cout << "model " << model.spec().name << " (" << path << "): " << model.nq() << " DoF, "
              << model.numFrames() << " frames, " << std::fixed << std::setprecision(1)
              << model.totalMass() << " kg\n"
              << "world poses at the zero points (wbik-info lists joints, limits and masses):\n";
    int width = 14;
    for (const wbik::Frame& frame : model.frames())
      width = std::max(width, static_cast<int>(frame.name.size()) + 1);
    for (int f = 0; f < model.numFrames(); ++f)
      printPose(model.frame(f).name, data.frame_pose[static_cast<std::size_t>(f)], width);
    return 0;
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (const auto& [dof, value] : kStandingPosture)
    q[model.dofIndex(dof)] = value;
  const std::size_t l_hand = static_cast<std::size_t>(model.frameIndex("l_hand_ref"));
  const std::size_t r_hand = static_cast<std::size_t>(model.frameIndex("r_hand_ref"));
  const std::size_t bottle = static_cast<std::size_t>(model.frameIndex("bottle_tip"));
  const std::size_t glass = static_cast<std::size_t>(model.frameIndex("glass_orifice"));

  wbik::Data data(model);
  wbik::forwardKinematics(model, data, q);

  std::cout << "model " << model.spec().name << " (" << path << "): " << model.nq() << " DoF, "
            << model.numFrames() << " frames, " << std::fixed << std::setprecision(1)
            << model.totalMass() << " kg\n"
            << "standing posture (all other coordinates 0):";
  for (const auto& [dof, value] : kStandingPosture)
    std::cout << ' ' << dof << '=' << std::setprecision(3) << value;
  std::cout << "\nworld poses:\n";
  printPose("l_hand_ref", data.frame_pose[l_hand]);
  printPose("r_hand_ref", data.frame_pose[r_hand]);
  printPose("bottle_tip", data.frame_pose[bottle]);
  printPose("glass_orifice", data.frame_pose[glass]);

  // The quantities the pouring task controls (paper, Section V).
  const Eigen::Isometry3d& bottle_pose = data.frame_pose[bottle];
  const Eigen::Isometry3d& glass_pose = data.frame_pose[glass];
  const Eigen::Vector3d relative_mm =
      (1000.0 * (bottle_pose.translation() - glass_pose.translation())).unaryExpr(&tidy);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::cout << std::setprecision(1) << "bottle tip relative to the glass orifice [mm]: ("
            << relative_mm.x() << ", " << relative_mm.y() << ", " << relative_mm.z() << ")\n"
            << "bottle inclination to the vertical [deg]: "
            << kDeg * angleBetween(bottle_pose.linear().col(2), up) << '\n'
            << "glass axis tilt from the vertical [deg]: "
            << kDeg * angleBetween(glass_pose.linear().col(2), up) << '\n';
  return 0;
}
