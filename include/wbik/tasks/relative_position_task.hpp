#pragma once
// The difference between points on two frames (Section III.A), e.g. bottle tip minus glass
// orifice: bimanual tasks specified without closing the kinematic chain by constraints.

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

/// x_diff = R_f^T (x_b - x_g) (eq. 5, projected into frame f; f = world: R_f = I), restricted
/// to the selected axes. The command is a difference vector; error() is x_cmd - x_diff.
class RelativePositionTask : public VectorTask {
 public:
  /// Point `point_b` on `frame_b` minus point `point_g` on `frame_g` (points in their frames'
  /// coordinates), projected into `projected_in` ("" = world; either effector or any other
  /// frame). Either point frame may be "" (the world: a fixed point). Unknown names throw
  /// ModelError; non-finite points, or two world points, throw std::invalid_argument.
  RelativePositionTask(const Model& model, std::string_view frame_b, const Eigen::Vector3d& point_b,
                       std::string_view frame_g, const Eigen::Vector3d& point_g,
                       std::string_view projected_in = "", Axes axes = Axes());
  /// The two frames' origins.
  RelativePositionTask(const Model& model, std::string_view frame_b, std::string_view frame_g,
                       std::string_view projected_in = "", Axes axes = Axes());

  void update(const Model& model, const Data& data, Eigen::Ref<Eigen::MatrixXd> jacobian) override;
  bool framesRead(std::vector<int>& frames) const override;
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override;

  int frameB() const { return frame_b_; }
  int frameG() const { return frame_g_; }
  /// The projection frame, -1 for the world.
  int projectionFrame() const { return projection_frame_; }
  const Eigen::Vector3d& pointB() const { return point_b_; }
  const Eigen::Vector3d& pointG() const { return point_g_; }
  Axes axes() const { return axes_; }

 private:
  static std::string makeName(std::string_view frame_b, std::string_view frame_g,
                              std::string_view projected_in, Axes axes);

  int frame_b_, frame_g_;
  int projection_frame_;
  Eigen::Vector3d point_b_, point_g_;
  Axes axes_;
  std::array<int, 3> rows_;
  SplitPaths paths_;                 // of frame b and frame g
  JointPath projection_path_;        // of the projection frame (empty for the world)
  Eigen::Matrix3Xd world_jacobian_;  // J_b - J_g in world coordinates
};

}  // namespace wbik
