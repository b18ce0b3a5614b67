#pragma once
// Unit-vector geometry shared by the attitude tasks (Section III.B-C): angles between axes that
// stay accurate at 0 and pi, perpendiculars that stay continuous from one step to the next, and
// directions fixed to a frame, resolved by name once.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik {

/// A direction fixed to a frame: `axis` in the coordinates of the frame named `frame`, or in world
/// coordinates when `frame` is empty.
struct FrameAxis {
  std::string frame;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

namespace attitude_detail {

/// `v` normalised. Throws std::invalid_argument naming `what` when `v` is zero or not finite.
Eigen::Vector3d unitOrThrow(const Eigen::Vector3d& v, const std::string& what);

/// `angle` moved into (-pi, pi] by whole turns.
double wrapAngle(double angle);

/// Some unit vector orthogonal to the unit vector v: v crossed with the coordinate axis least
/// aligned with it, so the result is never ill-conditioned.
Eigen::Vector3d anyPerpendicular(const Eigen::Vector3d& v);

/// Writes the part of `candidate` orthogonal to the unit vector `axis`, normalised, into `out`
/// and returns true; returns false and leaves `out` alone when that part is shorter than
/// `min_norm` (candidate nearly parallel to axis) or not finite.
bool perpendicularPart(const Eigen::Vector3d& candidate, const Eigen::Vector3d& axis,
                       double min_norm, Eigen::Vector3d& out);

/// `v` turned by the smallest rotation that takes the unit vector `from` onto the unit vector
/// `to` (about from x to); returned unchanged when from and to are (nearly) opposite, where that
/// rotation is not unique. Rodrigues' formula in the form R = I + [k]x + [k]x^2 / (1 + c).
Eigen::Vector3d carriedAlong(const Eigen::Vector3d& v, const Eigen::Vector3d& from,
                             const Eigen::Vector3d& to);

/// A unit vector orthogonal to the unit vector `axis` that continues `previous` (a unit vector
/// that was orthogonal to `previous_axis`): `previous` carried along by the rotation from
/// `previous_axis` to `axis`, then re-orthogonalised. Falls back to anyPerpendicular(axis) only
/// when nothing of `previous` survives, so consecutive calls never jump without need.
Eigen::Vector3d continuedPerpendicular(const Eigen::Vector3d& previous,
                                       const Eigen::Vector3d& previous_axis,
                                       const Eigen::Vector3d& axis);

/// A FrameAxis resolved against a model: frame index (-1 for the world) and unit axis.
struct ResolvedAxis {
  int frame = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();

  /// The direction in world coordinates, after forward kinematics.
  Eigen::Vector3d world(const Data& data) const;
};

/// Resolves `fa` by name (unknown names throw ModelError) and normalises its axis (a zero axis
/// throws std::invalid_argument naming `what`).
ResolvedAxis resolve(const Model& model, const FrameAxis& fa, const std::string& what);

}  // namespace attitude_detail
}  // namespace wbik
