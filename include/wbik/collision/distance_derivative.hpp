#pragma once
// The derivative of a pair's signed distance d = n . (p_b - p_a) in q, with the two closest
// points fixed to their bodies: dd/dq = n^T (J_b(p_b) - J_a(p_a)), J the translational Jacobian
// of a world point. The collision cost's gradient and the distance constraints' rows are this.

#include <Eigen/Core>

#include "wbik/data.hpp"
#include "wbik/model.hpp"

namespace wbik::collision {

/// out += scale * n^T J(p), J the translational Jacobian of the world point p fixed to `frame`
/// (nv entries; a frame of -1, a world obstacle, adds nothing). No allocation.
void addPointDistanceDerivative(const Model& model, const Data& data, int frame,
                                const Eigen::Vector3d& p, const Eigen::Vector3d& n, double scale,
                                Eigen::Ref<Eigen::VectorXd> out);

}  // namespace wbik::collision
