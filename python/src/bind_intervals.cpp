// Displacement intervals (Section IV). Made in Python and attached with
// TaskSet.attach_interval(task, interval); the Python object stays valid when the interval is
// replaced or detached (the set holds it through a SharedInterval).

#include "bindings.hpp"

namespace wbik::python {

void bindIntervals(py::module_& m) {
  py::class_<Interval, std::shared_ptr<Interval>>(m, "Interval")
      .def(
          "bind",
          [](Interval& interval, Task& task) {
            const SharedInterval* holder = SharedInterval::holderOf(&interval);
            if (holder && &holder->task() != &task)
              throw py::value_error("bind: this interval is attached to task '" +
                                    holder->task().name() + "'; detach it first");
            interval.bind(task);
          },
          py::arg("task"), py::keep_alive<1, 2>(),
          "Binds to the task it displaces (TaskSet.attach_interval does this); ValueError for "
          "a task of the wrong kind or size.")
      .def(
          "apply",
          [](Interval& interval, const Eigen::Ref<const Eigen::VectorXd>& task_gradient) {
            // The C++ call reads the bound task's rows without checking the size.
            Eigen::Index needed = 0;
            if (const auto* v = dynamic_cast<const VectorInterval*>(&interval))
              needed = v->displacement().size();
            else if (dynamic_cast<const ConeInterval*>(&interval))
              needed = 2;
            if (task_gradient.size() < needed)
              throw py::value_error("apply: the task gradient needs " + std::to_string(needed) +
                                    " entries, got " + std::to_string(task_gradient.size()));
            interval.apply(task_gradient);
          },
          py::arg("task_gradient"),
          "One step of eq. 10/11 with dH/dx of the bound task's rows; sets the task's command.")
      .def("reset", &Interval::reset, "Zero displacement: the command is the reference again.");

  py::class_<DisplacementInterval, Interval, std::shared_ptr<DisplacementInterval>>(
      m, "DisplacementInterval")
      .def_property("step_width", &DisplacementInterval::stepWidth,
                    &DisplacementInterval::setStepWidth)
      .def("set_step_width", &DisplacementInterval::setStepWidth, py::arg("step_width"))
      .def_property("max_step", &DisplacementInterval::maxStep, &DisplacementInterval::setMaxStep)
      .def("set_max_step", &DisplacementInterval::setMaxStep, py::arg("max_step"))
      .def_property("slow_down_band", &DisplacementInterval::slowDownBand,
                    &DisplacementInterval::setSlowDownBand)
      .def("set_slow_down_band", &DisplacementInterval::setSlowDownBand, py::arg("fraction"));

  py::class_<VectorInterval, DisplacementInterval, std::shared_ptr<VectorInterval>>(
      m, "VectorInterval")
      .def_property_readonly("displacement", &VectorInterval::displacement,
                             py::return_value_policy::copy,
                             "x_cmd - x_ref after the last apply() (empty before bind)");

  py::class_<BoxInterval, VectorInterval, std::shared_ptr<BoxInterval>>(m, "BoxInterval")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&, double>(), py::arg("half_sizes"),
           py::arg("step_width"), "The symmetric box [-half_sizes, half_sizes] (Fig. 4).")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&,
                    const Eigen::Ref<const Eigen::VectorXd>&, double>(),
           py::arg("lower"), py::arg("upper"), py::arg("step_width"),
           "The box [lower, upper] around the reference, lower <= 0 <= upper.")
      .def("set_half_sizes", &BoxInterval::setHalfSizes, py::arg("half_sizes"))
      .def("set_limits", &BoxInterval::setLimits, py::arg("lower"), py::arg("upper"))
      .def_property_readonly("lower_limits", &BoxInterval::lowerLimits,
                             py::return_value_policy::copy)
      .def_property_readonly("upper_limits", &BoxInterval::upperLimits,
                             py::return_value_policy::copy)
      .def("__repr__", [](const BoxInterval& b) {
        return "BoxInterval(lower=" + reprOf(py::cast(b.lowerLimits()).attr("tolist")()) +
               ", upper=" + reprOf(py::cast(b.upperLimits()).attr("tolist")()) +
               ", step_width=" + reprOf(py::cast(b.stepWidth())) + ")";
      });

  py::class_<ScalarInterval, BoxInterval, std::shared_ptr<ScalarInterval>>(m, "ScalarInterval")
      .def(py::init<double, double, double>(), py::arg("lower"), py::arg("upper"),
           py::arg("step_width"), "x_cmd in [x_ref + lower, x_ref + upper], lower <= 0 <= upper.")
      .def("set_limits", &ScalarInterval::setLimits, py::arg("lower"), py::arg("upper"))
      .def_property_readonly("lower", &ScalarInterval::lower)
      .def_property_readonly("upper", &ScalarInterval::upper)
      .def_property_readonly("offset", &ScalarInterval::offset)
      .def("__repr__", [](const ScalarInterval& s) {
        return "ScalarInterval(lower=" + reprOf(py::cast(s.lower())) +
               ", upper=" + reprOf(py::cast(s.upper())) +
               ", step_width=" + reprOf(py::cast(s.stepWidth())) + ")";
      });

  py::class_<EllipsoidInterval, VectorInterval, std::shared_ptr<EllipsoidInterval>>(
      m, "EllipsoidInterval")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&, double>(), py::arg("radii"),
           py::arg("step_width"))
      .def("set_radii", &EllipsoidInterval::setRadii, py::arg("radii"))
      .def_property_readonly("radii", &EllipsoidInterval::radii, py::return_value_policy::copy)
      .def("__repr__", [](const EllipsoidInterval& e) {
        return "EllipsoidInterval(radii=" + reprOf(py::cast(e.radii()).attr("tolist")()) +
               ", step_width=" + reprOf(py::cast(e.stepWidth())) + ")";
      });

  py::class_<ConeInterval, DisplacementInterval, std::shared_ptr<ConeInterval>>(m, "ConeInterval")
      .def(py::init<double, double>(), py::arg("max_angle"), py::arg("step_width"),
           "The cone of half-angle max_angle (rad) about an axis task's reference (eq. 11-13).")
      .def_property("max_angle", &ConeInterval::maxAngle, &ConeInterval::setMaxAngle)
      .def("set_max_angle", &ConeInterval::setMaxAngle, py::arg("max_angle"))
      .def_property_readonly("command_axis", &ConeInterval::commandAxis,
                             py::return_value_policy::copy)
      .def_property_readonly("reference_axis", &ConeInterval::referenceAxis,
                             py::return_value_policy::copy)
      .def_property_readonly("displacement_angle", &ConeInterval::displacementAngle)
      .def("__repr__", [](const ConeInterval& c) {
        return "ConeInterval(max_angle=" + reprOf(py::cast(c.maxAngle())) +
               ", step_width=" + reprOf(py::cast(c.stepWidth())) + ")";
      });
}

}  // namespace wbik::python
