// Tasks, their options and the task set. A task made by a TaskSet.add_* method belongs to the set
// (its Python object keeps the set alive); a task made by its constructor stands alone, for
// evaluating it outside a solver. Every task keeps the model it was made for alive.

#include <pybind11/operators.h>

#include "bindings.hpp"

namespace wbik::python {

namespace {

void checkData(const Model& model, const Data& data) {
  if (static_cast<int>(data.frame_pose.size()) != model.numFrames() ||
      static_cast<int>(data.joint_pose.size()) != model.numJoints())
    throw py::value_error("data was made for another model (Data(model) sizes its buffers)");
}

/// Frames (or columns) a task or set reads/writes: a list, or None for "any".
template <class Query>
py::object listOrNone(Query&& query) {
  std::vector<int> items;
  if (!query(items)) return py::none();
  return py::cast(items);
}

Axes axesFromString(const std::string& text) {
  unsigned mask = 0u;
  for (char c : text) {
    const unsigned bit = c == 'x' ? Axes::kX : c == 'y' ? Axes::kY : c == 'z' ? Axes::kZ : 0u;
    if (bit == 0u || (mask & bit))
      throw py::value_error("Axes: '" + text + "' must list each of x, y, z at most once");
    mask |= bit;
  }
  return Axes::fromMask(mask);
}

std::string frameAxisRepr(const FrameAxis& a) {
  return "FrameAxis(frame=" + reprOf(py::cast(a.frame)) +
         ", axis=" + reprOf(py::cast(a.axis).attr("tolist")()) + ")";
}

template <class T>
std::string optionalAxisRepr(const std::optional<T>& a) {
  return a ? frameAxisRepr(*a) : std::string("None");
}

/// Registers `TaskSet.<method>(*args)` = `set.add<T>(args...)` and marks the class, so that
/// `TaskSet.add(cls, *args)` finds the method.
template <class T, class... Args, class... Extra>
void addFactory(py::class_<TaskSet>& task_set, py::handle cls, const char* method,
                const Extra&... extra) {
  task_set.def(
      method,
      [](TaskSet& set, const Model& model, Args... args) -> T& {
        return set.add<T>(model, std::forward<Args>(args)...);
      },
      py::return_value_policy::reference_internal, py::keep_alive<1, 2>(), py::arg("model"),
      extra...);
  cls.attr("_task_set_method") = method;
}

}  // namespace

void bindTasks(py::module_& m) {
  py::enum_<Axis>(m, "Axis").value("X", Axis::X).value("Y", Axis::Y).value("Z", Axis::Z);

  py::class_<Axes>(m, "Axes")
      .def(py::init<>(), "All three axes.")
      .def(py::init(&axesFromString), py::arg("axes"), "From a string such as 'xy' or 'z'.")
      .def(py::init([](const std::vector<Axis>& axes) {
             unsigned mask = 0u;
             for (Axis a : axes) {
               const unsigned bit = 1u << static_cast<unsigned>(a);
               if (mask & bit) throw py::value_error("Axes: an axis is listed twice");
               mask |= bit;
             }
             return Axes::fromMask(mask);
           }),
           py::arg("axes"), "From a list of Axis values.")
      .def_static("from_mask", &Axes::fromMask, py::arg("mask"))
      .def_static("all", &Axes::all)
      .def_static("horizontal", &Axes::horizontal)
      .def_readonly_static("X", &Axes::kX)
      .def_readonly_static("Y", &Axes::kY)
      .def_readonly_static("Z", &Axes::kZ)
      .def_property_readonly("mask", &Axes::mask)
      .def("contains", &Axes::contains, py::arg("axis"))
      .def("count", &Axes::count)
      .def("indices",
           [](const Axes& a) {
             const auto all = a.indices();
             return std::vector<int>(all.begin(), all.begin() + a.count());
           })
      .def("__str__", &Axes::toString)
      .def("__repr__", [](const Axes& a) { return "Axes('" + a.toString() + "')"; })
      .def(py::self == py::self)
      .def(py::self != py::self);
  py::implicitly_convertible<py::str, Axes>();

  py::class_<FrameAxis>(m, "FrameAxis")
      .def(py::init([](std::string frame, const Eigen::Vector3d& axis) {
             return FrameAxis{std::move(frame), axis};
           }),
           py::arg("frame") = "", py::arg("axis") = Eigen::Vector3d::UnitZ().eval(),
           "axis in the coordinates of frame ('' = world).")
      .def_readwrite("frame", &FrameAxis::frame)
      .def_readwrite("axis", &FrameAxis::axis)
      .def("__repr__", &frameAxisRepr);

  py::class_<Attitude1DOptions>(m, "Attitude1DOptions")
      .def(py::init<>())
      .def_readwrite("inner_zone", &Attitude1DOptions::inner_zone)
      .def_readwrite("outer_zone", &Attitude1DOptions::outer_zone)
      .def_readwrite("max_softness", &Attitude1DOptions::max_softness)
      .def_readwrite("initial_tilt_axis", &Attitude1DOptions::initial_tilt_axis)
      .def("__repr__", [](const Attitude1DOptions& o) {
        return "Attitude1DOptions(inner_zone=" + reprOf(py::cast(o.inner_zone)) +
               ", outer_zone=" + reprOf(py::cast(o.outer_zone)) +
               ", max_softness=" + reprOf(py::cast(o.max_softness)) +
               ", initial_tilt_axis=" + optionalAxisRepr(o.initial_tilt_axis) + ")";
      });

  py::enum_<AxisAlignment>(m, "AxisAlignment")
      .value("REGULAR", AxisAlignment::Regular)
      .value("ALIGNED", AxisAlignment::Aligned)
      .value("OPPOSITE", AxisAlignment::Opposite);

  py::class_<Attitude2DOptions>(m, "Attitude2DOptions")
      .def(py::init<>())
      .def_readwrite("singular_angle", &Attitude2DOptions::singular_angle)
      .def_readwrite("fallback_axis", &Attitude2DOptions::fallback_axis)
      .def("__repr__", [](const Attitude2DOptions& o) {
        return "Attitude2DOptions(singular_angle=" + reprOf(py::cast(o.singular_angle)) +
               ", fallback_axis=" + optionalAxisRepr(o.fallback_axis) + ")";
      });

  py::class_<FramePoint>(m, "FramePoint")
      .def(py::init([](std::string frame, const Eigen::Vector3d& point) {
             return FramePoint{std::move(frame), point};
           }),
           py::arg("frame") = "", py::arg("point") = Eigen::Vector3d::Zero().eval(),
           "point in the coordinates of frame ('' = world); a str alone is the frame's origin.")
      .def_readwrite("frame", &FramePoint::frame)
      .def_readwrite("point", &FramePoint::point)
      .def("__repr__", [](const FramePoint& p) {
        return "FramePoint(frame=" + reprOf(py::cast(p.frame)) +
               ", point=" + reprOf(py::cast(p.point).attr("tolist")()) + ")";
      });
  py::implicitly_convertible<py::str, FramePoint>();

  py::enum_<GazeAlignment>(m, "GazeAlignment")
      .value("REGULAR", GazeAlignment::Regular)
      .value("ALIGNED", GazeAlignment::Aligned)
      .value("OPPOSITE", GazeAlignment::Opposite)
      .value("TARGET_AT_EYE", GazeAlignment::TargetAtEye);

  py::class_<LookAtOptions>(m, "LookAtOptions")
      .def(py::init<>())
      .def_readwrite("singular_angle", &LookAtOptions::singular_angle)
      .def_readwrite("fallback_axis", &LookAtOptions::fallback_axis)
      .def("__repr__", [](const LookAtOptions& o) {
        return "LookAtOptions(singular_angle=" + reprOf(py::cast(o.singular_angle)) +
               ", fallback_axis=" + optionalAxisRepr(o.fallback_axis) + ")";
      });

  // ---- the task interface ----
  py::class_<Task>(m, "Task")
      .def_property_readonly("name", &Task::name)
      .def_property_readonly("dim", &Task::dim)
      .def_property("active", &Task::active, &Task::setActive)
      .def("set_active", &Task::setActive, py::arg("active"))
      .def("set_gain", &Task::setGain, py::arg("gain"), py::return_value_policy::reference,
           "the fraction of this task's error removed per step, in (0, 1] (else ValueError)")
      .def("clear_gain", &Task::clearGain, "back to the solver's gain")
      .def_property_readonly("gain", &Task::gain, "the task's own gain, 0 for the solver's")
      .def("set_weight", &Task::setWeight, py::arg("weight"), py::return_value_policy::reference,
           "the weight of this task's rows where the solver damps conflicting tasks: the "
           "damping is divided by it; in [1e-6, 1e6] (else ValueError)")
      .def_property_readonly("weight", &Task::weight, "the task's weight, 1 by default")
      .def("set_level", &Task::setLevel, py::arg("level"), py::return_value_policy::reference,
           "the task's priority level, 0 (the default) the highest: level k is met in the null "
           "space of levels 0 .. k-1; in [0, 15] (else ValueError)")
      .def_property_readonly("level", &Task::level)
      .def(
          "update",
          [](Task& task, const Model& model, const Data& data) {
            checkData(model, data);
            checkTaskFits(task, model);
            Eigen::MatrixXd J = Eigen::MatrixXd::Zero(task.dim(), model.nv());
            task.update(model, data, J);
            return J;
          },
          py::arg("model"), py::arg("data"),
          "After forward_kinematics: caches the task's value and returns its (dim, nv) Jacobian.")
      .def("error",
           [](const Task& task) {
             Eigen::VectorXd e(task.dim());
             task.error(e);
             return e;
           })
      .def("row_softness",
           [](const Task& task) {
             Eigen::VectorXd s(task.dim());
             task.rowSoftness(s);
             return s;
           })
      .def(
          "frames_read",
          [](const Task& task) {
            return listOrNone([&](std::vector<int>& f) { return task.framesRead(f); });
          },
          "The frames update() reads, or None for any.")
      .def(
          "columns_written",
          [](const Task& task, const Model& model) {
            return listOrNone([&](std::vector<int>& c) { return task.columnsWritten(model, c); });
          },
          py::arg("model"), "The Jacobian columns update() may fill, or None for any.")
      .def("reference_is_valid", &Task::referenceIsValid)
      .def("reset_command", &Task::resetCommand)
      .def("__repr__", [](py::handle self) {
        const Task& task = self.cast<const Task&>();
        return std::string(py::str(py::type::handle_of(self).attr("__name__"))) + "('" +
               task.name() + "', dim=" + std::to_string(task.dim()) + ")";
      });

  py::class_<VectorTask, Task>(m, "VectorTask")
      .def_property_readonly("command_size", &VectorTask::commandSize)
      .def(
          "set_reference",
          [](VectorTask& task, const Eigen::Ref<const Eigen::VectorXd>& reference) {
            task.setReference(reference);
          },
          py::arg("reference"),
          "x_ref (command_size values); ValueError on a size mismatch. A non-finite value is "
          "kept and makes the next step report INVALID_REFERENCE.")
      .def_property_readonly("reference", &VectorTask::reference, py::return_value_policy::copy)
      .def_property_readonly("command", &VectorTask::command, py::return_value_policy::copy)
      .def(
          "set_command",
          [](VectorTask& task, const Eigen::Ref<const Eigen::VectorXd>& command) {
            if (command.size() != task.commandSize())
              throw py::value_error("task '" + task.name() + "': command has " +
                                    std::to_string(command.size()) + " entries, expected " +
                                    std::to_string(task.commandSize()));
            task.setCommand(command);
          },
          py::arg("command"))
      .def_property_readonly("value", &VectorTask::value, py::return_value_policy::copy,
                             "x cached by the last update()");

  py::class_<AxisTask, Task>(m, "AxisTask")
      .def("set_reference_axis", &AxisTask::setReferenceAxis, py::arg("axis"),
           "Normalised; ValueError for a zero or non-finite axis.")
      .def_property_readonly("reference_axis", &AxisTask::referenceAxis,
                             py::return_value_policy::copy)
      .def_property_readonly("command_axis", &AxisTask::commandAxis, py::return_value_policy::copy)
      .def("set_command_axis", &AxisTask::setCommandAxis, py::arg("axis"))
      .def_property_readonly("current_axis", &AxisTask::currentAxis, py::return_value_policy::copy)
      .def_property_readonly("auxiliary_rotation", &AxisTask::auxiliaryRotation,
                             py::return_value_policy::copy);

  // ---- the task classes; constructors take the C++ arguments in the same order ----
  const auto zero = Eigen::Vector3d::Zero().eval();
  const auto unit_z = Eigen::Vector3d::UnitZ().eval();

  py::class_<PositionTask, VectorTask> position(m, "PositionTask");
  position
      .def(py::init<const Model&, std::string_view, const Eigen::Vector3d&, std::string_view,
                    Axes>(),
           py::arg("model"), py::arg("frame"), py::arg("point_in_frame") = zero,
           py::arg("expressed_in") = "", py::arg("axes") = Axes(), py::keep_alive<1, 2>())
      .def_property_readonly("frame", &PositionTask::frame)
      .def_property_readonly("reference_frame", &PositionTask::referenceFrame)
      .def_property_readonly("point_in_frame", &PositionTask::pointInFrame,
                             py::return_value_policy::copy)
      .def_property_readonly("axes", &PositionTask::axes);

  py::class_<OrientationTask, Task> orientation(m, "OrientationTask");
  orientation
      .def(py::init<const Model&, std::string_view, std::string_view>(), py::arg("model"),
           py::arg("frame"), py::arg("expressed_in") = "", py::keep_alive<1, 2>())
      .def("set_reference",
           py::overload_cast<const Eigen::Matrix3d&>(&OrientationTask::setReference),
           py::arg("rotation"), "A 3x3 rotation; ValueError if a finite matrix is not one.")
      .def(
          "set_reference_quaternion",
          [](OrientationTask& task, double w, double x, double y, double z) {
            task.setReference(Eigen::Quaterniond(w, x, y, z));
          },
          py::arg("w"), py::arg("x"), py::arg("y"), py::arg("z"),
          "The quaternion w + xi + yj + zk, normalised; ValueError for a zero quaternion.")
      .def_property_readonly("reference", &OrientationTask::reference,
                             py::return_value_policy::copy)
      .def_property_readonly("command", &OrientationTask::command, py::return_value_policy::copy)
      .def("set_command", &OrientationTask::setCommand, py::arg("rotation"))
      .def_property_readonly("value", &OrientationTask::value, py::return_value_policy::copy)
      .def_property_readonly("frame", &OrientationTask::frame)
      .def_property_readonly("reference_frame", &OrientationTask::referenceFrame);

  py::class_<RelativePositionTask, VectorTask> relative(m, "RelativePositionTask");
  relative
      .def(py::init<const Model&, std::string_view, const Eigen::Vector3d&, std::string_view,
                    const Eigen::Vector3d&, std::string_view, Axes>(),
           py::arg("model"), py::arg("frame_b"), py::arg("point_b"), py::arg("frame_g"),
           py::arg("point_g"), py::arg("projected_in") = "", py::arg("axes") = Axes(),
           py::keep_alive<1, 2>())
      .def(py::init<const Model&, std::string_view, std::string_view, std::string_view, Axes>(),
           py::arg("model"), py::arg("frame_b"), py::arg("frame_g"), py::arg("projected_in") = "",
           py::arg("axes") = Axes(), py::keep_alive<1, 2>())
      .def_property_readonly("frame_b", &RelativePositionTask::frameB)
      .def_property_readonly("frame_g", &RelativePositionTask::frameG)
      .def_property_readonly("projection_frame", &RelativePositionTask::projectionFrame)
      .def_property_readonly("point_b", &RelativePositionTask::pointB,
                             py::return_value_policy::copy)
      .def_property_readonly("point_g", &RelativePositionTask::pointG,
                             py::return_value_policy::copy)
      .def_property_readonly("axes", &RelativePositionTask::axes);

  py::class_<Attitude1DTask, VectorTask> attitude_1d(m, "Attitude1DTask");
  attitude_1d
      .def(py::init<const Model&, std::string_view, const Eigen::Vector3d&, const FrameAxis&,
                    const Attitude1DOptions&>(),
           py::arg("model"), py::arg("frame"), py::arg("body_axis") = unit_z,
           py::arg("reference_direction") = FrameAxis{}, py::arg("options") = Attitude1DOptions{},
           py::keep_alive<1, 2>())
      .def("reset_held_axis", &Attitude1DTask::resetHeldAxis)
      .def_property_readonly("frame", &Attitude1DTask::frame)
      .def_property_readonly("reference_frame", &Attitude1DTask::referenceFrame)
      .def_property_readonly("body_axis", &Attitude1DTask::bodyAxis, py::return_value_policy::copy)
      .def_property_readonly("options", &Attitude1DTask::options, py::return_value_policy::copy)
      .def_property_readonly("angle", &Attitude1DTask::angle)
      .def_property_readonly("current_axis", &Attitude1DTask::currentAxis,
                             py::return_value_policy::copy)
      .def_property_readonly("reference_direction", &Attitude1DTask::referenceDirection,
                             py::return_value_policy::copy)
      .def_property_readonly("held_axis", &Attitude1DTask::heldAxis, py::return_value_policy::copy)
      .def_property_readonly("tilt_axis", &Attitude1DTask::tiltAxis, py::return_value_policy::copy)
      .def_property_readonly("pole_weight", &Attitude1DTask::poleWeight)
      .def_property_readonly("in_plane_angle", &Attitude1DTask::inPlaneAngle)
      .def_property_readonly("out_of_plane_angle", &Attitude1DTask::outOfPlaneAngle);

  py::class_<Attitude2DTask, AxisTask> attitude_2d(m, "Attitude2DTask");
  attitude_2d
      .def(py::init<const Model&, std::string_view, const Eigen::Vector3d&,
                    const Attitude2DOptions&>(),
           py::arg("model"), py::arg("frame"), py::arg("body_axis") = unit_z,
           py::arg("options") = Attitude2DOptions{}, py::keep_alive<1, 2>())
      .def_property_readonly("frame", &Attitude2DTask::frame)
      .def_property_readonly("body_axis", &Attitude2DTask::bodyAxis, py::return_value_policy::copy)
      .def_property_readonly("angle", &Attitude2DTask::angle)
      .def_property_readonly("alignment", &Attitude2DTask::alignment)
      .def_property_readonly("options", &Attitude2DTask::options, py::return_value_policy::copy);

  py::class_<CenterOfMassTask, VectorTask> center_of_mass(m, "CenterOfMassTask");
  center_of_mass
      .def(py::init<const Model&, Axes>(), py::arg("model"), py::arg("axes") = Axes(),
           py::keep_alive<1, 2>())
      .def_property_readonly("total_mass", &CenterOfMassTask::totalMass)
      .def_property_readonly("center_of_mass", &CenterOfMassTask::centerOfMass,
                             py::return_value_policy::copy)
      .def_property_readonly("axes", &CenterOfMassTask::axes);

  py::class_<JointTask, VectorTask> joint(m, "JointTask");
  joint
      .def(py::init<const Model&, const std::vector<std::string>&>(), py::arg("model"),
           py::arg("coordinates"), py::keep_alive<1, 2>())
      .def(py::init<const Model&>(), py::arg("model"), py::keep_alive<1, 2>(),
           "Every coordinate, in the model's order.")
      .def_property_readonly("coordinates", &JointTask::coordinates);

  py::class_<PoseTask, VectorTask> pose(m, "PoseTask");
  pose.def(py::init<const Model&, std::string_view, const Eigen::Vector3d&, std::string_view, Axes,
                    Axes>(),
           py::arg("model"), py::arg("frame"), py::arg("point_in_frame") = zero,
           py::arg("expressed_in") = "", py::arg("position_axes") = Axes(),
           py::arg("rotation_axes") = Axes(), py::keep_alive<1, 2>())
      // Both set_reference overloads: defining one here would hide VectorTask's.
      .def(
          "set_reference",
          [](PoseTask& task, const Eigen::Isometry3d& pose) { task.setReference(pose); },
          py::arg("pose"),
          "Both parts from a 4x4 pose of the frame in expressed_in's coordinates: the position "
          "reference is pose @ point_in_frame on position_axes, the rotation reference its "
          "rotation block.")
      .def(
          "set_reference",
          [](PoseTask& task, const Eigen::Ref<const Eigen::VectorXd>& position) {
            task.setReference(position);
          },
          py::arg("reference"),
          "The position reference only (command_size = position_rows values); ValueError on a "
          "size mismatch.")
      .def(
          "set_rotation_reference",
          [](PoseTask& task, const Eigen::Matrix3d& rotation) {
            task.setRotationReference(rotation);
          },
          py::arg("rotation"), "A 3x3 rotation; ValueError if a finite matrix is not one.")
      .def(
          "set_rotation_reference_quaternion",
          [](PoseTask& task, double w, double x, double y, double z) {
            task.setRotationReference(Eigen::Quaterniond(w, x, y, z));
          },
          py::arg("w"), py::arg("x"), py::arg("y"), py::arg("z"),
          "The quaternion w + xi + yj + zk, normalised; ValueError for a zero quaternion.")
      .def_property_readonly("rotation_reference", &PoseTask::rotationReference,
                             py::return_value_policy::copy)
      .def_property_readonly("rotation_command", &PoseTask::rotationCommand,
                             py::return_value_policy::copy)
      .def("set_rotation_command", &PoseTask::setRotationCommand, py::arg("rotation"))
      .def_property_readonly("rotation", &PoseTask::rotation, py::return_value_policy::copy,
                             "R_r^T R_f cached by the last update()")
      .def_property_readonly("position", &PoseTask::position, py::return_value_policy::copy,
                             "The point in expressed_in's coordinates (all three axes), cached "
                             "by the last update()")
      .def_property_readonly("frame", &PoseTask::frame)
      .def_property_readonly("reference_frame", &PoseTask::referenceFrame)
      .def_property_readonly("point_in_frame", &PoseTask::pointInFrame,
                             py::return_value_policy::copy)
      .def_property_readonly("position_axes", &PoseTask::positionAxes)
      .def_property_readonly("rotation_axes", &PoseTask::rotationAxes)
      .def_property_readonly("position_rows", &PoseTask::positionRows);

  py::class_<LookAtTask, Task> look_at(m, "LookAtTask");
  look_at
      .def(py::init<const Model&, std::string_view, const Eigen::Vector3d&, const Eigen::Vector3d&,
                    const std::vector<FramePoint>&, const LookAtOptions&>(),
           py::arg("model"), py::arg("frame"), py::arg("body_axis"), py::arg("eye_in_frame") = zero,
           py::arg("targets") = std::vector<FramePoint>{}, py::arg("options") = LookAtOptions{},
           py::keep_alive<1, 2>())
      .def("set_reference", &LookAtTask::setReference, py::arg("point"),
           "The world target (no target frames) or the world offset from the targets' mean. A "
           "non-finite point is kept and makes the next step report INVALID_REFERENCE.")
      .def_property_readonly("reference", &LookAtTask::reference, py::return_value_policy::copy)
      .def_property_readonly("command", &LookAtTask::command, py::return_value_policy::copy)
      .def("set_command", &LookAtTask::setCommand, py::arg("point"))
      .def_property_readonly("frame", &LookAtTask::frame)
      .def_property_readonly("body_axis", &LookAtTask::bodyAxis, py::return_value_policy::copy)
      .def_property_readonly("eye_in_frame", &LookAtTask::eyeInFrame, py::return_value_policy::copy)
      .def_property_readonly("eye_position", &LookAtTask::eyePosition,
                             py::return_value_policy::copy)
      .def_property_readonly("target_position", &LookAtTask::targetPosition,
                             py::return_value_policy::copy)
      .def_property_readonly("current_axis", &LookAtTask::currentAxis,
                             py::return_value_policy::copy)
      .def_property_readonly("line_of_sight", &LookAtTask::lineOfSight,
                             py::return_value_policy::copy)
      .def_property_readonly("angle", &LookAtTask::angle, "phi of the last update(), in [0, pi]")
      .def_property_readonly("alignment", &LookAtTask::alignment)
      .def_property_readonly("auxiliary_rotation", &LookAtTask::auxiliaryRotation,
                             py::return_value_policy::copy);

  // ---- the task set ----
  py::class_<TaskSet> task_set(m, "TaskSet");
  task_set.def(py::init<>());
  addFactory<PositionTask, std::string_view, const Eigen::Vector3d&, std::string_view, Axes>(
      task_set, position, "add_position_task", py::arg("frame"), py::arg("point_in_frame") = zero,
      py::arg("expressed_in") = "", py::arg("axes") = Axes());
  addFactory<OrientationTask, std::string_view, std::string_view>(
      task_set, orientation, "add_orientation_task", py::arg("frame"),
      py::arg("expressed_in") = "");
  addFactory<Attitude1DTask, std::string_view, const Eigen::Vector3d&, const FrameAxis&,
             const Attitude1DOptions&>(task_set, attitude_1d, "add_attitude_1d_task",
                                       py::arg("frame"), py::arg("body_axis") = unit_z,
                                       py::arg("reference_direction") = FrameAxis{},
                                       py::arg("options") = Attitude1DOptions{});
  addFactory<Attitude2DTask, std::string_view, const Eigen::Vector3d&, const Attitude2DOptions&>(
      task_set, attitude_2d, "add_attitude_2d_task", py::arg("frame"),
      py::arg("body_axis") = unit_z, py::arg("options") = Attitude2DOptions{});
  addFactory<PoseTask, std::string_view, const Eigen::Vector3d&, std::string_view, Axes, Axes>(
      task_set, pose, "add_pose_task", py::arg("frame"), py::arg("point_in_frame") = zero,
      py::arg("expressed_in") = "", py::arg("position_axes") = Axes(),
      py::arg("rotation_axes") = Axes());
  addFactory<LookAtTask, std::string_view, const Eigen::Vector3d&, const Eigen::Vector3d&,
             const std::vector<FramePoint>&, const LookAtOptions&>(
      task_set, look_at, "add_look_at_task", py::arg("frame"), py::arg("body_axis"),
      py::arg("eye_in_frame") = zero, py::arg("targets") = std::vector<FramePoint>{},
      py::arg("options") = LookAtOptions{});
  addFactory<CenterOfMassTask, Axes>(task_set, center_of_mass, "add_center_of_mass_task",
                                     py::arg("axes") = Axes());
  addFactory<JointTask, const std::vector<std::string>&>(task_set, joint, "add_joint_task",
                                                         py::arg("coordinates"));
  task_set.def(
      "add_joint_task",
      [](TaskSet& set, const Model& model) -> JointTask& { return set.add<JointTask>(model); },
      py::return_value_policy::reference_internal, py::keep_alive<1, 2>(), py::arg("model"));
  // Both constructors of RelativePositionTask under one name.
  addFactory<RelativePositionTask, std::string_view, const Eigen::Vector3d&, std::string_view,
             const Eigen::Vector3d&, std::string_view, Axes>(
      task_set, relative, "add_relative_position_task", py::arg("frame_b"), py::arg("point_b"),
      py::arg("frame_g"), py::arg("point_g"), py::arg("projected_in") = "",
      py::arg("axes") = Axes());
  addFactory<RelativePositionTask, std::string_view, std::string_view, std::string_view, Axes>(
      task_set, relative, "add_relative_position_task", py::arg("frame_b"), py::arg("frame_g"),
      py::arg("projected_in") = "", py::arg("axes") = Axes());

  task_set
      .def(
          "add",
          [](py::object self, py::handle cls, py::args args, py::kwargs kwargs) {
            if (!py::hasattr(cls, "_task_set_method"))
              throw py::type_error(
                  "TaskSet.add: the first argument must be a wbik task class "
                  "(PositionTask, ...), got " +
                  reprOf(cls));
            return self.attr(cls.attr("_task_set_method"))(*args, **kwargs);
          },
          py::arg("task_class"),
          "add(wbik.PositionTask, model, 'hand') is add_position_task(model, 'hand'): the task "
          "is made inside the set (C++ tasks.add<PositionTask>(model, \"hand\")).")
      .def(
          "attach_interval",
          [](TaskSet& set, Task& task, std::shared_ptr<Interval> interval) {
            if (!interval) throw py::type_error("attach_interval: the interval must not be None");
            const SharedInterval* holder = SharedInterval::holderOf(interval.get());
            if (holder && &holder->task() != &task)
              throw py::value_error("attach_interval: this interval is attached to task '" +
                                    holder->task().name() +
                                    "'; detach it first or make one interval per task");
            set.attachInterval<SharedInterval>(task, std::move(interval));
          },
          py::arg("task"), py::arg("interval"), py::keep_alive<3, 1>(),
          "Attaches interval to task (which must belong to this set), replacing an earlier one; "
          "ValueError for a foreign task or an unsuitable interval.")
      .def("detach_interval", &TaskSet::detachInterval, py::arg("task"))
      .def(
          "interval",
          [](const TaskSet& set, const Task& task) -> std::shared_ptr<Interval> {
            const auto* shared = dynamic_cast<const SharedInterval*>(set.interval(task));
            return shared ? shared->target() : nullptr;
          },
          py::arg("task"), "The interval attached to task, or None.")
      .def_property_readonly("num_tasks", &TaskSet::numTasks)
      .def("__len__", &TaskSet::numTasks)
      .def(
          "task",
          [](TaskSet& set, int i) -> Task& {
            if (i < 0 || i >= set.numTasks()) throw py::index_error("task index out of range");
            return set.task(i);
          },
          py::arg("index"), py::return_value_policy::reference_internal)
      .def(
          "__getitem__",
          [](TaskSet& set, int i) -> Task& {
            if (i < 0) i += set.numTasks();
            if (i < 0 || i >= set.numTasks()) throw py::index_error("task index out of range");
            return set.task(i);
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly("max_dim", &TaskSet::maxDim)
      .def_property_readonly("active_dim", &TaskSet::activeDim)
      .def(
          "row_offset",
          [](const TaskSet& set, int i) {
            if (i < 0 || i >= set.numTasks()) throw py::index_error("task index out of range");
            return set.rowOffset(i);
          },
          py::arg("index"))
      .def("frames_read",
           [](const TaskSet& set) {
             return listOrNone([&](std::vector<int>& f) { return set.framesRead(f); });
           })
      .def(
          "columns_written",
          [](const TaskSet& set, const Model& model) {
            return listOrNone([&](std::vector<int>& c) { return set.columnsWritten(model, c); });
          },
          py::arg("model"))
      .def("references_valid", &TaskSet::referencesValid)
      .def("reset_commands", &TaskSet::resetCommands)
      .def(
          "update",
          [](TaskSet& set, const Model& model, const Data& data) {
            checkData(model, data);
            checkTasksFit(set, model);
            Eigen::MatrixXd J = Eigen::MatrixXd::Zero(std::max(set.maxDim(), 0), model.nv());
            const int rows = set.update(model, data, J);
            return Eigen::MatrixXd(J.topRows(rows));
          },
          py::arg("model"), py::arg("data"),
          "Evaluates the active tasks; returns their stacked (active_dim, nv) Jacobian.")
      .def("error",
           [](const TaskSet& set) {
             Eigen::VectorXd e(set.activeDim());
             set.error(e);
             return e;
           })
      .def("row_softness",
           [](const TaskSet& set) {
             Eigen::VectorXd s(set.activeDim());
             set.rowSoftness(s);
             return s;
           })
      .def("has_intervals", &TaskSet::hasIntervals)
      .def(
          "apply_intervals",
          [](TaskSet& set, const Eigen::Ref<const Eigen::VectorXd>& gradient) {
            if (gradient.size() != set.activeDim())
              throw py::value_error("apply_intervals: the gradient needs active_dim = " +
                                    std::to_string(set.activeDim()) + " entries");
            set.applyIntervals(gradient);
          },
          py::arg("task_gradient"))
      .def("__repr__", [](const TaskSet& set) {
        std::string s = "TaskSet([";
        for (int i = 0; i < set.numTasks(); ++i)
          s += (i ? ", '" : "'") + set.task(i).name() + "'";
        return s + "])";
      });
}

}  // namespace wbik::python
