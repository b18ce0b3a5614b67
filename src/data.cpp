#include "wbik/data.hpp"

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "wbik/model.hpp"

namespace wbik {

Data::Data(const Model& model)
    : joint_position(model.numJoints()),
      joint_sin(Eigen::VectorXd::Zero(model.numJoints())),
      joint_cos(Eigen::VectorXd::Ones(model.numJoints())),
      joint_pose(static_cast<std::size_t>(model.numJoints()), Eigen::Isometry3d::Identity()),
      joint_axis(static_cast<std::size_t>(model.numJoints()), Eigen::Vector3d::Zero()),
      frame_pose(static_cast<std::size_t>(model.numFrames()), Eigen::Isometry3d::Identity()),
      model_id_(model.id()) {}

}  // namespace wbik
