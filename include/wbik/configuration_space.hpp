#pragma once
// The configuration space as a Lie group: a floating joint's pose lives on SE(3) (a position and
// a unit quaternion, 7 position coordinates, 6 velocity coordinates), every other coordinate on
// the real line. integrate() is q (+) v dt, difference() its inverse, normalize() puts the
// quaternions back on the unit sphere. Conventions (docs/math.md, "Configuration space"):
//   position coordinates of a floating joint  x, y, z, qx, qy, qz, qw (the order Pinocchio uses)
//   velocity coordinates                      vx, vy, vz, wx, wy, wz: the base's twist in its own
//                                             frame (the "local" convention), as its Jacobian
//                                             columns are
//   integration                               M(q (+) v) = M(q) exp(v^), the exact exponential.
// Nothing here allocates; misuse (a vector of the wrong size) returns false and writes nothing.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "wbik/model.hpp"

namespace wbik {

/// The rotation exp(w^) as a unit quaternion (Rodrigues; the series near w = 0).
Eigen::Quaterniond so3Exp(const Eigen::Vector3d& w);

/// The rotation vector w with exp(w^) = q, |w| <= pi (q and -q give the same w).
Eigen::Vector3d so3Log(const Eigen::Quaterniond& q);

/// The left Jacobian V(w) of SO(3): the translation of exp((v, w)^) is V(w) v.
Eigen::Matrix3d so3LeftJacobian(const Eigen::Vector3d& w);

/// V(w)^-1 (for the logarithm).
Eigen::Matrix3d so3LeftJacobianInverse(const Eigen::Vector3d& w);

/// The rigid motion exp(xi^) of the twist xi = (v, w) (linear first) as translation and rotation.
void se3Exp(const Eigen::Matrix<double, 6, 1>& xi, Eigen::Vector3d& translation,
            Eigen::Quaterniond& rotation);

/// The twist xi = (v, w), |w| <= pi, with exp(xi^) = (translation, rotation).
Eigen::Matrix<double, 6, 1> se3Log(const Eigen::Vector3d& translation,
                                   const Eigen::Quaterniond& rotation);

namespace detail {

Eigen::Quaterniond baseQuaternion(const double* q);
void storeBaseQuaternion(const Eigen::Quaterniond& r, double* q);

/// The floating joints' part of integrate(): q_out's base poses M(q) exp(dt v^), quaternions
/// renormalised. q and q_out may be the same vector.
void integrateFloatingJoints(const Model& model, const double* q, const double* v, double dt,
                             double* q_out);

}  // namespace detail

/// q_out = q (+) v dt: each floating joint's pose moves by the exact exponential of its twist
/// (M exp(dt v^), the quaternion renormalised), every other coordinate by dt v. q and q_out may be
/// the same vector. False, nothing written, unless q and q_out have nq entries and v nv.
bool integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& v, double dt,
               Eigen::Ref<Eigen::VectorXd> q_out);

/// The velocity v with integrate(q0, v, 1) = q1: q1 - q0, and the SE(3) logarithm of M(q0)^-1
/// M(q1) for a floating joint (its rotation part the shorter way, |w| <= pi). False, nothing
/// written, unless q0 and q1 have nq entries and v nv.
bool difference(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                const Eigen::Ref<const Eigen::VectorXd>& q1, Eigen::Ref<Eigen::VectorXd> v);

/// Scales every floating joint's quaternion to unit length. False, q untouched, when q does not
/// have nq entries or a quaternion is zero or not finite (it cannot be a rotation).
bool normalize(const Model& model, Eigen::Ref<Eigen::VectorXd> q);

/// The neutral configuration: every coordinate 0, a floating joint's quaternion the identity.
Eigen::VectorXd neutralConfiguration(const Model& model);

}  // namespace wbik
