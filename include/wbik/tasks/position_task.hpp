#pragma once
// The position of a point fixed to a frame, in world coordinates or in the coordinates of any
// other frame of the model (Section III: "with respect to the world or robot-base fixed frame").

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

#include "wbik/kinematics.hpp"
#include "wbik/task.hpp"
#include "wbik/tasks/axes.hpp"

namespace wbik {

/// x = p (world) or x = R_r^T (p - p_r) (reference frame r), restricted to the selected axes.
/// The command is a position of the same size; error() is x_cmd - x.
class PositionTask : public VectorTask {
 public:
  /// `frame`: the frame carrying the point ("" = world: a fixed point, seen from a moving
  /// `expressed_in`); `point_in_frame`: the point in that frame's coordinates; `expressed_in`:
  /// the frame whose coordinates x is measured in ("" = world). Unknown names throw ModelError;
  /// a frame expressed in itself or the world in the world (constants) or a non-finite point
  /// throws std::invalid_argument.
  PositionTask(const Model& model, std::string_view frame,
               const Eigen::Vector3d& point_in_frame = Eigen::Vector3d::Zero(),
               std::string_view expressed_in = "", Axes axes = Axes());

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;

  int frame() const { return frame_; }
  /// The frame x is expressed in, -1 for the world.
  int referenceFrame() const { return reference_frame_; }
  const Eigen::Vector3d& pointInFrame() const { return point_; }
  Axes axes() const { return axes_; }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in, Axes axes);

  int frame_;
  int reference_frame_;
  Eigen::Vector3d point_;
  Axes axes_;
  std::array<int, 3> rows_;
  Eigen::Matrix3Xd point_jacobian_;  // world velocity of the point
};

}  // namespace wbik
