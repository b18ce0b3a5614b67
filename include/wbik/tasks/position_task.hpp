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
  bool framesRead(std::vector<int>& frames) const override {
    frames.insert(frames.end(), {frame_, reference_frame_});
    return true;
  }
  bool columnsWritten(const Model& model, std::vector<int>& columns) const override {
    return columnsOfFramesRead(model, columns);
  }

  int frame() const { return frame_; }
  /// The frame x is expressed in, -1 for the world.
  int referenceFrame() const { return reference_frame_; }
  const Eigen::Vector3d& pointInFrame() const { return point_; }
  Axes axes() const { return axes_; }

 private:
  static std::string makeName(std::string_view frame, std::string_view expressed_in, Axes axes) {
    std::string name = "position(" + std::string(frame.empty() ? "world" : frame);
    if (!expressed_in.empty()) name += " in " + std::string(expressed_in);
    if (axes != Axes::all()) name += ", " + axes.toString();
    return name + ")";
  }

  int frame_;
  int reference_frame_;
  Eigen::Vector3d point_;
  Axes axes_;
  std::array<int, 3> rows_;
  Eigen::Matrix3Xd point_jacobian_;  // world velocity of the point
};

inline PositionTask::PositionTask(const Model& model, std::string_view frame,
                                  const Eigen::Vector3d& point_in_frame,
                                  std::string_view expressed_in, Axes axes)
    : VectorTask(makeName(frame, expressed_in, axes), axes.count(), axes.count()),
      frame_(frameOrWorld(model, frame)),
      reference_frame_(expressed_in.empty() ? -1 : model.frameIndex(expressed_in)),
      point_(point_in_frame),
      axes_(axes),
      rows_(axes.indices()),
      point_jacobian_(3, model.nv()) {
  setModel(model);
  if (!point_in_frame.allFinite())
    throw std::invalid_argument("task '" + name() + "': the point must be finite");
  if (reference_frame_ == frame_ || (frame.empty() && expressed_in.empty()))
    throw std::invalid_argument("task '" + name() +
                                "': a point expressed in its own frame is constant");
  point_jacobian_.setZero();
}

inline void PositionTask::update(const Model& model, const Data& data,
                                 Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const Eigen::Vector3d p = data.frame_pose[static_cast<std::size_t>(frame_)] * point_;
  pointJacobian(model, data, frame_, point_, point_jacobian_);
  Eigen::Vector3d x = p;
  if (reference_frame_ >= 0) {
    const Eigen::Isometry3d& T_r = data.frame_pose[static_cast<std::size_t>(reference_frame_)];
    x.noalias() = T_r.linear().transpose() * (p - T_r.translation());
    // d/dt R_r^T (p - p_r) = R_r^T (J_p - J_r + [p - p_r]x J_Rr) qdot, where J_r - [p - p_r]x J_Rr
    // is the Jacobian of p taken as a point fixed to r: one point Jacobian, and the joints that
    // move p and r alike cancel exactly.
    addPointJacobian(model, data, reference_frame_, x, -1.0, point_jacobian_);
    expressInFrame(T_r.linear(), point_jacobian_);
  }
  for (int k = 0; k < dim(); ++k) {
    const int axis = rows_[static_cast<std::size_t>(k)];
    value_[k] = x[axis];
    jacobian.row(k) = point_jacobian_.row(axis);
  }
}

}  // namespace wbik
