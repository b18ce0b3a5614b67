// Errors, the model description (ModelSpec), URDF loading, ModelBuilder, Model and Data.

#include <random>

#include "bindings.hpp"

namespace wbik::python {

namespace {

/// A str or an os.PathLike as a file name.
std::string pathString(const py::object& path) {
  return py::str(py::module_::import("os").attr("fspath")(path));
}

template <class T>
std::string fieldRepr(const char* name, const T& value) {
  return std::string(name) + "=" + reprOf(py::cast(value));
}

}  // namespace

void bindModel(py::module_& m) {
  py::register_exception<ModelError>(m, "ModelError", PyExc_RuntimeError);
  m.def(
      "nearest_names",
      [](std::string_view name, const std::vector<std::string>& candidates, std::size_t max_count) {
        return nearestNames(name, candidates, max_count);
      },
      py::arg("name"), py::arg("candidates"), py::arg("max_count") = 3,
      "Up to max_count candidates closest to name (edit distance, case-insensitive), best first.");
  m.def("unknown_name_message", &unknownNameMessage, py::arg("kind"), py::arg("name"),
        py::arg("candidates"), "\"unknown <kind> 'name'; did you mean ...?\"");

  // ---- the description a Model is built from ----
  py::enum_<JointType>(m, "JointType")
      .value("REVOLUTE", JointType::Revolute)
      .value("CONTINUOUS", JointType::Continuous)
      .value("PRISMATIC", JointType::Prismatic)
      .value("FIXED", JointType::Fixed)
      .value("FLOATING", JointType::Floating)
      .value("PLANAR", JointType::Planar);

  py::class_<LinkSpec>(m, "LinkSpec")
      .def(py::init<>())
      .def(py::init([](std::string name, double mass) {
             LinkSpec link;
             link.name = std::move(name);
             link.mass = mass;
             return link;
           }),
           py::arg("name"), py::arg("mass") = 0.0)
      .def_readwrite("name", &LinkSpec::name)
      .def_readwrite("mass", &LinkSpec::mass)
      .def_readwrite("center_of_mass", &LinkSpec::center_of_mass)
      .def_readwrite("inertia", &LinkSpec::inertia)
      .def("__repr__", [](const LinkSpec& l) {
        return "LinkSpec(" + fieldRepr("name", l.name) + ", " + fieldRepr("mass", l.mass) + ")";
      });

  py::class_<MimicSpec>(m, "MimicSpec")
      .def(py::init<>())
      .def(py::init([](std::string joint, double multiplier, double offset) {
             return MimicSpec{std::move(joint), multiplier, offset};
           }),
           py::arg("joint"), py::arg("multiplier") = 1.0, py::arg("offset") = 0.0)
      .def_readwrite("joint", &MimicSpec::joint)
      .def_readwrite("multiplier", &MimicSpec::multiplier)
      .def_readwrite("offset", &MimicSpec::offset);

  py::class_<JointSpec>(m, "JointSpec")
      .def(py::init<>())
      .def_readwrite("name", &JointSpec::name)
      .def_readwrite("type", &JointSpec::type)
      .def_readwrite("parent", &JointSpec::parent)
      .def_readwrite("child", &JointSpec::child)
      .def_readwrite("origin", &JointSpec::origin, "4x4 pose of the joint frame in the parent link")
      .def_readwrite("axis", &JointSpec::axis)
      .def_readwrite("lower", &JointSpec::lower)
      .def_readwrite("upper", &JointSpec::upper)
      .def_readwrite("velocity", &JointSpec::velocity)
      .def_readwrite("mimic", &JointSpec::mimic)
      .def("__repr__", [](const JointSpec& j) {
        return "JointSpec(" + fieldRepr("name", j.name) + ", " + fieldRepr("type", j.type) + ", " +
               fieldRepr("parent", j.parent) + ", " + fieldRepr("child", j.child) + ", " +
               fieldRepr("lower", j.lower) + ", " + fieldRepr("upper", j.upper) + ")";
      });

  py::class_<FrameSpec>(m, "FrameSpec")
      .def(py::init<>())
      .def(py::init([](std::string name, std::string parent, const Eigen::Isometry3d& placement) {
             return FrameSpec{std::move(name), std::move(parent), placement};
           }),
           py::arg("name"), py::arg("parent"), py::arg("placement") = Eigen::Isometry3d::Identity())
      .def_readwrite("name", &FrameSpec::name)
      .def_readwrite("parent", &FrameSpec::parent)
      .def_readwrite("placement", &FrameSpec::placement);

  // The lists are copied in and out (a list of a list-valued attribute is a new list): change a
  // copy and assign it back, e.g. joints = spec.joints; ...; spec.joints = joints.
  py::class_<ModelSpec>(m, "ModelSpec")
      .def(py::init<>())
      .def_readwrite("name", &ModelSpec::name)
      .def_readwrite("source", &ModelSpec::source)
      .def_readwrite("links", &ModelSpec::links)
      .def_readwrite("joints", &ModelSpec::joints)
      .def_readwrite("frames", &ModelSpec::frames)
      .def_readwrite("zero_points", &ModelSpec::zero_points)
      .def("__repr__", [](const ModelSpec& s) {
        return "ModelSpec(" + fieldRepr("name", s.name) + ", " + fieldRepr("source", s.source) +
               ", links=" + std::to_string(s.links.size()) +
               ", joints=" + std::to_string(s.joints.size()) +
               ", frames=" + std::to_string(s.frames.size()) + ")";
      });

  // ---- URDF ----
  py::enum_<RootJoint>(m, "RootJoint")
      .value("NONE", RootJoint::None)
      .value("FLOATING", RootJoint::Floating)
      .value("PLANAR", RootJoint::Planar);

  py::class_<UrdfOptions>(m, "UrdfOptions")
      .def(py::init<>())
      .def(py::init([](RootJoint root_joint, std::string root_joint_name,
                       const Eigen::Vector3d& planar_normal) {
             UrdfOptions o;
             o.root_joint = root_joint;
             o.root_joint_name = std::move(root_joint_name);
             o.planar_normal = planar_normal;
             return o;
           }),
           py::arg("root_joint"), py::arg("root_joint_name") = "root_joint",
           py::arg("planar_normal") = Eigen::Vector3d::UnitZ().eval())
      .def_readwrite("root_joint", &UrdfOptions::root_joint)
      .def_readwrite("root_joint_name", &UrdfOptions::root_joint_name)
      .def_readwrite("planar_normal", &UrdfOptions::planar_normal)
      .def("__repr__", [](const UrdfOptions& o) {
        return "UrdfOptions(" + fieldRepr("root_joint", o.root_joint) + ", " +
               fieldRepr("root_joint_name", o.root_joint_name) + ")";
      });

  m.def(
      "parse_urdf_file",
      [](const py::object& path, const UrdfOptions& options) {
        return parseUrdfFile(pathString(path), options);
      },
      py::arg("path"), py::arg("options") = UrdfOptions(),
      "The URDF file as a ModelSpec (C++ parseUrdfFile).");
  m.def("parse_urdf_string", &parseUrdfString, py::arg("xml"), py::arg("options") = UrdfOptions(),
        "The URDF text as a ModelSpec (C++ parseUrdfString).");
  m.def(
      "load_urdf",
      [](const py::object& path, const UrdfOptions& options) {
        return loadUrdfFile(pathString(path), options);
      },
      py::arg("path"), py::arg("options") = UrdfOptions(),
      "A Model from a URDF file (C++ loadUrdfFile). Failures raise ModelError naming the file "
      "and element.");
  m.def("load_urdf_string", &loadUrdfString, py::arg("xml"), py::arg("options") = UrdfOptions(),
        "A Model from URDF text (C++ loadUrdfString).");

  // ---- Model ----
  py::enum_<ElementaryJointType>(m, "ElementaryJointType")
      .value("REVOLUTE", ElementaryJointType::Revolute)
      .value("PRISMATIC", ElementaryJointType::Prismatic);
  py::enum_<FrameType>(m, "FrameType")
      .value("BODY", FrameType::Body)
      .value("OPERATIONAL", FrameType::Operational);

  py::class_<JointShortcut>(m, "JointShortcut")
      .def_readonly("axis_index", &JointShortcut::axis_index)
      .def_readonly("negative_axis", &JointShortcut::negative_axis)
      .def_readonly("identity_rotation", &JointShortcut::identity_rotation)
      .def_readonly("zero_offset", &JointShortcut::zero_offset)
      .def_readonly("floating_axis", &JointShortcut::floating_axis);
  py::class_<FrameShortcut>(m, "FrameShortcut")
      .def_readonly("identity_rotation", &FrameShortcut::identity_rotation)
      .def_readonly("zero_offset", &FrameShortcut::zero_offset);

  py::class_<Frame>(m, "Frame")
      .def_readonly("name", &Frame::name)
      .def_readonly("parent_joint", &Frame::parent_joint)
      .def_readonly("placement", &Frame::placement)
      .def_readonly("type", &Frame::type)
      .def_readonly("mass", &Frame::mass)
      .def_readonly("center_of_mass", &Frame::center_of_mass)
      .def_readonly("inertia", &Frame::inertia)
      .def("__repr__", [](const Frame& f) {
        return "Frame(" + fieldRepr("name", f.name) + ", " +
               fieldRepr("parent_joint", f.parent_joint) + ", " + fieldRepr("type", f.type) + ", " +
               fieldRepr("mass", f.mass) + ")";
      });

  // Immutable: the array properties are read-only views of the model's own storage.
  py::class_<Model>(m, "Model")
      .def(py::init<>(), "An empty model (only the world frame); use ModelBuilder or load_urdf.")
      .def_property_readonly("nq", &Model::nq)
      .def_property_readonly("nv", &Model::nv)
      .def_property_readonly("num_joints", &Model::numJoints)
      .def_property_readonly("num_frames", &Model::numFrames)
      .def_property_readonly("parents", &Model::parents)
      .def_property_readonly("joint_types", &Model::jointTypes)
      .def_property_readonly(
          "placements",
          [](py::object self) {
            return poseArrayView(self.cast<const Model&>().placements(), self, false);
          },
          "(num_joints, 4, 4) read-only view")
      .def_property_readonly(
          "axes",
          [](py::object self) {
            return vectorArrayView(self.cast<const Model&>().axes(), self, false);
          },
          "(num_joints, 3) read-only view")
      .def_property_readonly("joint_dofs", &Model::jointDofs,
                             "The velocity coordinate (Jacobian column) of each elementary joint.")
      .def_property_readonly("joint_position_indices", &Model::jointPositionIndices,
                             "The position coordinate (index into q) of each elementary joint.")
      .def_property_readonly("floating_joints", &Model::floatingJoints)
      .def_property_readonly("mimic_multipliers", &Model::mimicMultipliers)
      .def_property_readonly("mimic_offsets", &Model::mimicOffsets)
      .def_property_readonly("joint_names", &Model::jointNames)
      .def_property_readonly("joint_shortcuts", &Model::jointShortcuts)
      .def_property_readonly("revolute_joints", &Model::revoluteJoints)
      .def_property_readonly("dof_names", &Model::dofNames)
      .def_property_readonly("lower_limits", &Model::lowerLimits,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("upper_limits", &Model::upperLimits,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("velocity_limits", &Model::velocityLimits,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("zero_points", &Model::zeroPoints,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("bounded", &Model::bounded)
      .def_property_readonly("velocity_names", &Model::velocityNames)
      .def_property_readonly("velocity_index_of_position", &Model::velocityIndexOfPosition)
      .def_property_readonly("position_index_of_velocity", &Model::positionIndexOfVelocity)
      .def_property_readonly("frames", &Model::frames)
      .def_property_readonly("frame_shortcuts", &Model::frameShortcuts)
      .def(
          "frame",
          [](const Model& model, int index) {
            if (index < 0 || index >= model.numFrames())
              throw py::index_error("frame index " + std::to_string(index) + " out of range [0, " +
                                    std::to_string(model.numFrames()) + ")");
            return model.frame(index);
          },
          py::arg("index"))
      .def("frame_names", &Model::frameNames)
      .def("frame_index", &Model::frameIndex, py::arg("name"),
           "Raises ModelError naming the nearest frames for an unknown name.")
      .def("dof_index", &Model::dofIndex, py::arg("name"),
           "The position coordinate (index into q).")
      .def("velocity_index", &Model::velocityIndex, py::arg("name"),
           "The velocity coordinate (index into q-dot, Jacobian column).")
      .def("joint_index", &Model::jointIndex, py::arg("name"))
      .def("has_frame", &Model::hasFrame, py::arg("name"))
      .def("has_dof", &Model::hasDof, py::arg("name"))
      .def("total_mass", &Model::totalMass)
      .def_property_readonly("spec", &Model::spec, py::return_value_policy::copy,
                             "A copy of the ModelSpec the model was built from.")
      .def_property_readonly("root_name", &Model::rootName)
      .def("__repr__", [](const Model& model) {
        return "Model(" + fieldRepr("name", model.spec().name) +
               ", nq=" + std::to_string(model.nq()) + ", nv=" + std::to_string(model.nv()) +
               ", num_joints=" + std::to_string(model.numJoints()) +
               ", num_frames=" + std::to_string(model.numFrames()) + ")";
      });

  py::class_<ModelBuilder>(m, "ModelBuilder")
      .def(py::init<>())
      .def(py::init<ModelSpec>(), py::arg("spec"))
      .def(py::init<const Model&>(), py::arg("model"),
           "Starts from the description the model was built from.")
      .def("add_link", &ModelBuilder::addLink, py::arg("link"),
           py::return_value_policy::reference_internal)
      .def("add_joint", &ModelBuilder::addJoint, py::arg("joint"),
           py::return_value_policy::reference_internal)
      .def("add_frame", &ModelBuilder::addFrame, py::arg("name"), py::arg("parent"),
           py::arg("placement") = Eigen::Isometry3d::Identity(),
           py::return_value_policy::reference_internal)
      .def("set_zero_point", &ModelBuilder::setZeroPoint, py::arg("dof_name"), py::arg("q0"),
           py::return_value_policy::reference_internal)
      .def("set_position_limits", &ModelBuilder::setPositionLimits, py::arg("joint_name"),
           py::arg("lower"), py::arg("upper"), py::return_value_policy::reference_internal)
      .def_property_readonly("spec", &ModelBuilder::spec, py::return_value_policy::copy)
      .def("build", &ModelBuilder::build, "Validates and builds; raises ModelError.");

  // ---- Data: every array is a writable view of the buffers forward kinematics fills ----
  py::class_<Data>(m, "Data")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_property_readonly(
          "joint_position",
          [](py::object self) -> Eigen::Ref<Eigen::VectorXd> {
            return self.cast<Data&>().joint_position;
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "joint_sin",
          [](py::object self) -> Eigen::Ref<Eigen::VectorXd> {
            return self.cast<Data&>().joint_sin;
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "joint_cos",
          [](py::object self) -> Eigen::Ref<Eigen::VectorXd> {
            return self.cast<Data&>().joint_cos;
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "joint_pose",
          [](py::object self) { return poseArrayView(self.cast<Data&>().joint_pose, self, true); },
          "(num_joints, 4, 4) view: world pose of every elementary joint's frame")
      .def_property_readonly(
          "joint_axis",
          [](py::object self) {
            return vectorArrayView(self.cast<Data&>().joint_axis, self, true);
          },
          "(num_joints, 3) view: world direction of every joint axis")
      .def_property_readonly(
          "frame_pose",
          [](py::object self) { return poseArrayView(self.cast<Data&>().frame_pose, self, true); },
          "(num_frames, 4, 4) view: world pose of every frame");

  m.def(
      "random_configuration",
      [](const Model& model, std::uint64_t seed, double margin) {
        std::mt19937_64 rng(seed);
        return randomConfiguration(model, rng, margin);
      },
      py::arg("model"), py::arg("seed") = 0, py::arg("margin") = 0.0,
      "A configuration uniformly inside the limits, margin (a fraction of each range) away from "
      "them, from std::mt19937_64(seed); unbounded coordinates in [-pi, pi], a floating joint's "
      "rotation uniform on SO(3).");

  auto checkSizes = [](const Model& model, Eigen::Index nq, Eigen::Index nv) {
    if (nq != model.nq() || nv != model.nv())
      throw py::value_error("expected nq = " + std::to_string(model.nq()) +
                            " and nv = " + std::to_string(model.nv()) + " entries, got " +
                            std::to_string(nq) + " and " + std::to_string(nv));
  };
  m.def(
      "integrate",
      [checkSizes](const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& v, double dt) {
        checkSizes(model, q.size(), v.size());
        Eigen::VectorXd out(model.nq());
        integrate(model, q, v, dt, out);
        return out;
      },
      py::arg("model"), py::arg("q"), py::arg("v"), py::arg("dt") = 1.0,
      "q (+) v dt: a floating joint by the SE(3) exponential of its body-frame twist, the other "
      "coordinates by dt v.");
  m.def(
      "difference",
      [checkSizes](const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q0,
                   const Eigen::Ref<const Eigen::VectorXd>& q1) {
        checkSizes(model, q0.size(), model.nv());
        checkSizes(model, q1.size(), model.nv());
        Eigen::VectorXd v(model.nv());
        difference(model, q0, q1, v);
        return v;
      },
      py::arg("model"), py::arg("q0"), py::arg("q1"),
      "The velocity v (nv) with integrate(model, q0, v, 1) == q1.");
  m.def(
      "normalize",
      [checkSizes](const Model& model, Eigen::Ref<Eigen::VectorXd> q) {
        checkSizes(model, q.size(), model.nv());
        if (!normalize(model, q))
          throw py::value_error("a floating joint's quaternion is zero or not finite");
      },
      py::arg("model"), py::arg("q").noconvert(),
      "Scales every floating joint's quaternion in q (a float64 numpy array) to unit length.");
  m.def("neutral_configuration", &neutralConfiguration, py::arg("model"),
        "Every coordinate 0, a floating joint's quaternion the identity.");
}

}  // namespace wbik::python
