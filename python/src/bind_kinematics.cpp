// Forward kinematics, kinematic subsets, joint paths and Jacobians. The computations run without
// the GIL, so that threads with their own Data run in parallel; arguments are checked first,
// since the C++ functions trust their callers on sizes and indices.

#include "bindings.hpp"

namespace wbik::python {

namespace {

using ConstVector = Eigen::Ref<const Eigen::VectorXd>;

void checkConfiguration(const Model& model, const ConstVector& q) {
  if (q.size() != model.nq())
    throw py::value_error("q has " + std::to_string(q.size()) +
                          " entries, the model has nq = " + std::to_string(model.nq()));
}

void checkData(const Model& model, const Data& data) {
  if (static_cast<int>(data.frame_pose.size()) != model.numFrames() ||
      static_cast<int>(data.joint_pose.size()) != model.numJoints())
    throw py::value_error("data was made for another model (Data(model) sizes its buffers)");
}

int checkedFrame(const Model& model, int frame) {
  if (frame < 0 || frame >= model.numFrames())
    throw py::index_error("frame index " + std::to_string(frame) + " out of range [0, " +
                          std::to_string(model.numFrames()) + ")");
  return frame;
}

/// A frame given by index or by name (unknown names raise ModelError with suggestions).
int frameArgument(const Model& model, const py::object& frame) {
  if (py::isinstance<py::str>(frame)) return model.frameIndex(frame.cast<std::string>());
  if (!py::isinstance<py::int_>(frame))
    throw py::type_error("a frame is given by its index (int) or name (str), got " +
                         std::string(py::str(py::type::handle_of(frame).attr("__name__"))));
  return checkedFrame(model, frame.cast<int>());
}

void checkSubset(const Model& model, const KinematicSubset& subset) {
  const bool fits = (subset.joints().empty() || subset.joints().back() < model.numJoints()) &&
                    (subset.frames().empty() || subset.frames().back() < model.numFrames());
  if (!fits) throw py::value_error("the kinematic subset was made for another model");
}

}  // namespace

void bindKinematics(py::module_& m) {
  m.def("axis_rotation", &axisRotation, py::arg("axis"), py::arg("angle"),
        "The 3x3 rotation about the unit axis by angle (Rodrigues).");

  py::class_<KinematicSubset>(m, "KinematicSubset")
      .def(py::init<const Model&>(), py::arg("model"), "Every joint and frame.")
      .def(py::init<const Model&, const std::vector<int>&>(), py::arg("model"), py::arg("frames"),
           "The given frames and the joints on their paths to the root.")
      .def_property_readonly("joints", &KinematicSubset::joints)
      .def_property_readonly("frames", &KinematicSubset::frames)
      .def_property_readonly("revolute_joints", &KinematicSubset::revoluteJoints);

  m.def(
      "forward_kinematics",
      [](const Model& model, Data& data, const ConstVector& q) {
        checkConfiguration(model, q);
        checkData(model, data);
        py::gil_scoped_release release;
        forwardKinematics(model, data, q);
      },
      py::arg("model"), py::arg("data"), py::arg("q"),
      "Fills data's joint and frame poses at q (nq float64 values; not copied when a float64 "
      "numpy array). Releases the GIL.");
  m.def(
      "forward_kinematics",
      [](const Model& model, Data& data, const ConstVector& q, const KinematicSubset& subset) {
        checkConfiguration(model, q);
        checkData(model, data);
        checkSubset(model, subset);
        py::gil_scoped_release release;
        forwardKinematics(model, data, q, subset);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("subset"),
      "Only the joints and frames of subset. Releases the GIL.");

  m.def(
      "point_jacobian",
      [](const Model& model, const Data& data, const py::object& frame,
         const Eigen::Vector3d& point) {
        const int f = frameArgument(model, frame);
        checkData(model, data);
        Eigen::Matrix3Xd J(3, model.nv());
        {
          py::gil_scoped_release release;
          pointJacobian(model, data, f, point, J);
        }
        return J;
      },
      py::arg("model"), py::arg("data"), py::arg("frame"),
      py::arg("point") = Eigen::Vector3d::Zero().eval(),
      "(3, nv) world-frame Jacobian of point (in frame's coordinates) on frame (index or name), "
      "after forward_kinematics. Releases the GIL.");
  m.def(
      "rotation_jacobian",
      [](const Model& model, const Data& data, const py::object& frame) {
        const int f = frameArgument(model, frame);
        checkData(model, data);
        Eigen::Matrix3Xd J(3, model.nv());
        {
          py::gil_scoped_release release;
          rotationJacobian(model, data, f, J);
        }
        return J;
      },
      py::arg("model"), py::arg("data"), py::arg("frame"),
      "(3, nv) angular-velocity Jacobian of frame in world coordinates. Releases the GIL.");
  m.def(
      "frame_jacobian",
      [](const Model& model, const Data& data, const py::object& frame) {
        const int f = frameArgument(model, frame);
        checkData(model, data);
        Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
        {
          py::gil_scoped_release release;
          frameJacobian(model, data, f, J);
        }
        return J;
      },
      py::arg("model"), py::arg("data"), py::arg("frame"),
      "(6, nv): linear velocity of the frame origin over angular velocity, world coordinates. "
      "Releases the GIL.");
  m.def(
      "frame_point",
      [](const Model& model, const Data& data, const py::object& frame,
         const Eigen::Vector3d& point) {
        checkData(model, data);
        return framePoint(data, frameArgument(model, frame), point);
      },
      py::arg("model"), py::arg("data"), py::arg("frame"),
      py::arg("point") = Eigen::Vector3d::Zero().eval(),
      "World position of point (in frame's coordinates).");
  m.def(
      "express_in_frame",
      [](const Eigen::Matrix3d& rotation, Eigen::Matrix3Xd J) {
        expressInFrame(rotation, J);
        return J;
      },
      py::arg("rotation"), py::arg("jacobian"),
      "R^T J: a (3, n) world-frame Jacobian in the coordinates of a frame with world rotation R.");

  py::class_<JointPath::Joint>(m, "JointPathJoint")
      .def_readonly("joint", &JointPath::Joint::joint)
      .def_readonly("dof", &JointPath::Joint::dof)
      .def_readonly("multiplier", &JointPath::Joint::multiplier)
      .def_readonly("revolute", &JointPath::Joint::revolute);
  py::class_<JointPath>(m, "JointPath")
      .def(py::init<>())
      .def(py::init([](const Model& model, const std::vector<int>& joints) {
             for (int j : joints)
               if (j < 0 || j >= model.numJoints())
                 throw py::index_error("joint index " + std::to_string(j) + " out of range");
             return JointPath(model, joints);
           }),
           py::arg("model"), py::arg("joints"))
      .def(py::init([](const Model& model, const py::object& frame) {
             return JointPath(model, frameArgument(model, frame));
           }),
           py::arg("model"), py::arg("frame"), "The joints from frame up to the root.")
      .def_property_readonly("joints", &JointPath::joints)
      .def("empty", &JointPath::empty);
  py::class_<SplitPaths>(m, "SplitPaths")
      .def_readonly("first", &SplitPaths::first)
      .def_readonly("second", &SplitPaths::second)
      .def_readonly("shared", &SplitPaths::shared);
  m.def(
      "split_paths",
      [](const Model& model, const py::object& frame_a, const py::object& frame_b) {
        return splitPaths(model, frameArgument(model, frame_a), frameArgument(model, frame_b));
      },
      py::arg("model"), py::arg("frame_a"), py::arg("frame_b"),
      "The joints only on frame_a's path, only on frame_b's and on both.");
}

}  // namespace wbik::python
