// Displacement intervals (Section IV). Made in Python and attached with
// TaskSet.attach_interval(task, interval); the Python object stays valid when the interval is
// replaced or detached (the set holds it through a SharedInterval).

#include "bindings.hpp"

namespace wbik::python {

namespace {
std::string rateRepr(const DisplacementInterval& interval) {
  return ", rate=" + reprOf(py::cast(interval.rate())) +
         ", dt=" + reprOf(py::cast(interval.controlPeriod())) + ")";
}
}  // namespace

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
      .def_readonly_static("DEFAULT_CROSSING_TIME", &DisplacementInterval::kDefaultCrossingTime,
                           "s: without max_speed, the command crosses the narrowest width of "
                           "its interval in no less than this")
      .def_property("rate", &DisplacementInterval::rate, &DisplacementInterval::setRate,
                    "eq. 10/11 per second: alpha = rate * dt (x^2 / (H s))")
      .def("set_rate", &DisplacementInterval::setRate, py::arg("rate"))
      .def_property("dt", &DisplacementInterval::controlPeriod,
                    &DisplacementInterval::setControlPeriod, "the control period in s")
      .def("set_dt", &DisplacementInterval::setControlPeriod, py::arg("dt"))
      .def_property("max_speed", &DisplacementInterval::maxSpeed,
                    &DisplacementInterval::setMaxSpeed,
                    "speed cap of the command (m/s, rad/s); by default the narrowest width / "
                    "DEFAULT_CROSSING_TIME")
      .def("set_max_speed", &DisplacementInterval::setMaxSpeed, py::arg("max_speed"))
      .def("use_default_max_speed", &DisplacementInterval::useDefaultMaxSpeed)
      .def_property_readonly("step_width", &DisplacementInterval::stepWidth,
                             "alpha of eq. 10/11 per step: rate * dt")
      .def_property_readonly("max_step", &DisplacementInterval::maxStep,
                             "longest step of one apply(): max_speed * dt")
      .def_property("slow_down_band", &DisplacementInterval::slowDownBand,
                    &DisplacementInterval::setSlowDownBand)
      .def("set_slow_down_band", &DisplacementInterval::setSlowDownBand, py::arg("fraction"));

  py::class_<VectorInterval, DisplacementInterval, std::shared_ptr<VectorInterval>>(
      m, "VectorInterval")
      .def_property_readonly("displacement", &VectorInterval::displacement,
                             py::return_value_policy::copy,
                             "x_cmd - x_ref after the last apply() (empty before bind)");

  py::class_<BoxInterval, VectorInterval, std::shared_ptr<BoxInterval>>(m, "BoxInterval")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&, double, double>(),
           py::arg("half_sizes"), py::arg("rate"), py::arg("dt"),
           "The symmetric box [-half_sizes, half_sizes] (Fig. 4); alpha = rate * dt.")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&,
                    const Eigen::Ref<const Eigen::VectorXd>&, double, double>(),
           py::arg("lower"), py::arg("upper"), py::arg("rate"), py::arg("dt"),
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
               rateRepr(b);
      });

  py::class_<ScalarInterval, BoxInterval, std::shared_ptr<ScalarInterval>>(m, "ScalarInterval")
      .def(py::init<double, double, double, double>(), py::arg("lower"), py::arg("upper"),
           py::arg("rate"), py::arg("dt"), "x_cmd in [x_ref + lower, x_ref + upper], lower <= 0 <= upper.")
      .def("set_limits", &ScalarInterval::setLimits, py::arg("lower"), py::arg("upper"))
      .def_property_readonly("lower", &ScalarInterval::lower)
      .def_property_readonly("upper", &ScalarInterval::upper)
      .def_property_readonly("offset", &ScalarInterval::offset)
      .def("__repr__", [](const ScalarInterval& s) {
        return "ScalarInterval(lower=" + reprOf(py::cast(s.lower())) +
               ", upper=" + reprOf(py::cast(s.upper())) +
               rateRepr(s);
      });

  py::class_<EllipsoidInterval, VectorInterval, std::shared_ptr<EllipsoidInterval>>(
      m, "EllipsoidInterval")
      .def(py::init<const Eigen::Ref<const Eigen::VectorXd>&, double, double>(),
           py::arg("radii"), py::arg("rate"), py::arg("dt"))
      .def("set_radii", &EllipsoidInterval::setRadii, py::arg("radii"))
      .def_property_readonly("radii", &EllipsoidInterval::radii, py::return_value_policy::copy)
      .def("__repr__", [](const EllipsoidInterval& e) {
        return "EllipsoidInterval(radii=" + reprOf(py::cast(e.radii()).attr("tolist")()) +
               rateRepr(e);
      });

  py::class_<ConeInterval, DisplacementInterval, std::shared_ptr<ConeInterval>>(m, "ConeInterval")
      .def(py::init<double, double, double>(), py::arg("max_angle"), py::arg("rate"),
           py::arg("dt"),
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
               rateRepr(c);
      });
}

}  // namespace wbik::python
