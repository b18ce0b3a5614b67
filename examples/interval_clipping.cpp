// interval_clipping: runs the box and cone intervals on small stand-alone tasks and prints what
// they do as CSV, the data of Fig. 5 and Fig. 6 redrawn from the implementation's own output
// (scripts/plot_intervals.py turns it into docs/img/fig5_*.png and fig6_*.png).
//
//   interval_clipping > intervals.csv
//
// Columns: figure,series,index,x,y,z. Each row is one point of a series; 2-D figures leave z 0.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <string>

#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
// The figures show single steps of eq. 10-13 in the units of the paper: alpha per step, no cap.
constexpr double kOneStep = 1.0;
constexpr double kUncapped = std::numeric_limits<double>::infinity();

/// A task with a plain 2-D position command; the example sets its reference and reads its command.
class PlanarPointTask : public wbik::VectorTask {
 public:
  PlanarPointTask() : VectorTask("planar point", 2, 2) {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
};

/// A 2-D attitude task whose auxiliary frame follows its command axis, as it does on a robot that
/// tracks the command: rows x and y span the plane of rotations that move the axis.
class AxisTask : public wbik::AxisTask {
 public:
  AxisTask() : wbik::AxisTask("axis") {}
  void update(const wbik::Model&, const wbik::Data&, Eigen::Ref<Eigen::MatrixXd>) override {}
  void error(Eigen::Ref<Eigen::VectorXd> error) const override { error.setZero(); }
  void alignAuxiliaryFrameWith(const Eigen::Vector3d& axis) {
    const Eigen::Vector3d helper =
        std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d y = axis.cross(helper).normalized();
    aux_.row(0) = y.cross(axis).transpose();
    aux_.row(1) = y.transpose();
    aux_.row(2) = axis.transpose();
  }
};

void row(const std::string& figure, const std::string& series, int index,
         const Eigen::Vector3d& p) {
  std::cout << figure << ',' << series << ',' << index << ',' << p.x() << ',' << p.y() << ','
            << p.z() << '\n';
}
void row(const std::string& figure, const std::string& series, int index,
         const Eigen::Vector2d& p) {
  row(figure, series, index, Eigen::Vector3d(p.x(), p.y(), 0.0));
}

/// Fig. 5: from the displacement `start`, the unclipped step `step` of eq. 10 and where the box
/// clips it. The interval gets the gradient that produces exactly that step.
void boxClipping(const std::string& figure, const Eigen::Vector2d& half,
                 const Eigen::Vector2d& start, const Eigen::Vector2d& step) {
  PlanarPointTask task;
  const double alpha = 1.0;
  wbik::BoxInterval box(half, alpha, kOneStep);
  box.setMaxSpeed(kUncapped);  // eq. 10 as drawn in the paper
  box.bind(task);
  task.resetCommand();
  box.apply(-start / alpha);
  row(figure, "box", 0, Eigen::Vector2d(-half.x(), -half.y()));
  row(figure, "box", 1, Eigen::Vector2d(half.x(), -half.y()));
  row(figure, "box", 2, Eigen::Vector2d(half.x(), half.y()));
  row(figure, "box", 3, Eigen::Vector2d(-half.x(), half.y()));
  row(figure, "start", 0, Eigen::Vector2d(box.displacement()));
  row(figure, "unclipped", 0, Eigen::Vector2d(box.displacement() + step));
  task.resetCommand();
  box.apply(-step / alpha);
  row(figure, "clipped", 0, Eigen::Vector2d(box.displacement()));
}

/// Fig. 5 over time: a quadratic cost whose minimum lies outside the box pulls the command; the
/// clipped path slides along an edge into the corner closest to it. With and without the
/// slow-down band, and the unconstrained path for comparison.
void boxPath() {
  const Eigen::Vector2d half(1.0, 0.6), minimum(1.8, 1.4);
  const Eigen::Matrix2d Q = (Eigen::Matrix2d() << 1.0, -0.6, -0.6, 0.8).finished();
  row("fig5_path", "box", 0, Eigen::Vector2d(-half.x(), -half.y()));
  row("fig5_path", "box", 1, Eigen::Vector2d(half.x(), -half.y()));
  row("fig5_path", "box", 2, Eigen::Vector2d(half.x(), half.y()));
  row("fig5_path", "box", 3, Eigen::Vector2d(-half.x(), half.y()));
  row("fig5_path", "minimum", 0, minimum);
  const char* series[] = {"free", "clipped", "clipped_band"};
  for (int variant = 0; variant < 3; ++variant) {
    PlanarPointTask task;
    task.setReference(Eigen::Vector2d(0.0, -0.3));
    const double inf = std::numeric_limits<double>::infinity();
    wbik::BoxInterval box(variant == 0 ? Eigen::Vector2d(inf, inf) : half, 0.15, kOneStep);
    box.setMaxSpeed(kUncapped);
    if (variant == 2) box.setSlowDownBand(0.3);
    box.bind(task);
    task.resetCommand();
    for (int k = 0; k <= 60; ++k) {
      row("fig5_path", series[variant], k, Eigen::Vector2d(task.command() - task.reference()));
      const Eigen::Vector2d gradient = Q * (task.command() - task.reference() - minimum);
      task.resetCommand();
      box.apply(gradient);
    }
  }
}

/// Fig. 6: a command axis on the rim of a 30 degree cone, a step of eq. 11 that leaves the cone,
/// and the clipped axis of eq. 12-13; the rim circle for reference.
void coneClipping() {
  const double max_angle = 30.0 * kPi / 180.0;
  AxisTask task;
  task.setReferenceAxis(Eigen::Vector3d::UnitZ());
  wbik::ConeInterval cone(max_angle, 1.0, kOneStep);
  cone.setMaxSpeed(kUncapped);
  cone.bind(task);
  for (int i = 0; i <= 72; ++i) {
    const double t = 2.0 * kPi * i / 72.0;
    row("fig6_clip", "rim", i,
        Eigen::Vector3d(std::sin(max_angle) * std::cos(t), std::sin(max_angle) * std::sin(t),
                        std::cos(max_angle)));
  }
  // Put the command 20 degrees off the reference, toward +x: a rotation about +y.
  task.alignAuxiliaryFrameWith(cone.commandAxis());
  task.resetCommand();
  cone.apply(Eigen::Vector2d(0.0, -20.0 * kPi / 180.0));
  const Eigen::Vector3d start = cone.commandAxis();
  row("fig6_clip", "reference", 0, task.referenceAxis());
  row("fig6_clip", "start", 0, start);
  // A step about the auxiliary x and y axes that would take the axis outside the cone.
  task.alignAuxiliaryFrameWith(start);
  const Eigen::Vector2d gradient(-0.25, -0.2);
  const Eigen::Matrix3d& aux = task.auxiliaryRotation();
  const Eigen::Vector3d rotation =
      -(gradient.x() * aux.row(0) + gradient.y() * aux.row(1)).transpose();
  const Eigen::Vector3d tangent = rotation.cross(start);  // eq. 11
  row("fig6_clip", "first_order", 0, Eigen::Vector3d(start + tangent));
  row("fig6_clip", "unclipped", 0,
      Eigen::Vector3d(Eigen::AngleAxisd(tangent.norm(), start.cross(tangent).normalized()) *
                      start));
  task.resetCommand();
  cone.apply(gradient);
  row("fig6_clip", "clipped", 0, cone.commandAxis());
}

/// Fig. 6 over time: the cost H = -a . c with c outside the cone turns the command axis, from a
/// start inside the cone, to the rim and along it to the rim point nearest c.
void conePath() {
  const double max_angle = 30.0 * kPi / 180.0;
  const Eigen::Vector3d c = Eigen::Vector3d(1.0, -0.8, 0.2).normalized();
  AxisTask task;
  task.setReferenceAxis(Eigen::Vector3d::UnitZ());
  for (int i = 0; i <= 72; ++i) {
    const double t = 2.0 * kPi * i / 72.0;
    row("fig6_path", "rim", i,
        Eigen::Vector3d(std::sin(max_angle) * std::cos(t), std::sin(max_angle) * std::sin(t),
                        std::cos(max_angle)));
  }
  row("fig6_path", "reference", 0, task.referenceAxis());
  row("fig6_path", "minimum", 0, c);
  const char* series[] = {"free", "clipped"};
  const double alpha = 0.06;
  for (int variant = 0; variant < 2; ++variant) {
    wbik::ConeInterval cone(variant == 0 ? kPi : max_angle, alpha, kOneStep);
    cone.setMaxSpeed(kUncapped);
    cone.bind(task);
    // The start: 20 degrees off the reference, toward -x (a rotation about -y).
    task.alignAuxiliaryFrameWith(cone.commandAxis());
    task.resetCommand();
    cone.apply(Eigen::Vector2d(0.0, 20.0 * kPi / 180.0 / alpha));
    for (int k = 0; k <= 60; ++k) {
      row("fig6_path", series[variant], k, cone.commandAxis());
      const Eigen::Vector3d a = cone.commandAxis();
      task.alignAuxiliaryFrameWith(a);
      const Eigen::Vector3d world_gradient = -a.cross(c);  // dH/dw for H = -a . c
      task.resetCommand();
      cone.apply((task.auxiliaryRotation() * world_gradient).head<2>());
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {
    // No options: --help (or anything else) prints the usage instead of the CSV.
    const std::string argument = argv[1];
    const bool help = argc == 2 && (argument == "-h" || argument == "--help");
    (help ? std::cout : std::cerr)
        << "usage: interval_clipping > intervals.csv\n"
           "  Prints the box and cone clipping of Fig. 5 and Fig. 6 as CSV (columns\n"
           "  figure,series,index,x,y,z) for scripts/plot_intervals.py. Takes no options.\n";
    return help ? 0 : 2;
  }
  std::cout << std::setprecision(10) << "figure,series,index,x,y,z\n";
  // Upper diagram of Fig. 5: only the y limit is exceeded.
  boxClipping("fig5_single", Eigen::Vector2d(1.0, 0.6), Eigen::Vector2d(0.45, 0.3),
              Eigen::Vector2d(0.3, 0.5));
  // Lower diagram: both limits are exceeded, the clipped vector ends in the corner.
  boxClipping("fig5_double", Eigen::Vector2d(1.0, 0.6), Eigen::Vector2d(0.55, 0.25),
              Eigen::Vector2d(0.65, 0.55));
  boxPath();
  coneClipping();
  conePath();
  return 0;
}
