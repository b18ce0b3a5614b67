#include "wbik/collision/distance_derivative.hpp"

#include "wbik/kinematics.hpp"

namespace wbik::collision {

void addPointDistanceDerivative(const Model& model, const Data& data, int frame,
                                const Eigen::Vector3d& p, const Eigen::Vector3d& n, double scale,
                                Eigen::Ref<Eigen::VectorXd> out) {
  if (frame < 0) return;  // a world obstacle does not move with q
  wbik::detail::forEachJointOnPath(model, frame, [&](std::size_t u) {
    const Eigen::Vector3d& axis = data.joint_axis[u];
    const double column = model.jointTypes()[u] == ElementaryJointType::Revolute
                              ? n.dot(axis.cross(p - data.joint_pose[u].translation()))
                              : n.dot(axis);
    out[model.jointDofs()[u]] += scale * model.mimicMultipliers()[u] * column;
  });
}

}  // namespace wbik::collision
