// Costs, the solver with its options and status, and the low-pass trajectory.

#include <chrono>
#include <sstream>
#include <variant>

#include "bindings.hpp"

namespace wbik::python {

namespace {

std::string boolRepr(bool b) {
  return b ? "True" : "False";
}

std::string doubleRepr(double v) {
  return reprOf(py::float_(v));
}

std::string stepCodeName(StepCode code) {
  return std::string(py::str(py::cast(code).attr("name")));
}

std::string optionsRepr(const SolverOptions& o) {
  return "SolverOptions(gain=" + doubleRepr(o.gain) +
         ", null_space_step=" + doubleRepr(o.null_space_step) +
         ", singular_threshold=" + doubleRepr(o.singular_threshold) +
         ", max_damping=" + doubleRepr(o.max_damping) +
         ", unbounded_revolute_range=" + doubleRepr(o.unbounded_revolute_range) +
         ", unbounded_prismatic_range=" + doubleRepr(o.unbounded_prismatic_range) +
         ", clamp_velocity=" + boolRepr(o.clamp_velocity) +
         ", clamp_position=" + boolRepr(o.clamp_position) +
         ", position_margin=" + doubleRepr(o.position_margin) +
         ", update_data_after_step=" + boolRepr(o.update_data_after_step) + ")";
}

std::string statusRepr(const SolverStatus& s) {
  return "SolverStatus(code=StepCode." + stepCodeName(s.code) +
         ", task_rows=" + std::to_string(s.task_rows) +
         ", min_singular_value=" + doubleRepr(s.min_singular_value) +
         ", damping=" + doubleRepr(s.damping) + ", damped=" + boolRepr(s.damped) +
         ", velocity_clamped=" + boolRepr(s.velocity_clamped) +
         ", position_clamped=" + boolRepr(s.position_clamped) + ")";
}

void checkData(const Model& model, const Data& data) {
  if (static_cast<int>(data.frame_pose.size()) != model.numFrames() ||
      static_cast<int>(data.joint_pose.size()) != model.numJoints())
    throw py::value_error("data was made for another model (Data(model) sizes its buffers)");
}

/// The solver with the model it was built for, so that step() can check a Data's sizes.
/// (wbik::Solver keeps the model by reference and does not expose it.)
struct PySolver : Solver {
  PySolver(const Model& model, TaskSet& tasks, const Cost* cost, const SolverOptions& options)
      : Solver(model, tasks, cost, options), model(&model) {}
  const Model* model;
};

/// LowPassTrajectory<Order> for every Order of the template, chosen at run time.
template <std::size_t... I>
std::variant<LowPassTrajectory<int(I) + 1>...> trajectoryVariant(std::index_sequence<I...>);
using AnyTrajectory = decltype(trajectoryVariant(std::make_index_sequence<8>()));

template <std::size_t... I>
AnyTrajectory makeTrajectory(int order, double time_constant, double max_speed, double initial,
                             std::index_sequence<I...>) {
  AnyTrajectory result{std::in_place_index<0>, time_constant, max_speed, initial};
  const bool known = ((order == int(I) + 1 &&
                       (result.template emplace<I>(time_constant, max_speed, initial), true)) ||
                      ...);
  if (!known)
    throw py::value_error("LowPassTrajectory: order must be in [1, 8], got " +
                          std::to_string(order));
  return result;
}

struct PyTrajectory {
  AnyTrajectory filter;
  template <class F>
  decltype(auto) visit(F&& f) {
    return std::visit(std::forward<F>(f), filter);
  }
  template <class F>
  decltype(auto) visit(F&& f) const {
    return std::visit(std::forward<F>(f), filter);
  }
};

/// A cost of another model would read frames or coordinates past the end of Data's arrays.
void checkCostModel(const Cost& cost, const Model& model) {
  if (cost.modelId() != 0 && cost.modelId() != model.id())
    throw py::value_error("the cost was made for another model than the one given");
}

// The Cost interface, also bound again on subclasses whose own overloads would hide it.
double costValue(const Cost& cost, const Model& model, const Data& data,
                 const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkCostModel(cost, model);
  checkData(model, data);
  if (q.size() != model.nq()) throw py::value_error("q must have nq entries");
  return cost.value(model, data, q);
}

Eigen::VectorXd costGradient(const Cost& cost, const Model& model, const Data& data,
                             const Eigen::Ref<const Eigen::VectorXd>& q) {
  checkCostModel(cost, model);
  checkData(model, data);
  if (q.size() != model.nq()) throw py::value_error("q must have nq entries");
  Eigen::VectorXd g(model.nv());
  cost.gradient(model, data, q, g);
  return g;
}

}  // namespace

void bindSolver(py::module_& m) {
  // ---- costs ----
  py::class_<Cost>(m, "Cost")
      .def("value", &costValue, py::arg("model"), py::arg("data"), py::arg("q"))
      .def("gradient", &costGradient, py::arg("model"), py::arg("data"), py::arg("q"),
           "(dH/dq)^T, nv entries")
      .def("frames_read", [](const Cost& cost) -> py::object {
        std::vector<int> frames;
        if (!cost.framesRead(frames)) return py::none();
        return py::cast(frames);
      });

  py::class_<JointLimitCost, Cost>(m, "JointLimitCost")
      .def(py::init<const Model&>(), py::arg("model"))
      // The Cost interface again: the overloads below would hide it.
      .def("value", &costValue, py::arg("model"), py::arg("data"), py::arg("q"))
      .def("gradient", &costGradient, py::arg("model"), py::arg("data"), py::arg("q"))
      .def("set_weights", &JointLimitCost::setWeights, py::arg("weights"))
      .def_property_readonly("weights", &JointLimitCost::weights, py::return_value_policy::copy)
      .def(
          "value",
          [](const JointLimitCost& cost, const Eigen::Ref<const Eigen::VectorXd>& q) {
            if (q.size() != cost.nq()) throw py::value_error("q must have nq entries");
            return cost.value(q);
          },
          py::arg("q"), "H(q) of eq. 4")
      .def(
          "gradient",
          [](const JointLimitCost& cost, const Eigen::Ref<const Eigen::VectorXd>& q) {
            if (q.size() != cost.nq()) throw py::value_error("q must have nq entries");
            Eigen::VectorXd g(cost.weights().size());
            cost.gradient(q, g);
            return g;
          },
          py::arg("q"), "(dH/dq)^T of eq. 4");

  // ---- the solver ----
  py::class_<SolverOptions>(m, "SolverOptions")
      .def(py::init<>())
      .def_readwrite("gain", &SolverOptions::gain)
      .def_readwrite("null_space_step", &SolverOptions::null_space_step)
      .def_readwrite("singular_threshold", &SolverOptions::singular_threshold)
      .def_readwrite("max_damping", &SolverOptions::max_damping)
      .def_readwrite("unbounded_revolute_range", &SolverOptions::unbounded_revolute_range)
      .def_readwrite("unbounded_prismatic_range", &SolverOptions::unbounded_prismatic_range)
      .def_readwrite("clamp_velocity", &SolverOptions::clamp_velocity)
      .def_readwrite("clamp_position", &SolverOptions::clamp_position)
      .def_readwrite("position_margin", &SolverOptions::position_margin)
      .def_readwrite("acceleration_limits", &SolverOptions::acceleration_limits,
                     "nv entries > 0 (inf: none for one), or empty for none")
      .def_readwrite("update_data_after_step", &SolverOptions::update_data_after_step,
                     "forward kinematics again at the returned q (off: data keeps the start's)")
      .def("__repr__", &optionsRepr);

  // ---- what the joint limits did in a step (docs/limits.md) ----
  py::enum_<LimitKind>(m, "LimitKind")
      .value("POSITION", LimitKind::Position)
      .value("VELOCITY", LimitKind::Velocity)
      .value("ACCELERATION", LimitKind::Acceleration);
  py::enum_<BoundSide>(m, "BoundSide")
      .value("LOWER", BoundSide::Lower)
      .value("UPPER", BoundSide::Upper);
  py::class_<SaturatedCoordinate>(m, "SaturatedCoordinate")
      .def_readonly("dof", &SaturatedCoordinate::dof)
      .def_readonly("limit", &SaturatedCoordinate::limit)
      .def_readonly("side", &SaturatedCoordinate::side)
      .def("__repr__", [](const SaturatedCoordinate& c) {
        return "SaturatedCoordinate(dof=" + std::to_string(c.dof) + ", limit=" + toString(c.limit) +
               ", side=" + (c.side == BoundSide::Upper ? "upper" : "lower") + ")";
      });
  py::class_<SaturationReport>(m, "SaturationReport")
      .def_readonly("task_scale", &SaturationReport::task_scale,
                    "the smallest task scale (1: the tasks are met as without limits)")
      .def_property_readonly(
          "task_scales",
          [](const SaturationReport& r) {
            return std::vector<double>(r.task_scales.begin(), r.task_scales.end());
          },
          "the scale of each of the first 16 tasks of the task set (1 for inactive ones)")
      .def_readonly("first_scaled_task", &SaturationReport::first_scaled_task)
      .def_readonly("rank_lost", &SaturationReport::rank_lost)
      .def_readonly("full_null_space", &SaturationReport::full_null_space)
      .def_readonly("count", &SaturationReport::count)
      .def_property_readonly(
          "coordinates",
          [](const SaturationReport& r) {
            return std::vector<SaturatedCoordinate>(r.coordinates.begin(),
                                                    r.coordinates.begin() + r.listed());
          },
          "the saturated coordinates in the order the solve fixed them")
      .def("active", &SaturationReport::active)
      .def(
          "describe",
          [](const SaturationReport& r, const std::vector<std::string>& names) {
            return toString(r, names);
          },
          py::arg("names"), "the log line of wbik::toString, e.g. with model.dof_names");

  py::enum_<StepCode>(m, "StepCode")
      .value("OK", StepCode::Ok)
      .value("INVALID_CONFIGURATION", StepCode::InvalidConfiguration)
      .value("INVALID_REFERENCE", StepCode::InvalidReference)
      .value("INVALID_TIME_STEP", StepCode::InvalidTimeStep)
      .value("INVALID_VELOCITY", StepCode::InvalidVelocity)
      .value("SIZE_MISMATCH", StepCode::SizeMismatch)
      .value("TASK_SET_CHANGED", StepCode::TaskSetChanged)
      .value("NUMERICAL_FAILURE", StepCode::NumericalFailure)
      .value("INVALID_GRADIENT", StepCode::InvalidGradient)
      .value("NON_FINITE_VELOCITY", StepCode::NonFiniteVelocity)
      .value("FOREIGN_DATA", StepCode::ForeignData);
  // A cast, not py::overload_cast: toString also has a template overload (SaturationReport).
  m.def("to_string", static_cast<const char* (*)(StepCode)>(&toString), py::arg("code"),
        "What a StepCode means, in words.");

  py::class_<DistanceReport>(m, "DistanceReport")
      .def_readonly("pairs", &DistanceReport::pairs, "pairs within the influence distance")
      .def_readonly("active", &DistanceReport::active, "rows held at their bound by the solve")
      .def_readonly("closest_pair", &DistanceReport::closest_pair,
                    "-1 when no pair was within the influence distance")
      .def_readonly("closest_distance", &DistanceReport::closest_distance)
      .def_readonly("met", &DistanceReport::met,
                    "every row's bound holds for the returned velocity")
      .def_readonly("scale", &DistanceReport::scale)
      .def("__repr__", [](const DistanceReport& d) {
        return "DistanceReport(pairs=" + std::to_string(d.pairs) +
               ", active=" + std::to_string(d.active) +
               ", closest_pair=" + std::to_string(d.closest_pair) +
               ", closest_distance=" + doubleRepr(d.closest_distance) + ", met=" + boolRepr(d.met) +
               ", scale=" + doubleRepr(d.scale) + ")";
      });
  py::class_<SolverStatus>(m, "SolverStatus")
      .def(py::init<>())
      .def_readwrite("code", &SolverStatus::code)
      .def_readwrite("task_rows", &SolverStatus::task_rows)
      .def_readwrite("min_singular_value", &SolverStatus::min_singular_value)
      .def_readwrite("damping", &SolverStatus::damping)
      .def_readwrite("damped", &SolverStatus::damped)
      .def_readwrite("velocity_clamped", &SolverStatus::velocity_clamped)
      .def_readwrite("position_clamped", &SolverStatus::position_clamped)
      .def_readonly("saturation", &SolverStatus::saturation)
      .def_readonly("distances", &SolverStatus::distances)
      .def("ok", &SolverStatus::ok)
      .def("__bool__", &SolverStatus::ok)
      .def("__repr__", &statusRepr);

  py::class_<PySolver>(m, "Solver")
      .def(py::init([](const Model& model, TaskSet& tasks, const Cost* cost,
                       const SolverOptions& options) {
             checkTasksFit(tasks, model);
             const auto* limits = dynamic_cast<const JointLimitCost*>(cost);
             if (limits && limits->weights().size() != model.nv())
               throw py::value_error("the joint-limit cost was made for a model with " +
                                     std::to_string(limits->weights().size()) +
                                     " coordinates, the solver's has " +
                                     std::to_string(model.nv()));
             auto solver = std::make_unique<PySolver>(model, tasks, cost, options);
             PyWeightedCostSum::markInSolver(cost);
             return solver;
           }),
           py::arg("model"), py::arg("tasks"), py::arg("cost") = nullptr,
           py::arg("options") = SolverOptions{}, py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           py::keep_alive<1, 4>(),
           "cost may be None. The solver keeps model, tasks and cost alive. ValueError for bad "
           "options.")
      .def_property(
          "options", [](const PySolver& s) { return s.options(); }, &Solver::setOptions,
          "A copy of the options; assign a changed copy (checked, ValueError on bad values).")
      .def("set_options", &Solver::setOptions, py::arg("options"))
      .def("set_held_out", &Solver::setHeldOut, py::arg("dof_names"),
           "Coordinates the IK must not drive; ModelError for unknown names.")
      .def(
          "held_out",
          [](const PySolver& s, int dof) {
            if (dof < 0 || dof >= s.model->nv())
              throw py::index_error("coordinate index out of range");
            return s.heldOut(dof);
          },
          py::arg("dof"))
      .def("set_inverse_weights", &Solver::setInverseWeights, py::arg("inverse_weights"))
      .def("set_collision_constraint", &Solver::setCollisionConstraint, py::arg("constraint"),
           py::keep_alive<1, 2>(),
           "Hard distance constraints kept above every task in step() (None removes them). "
           "ModelError for a constraint of another model. The solver keeps it alive.")
      .def_property_readonly("inverse_weights", &Solver::inverseWeights,
                             py::return_value_policy::copy)
      .def(
          "step",
          [](PySolver& solver, Data& data, const py::handle& q_object, double dt) {
            Eigen::Map<Eigen::VectorXd> q = inPlaceVector(q_object, "q");
            checkData(*solver.model, data);
            py::gil_scoped_release release;
            return solver.step(data, q, dt);
          },
          py::arg("data"), py::arg("q").noconvert(), py::arg("dt"),
          "One closed-loop step; q (a 1-D contiguous float64 numpy array) is updated in place, "
          "only when the returned status is ok. Releases the GIL.")
      .def(
          "step",
          [](PySolver& solver, Data& data, const py::handle& q_object, double dt,
             const Eigen::Ref<const Eigen::VectorXd>& held_out_velocity) {
            Eigen::Map<Eigen::VectorXd> q = inPlaceVector(q_object, "q");
            checkData(*solver.model, data);
            py::gil_scoped_release release;
            return solver.step(data, q, dt, held_out_velocity);
          },
          py::arg("data"), py::arg("q").noconvert(), py::arg("dt"), py::arg("held_out_velocity"),
          "As step(data, q, dt), with the velocities of the held-out coordinates (nv entries).")
      .def(
          "solve",
          [](PySolver& solver, const Eigen::Ref<const Eigen::MatrixXd>& J,
             const Eigen::Ref<const Eigen::VectorXd>& xdot,
             const Eigen::Ref<const Eigen::VectorXd>& gradient) {
            Eigen::VectorXd qdot = Eigen::VectorXd::Zero(solver.model->nv());
            SolverStatus status;
            {
              py::gil_scoped_release release;
              status = solver.solve(J, xdot, gradient, qdot);
            }
            return py::make_tuple(status, qdot);
          },
          py::arg("jacobian"), py::arg("xdot"), py::arg("gradient"),
          "qdot = J# xdot - alpha N W^-1 gradient (eq. 2) for a given J; returns (status, qdot).")
      .def_property_readonly("kinematic_subset", &Solver::kinematicSubset,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("jacobian", &Solver::jacobian,
                             py::return_value_policy::reference_internal,
                             "Read-only view of the last step's buffer")
      .def_property_readonly(
          "joint_velocity",
          [](const PySolver& s) -> const Eigen::VectorXd& { return s.jointVelocity(); },
          py::return_value_policy::reference_internal)
      .def_property_readonly("task_error", &Solver::taskError,
                             py::return_value_policy::reference_internal)
      .def_property_readonly("task_gradient", &Solver::taskGradient,
                             py::return_value_policy::reference_internal)
      .def_property_readonly(
          "model", [](const PySolver& s) -> const Model& { return *s.model; },
          py::return_value_policy::reference_internal);

  // Runs `count` steps in C++ and returns the seconds they took: the reference the Python loop
  // is compared with to measure the binding's overhead (docs/python.md).
  m.def(
      "_time_steps",
      [](PySolver& solver, Data& data, const py::handle& q_object, double dt, int count) {
        Eigen::Map<Eigen::VectorXd> q = inPlaceVector(q_object, "q");
        checkData(*solver.model, data);
        py::gil_scoped_release release;
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < count; ++i)
          solver.step(data, q, dt);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      },
      py::arg("solver"), py::arg("data"), py::arg("q").noconvert(), py::arg("dt"),
      py::arg("count"));

  // ---- trajectories ----
  py::class_<PyTrajectory>(m, "LowPassTrajectory")
      .def(py::init([](double time_constant, double max_speed, double initial, int order) {
             return PyTrajectory{makeTrajectory(order, time_constant, max_speed, initial,
                                                std::make_index_sequence<8>())};
           }),
           py::arg("time_constant"), py::arg("max_speed"), py::arg("initial") = 0.0,
           py::arg("order") = 3,
           "C++ LowPassTrajectory<order>: a chain of order lags of time constant T, the first "
           "rate limited to max_speed; starts at rest at initial.")
      .def_property_readonly(
          "order",
          [](const PyTrajectory& t) {
            return t.visit([](const auto& f) { return std::decay_t<decltype(f)>::order; });
          })
      .def(
          "reset", [](PyTrajectory& t, double x) { t.visit([x](auto& f) { f.reset(x); }); },
          py::arg("x"))
      .def(
          "step",
          [](PyTrajectory& t, double target, double dt) {
            return t.visit([=](auto& f) { return f.step(target, dt); });
          },
          py::arg("target"), py::arg("dt"), "Advances by dt towards target; returns the value.")
      .def_property_readonly(
          "value",
          [](const PyTrajectory& t) { return t.visit([](const auto& f) { return f.value(); }); })
      .def_property_readonly(
          "velocity",
          [](const PyTrajectory& t) { return t.visit([](const auto& f) { return f.velocity(); }); })
      .def_property_readonly("acceleration",
                             [](const PyTrajectory& t) {
                               return t.visit([](const auto& f) { return f.acceleration(); });
                             })
      .def_property_readonly(
          "target",
          [](const PyTrajectory& t) { return t.visit([](const auto& f) { return f.target(); }); })
      .def(
          "settled",
          [](const PyTrajectory& t, double tolerance) {
            return t.visit([=](const auto& f) { return f.settled(tolerance); });
          },
          py::arg("tolerance"))
      .def_property_readonly("time_constant",
                             [](const PyTrajectory& t) {
                               return t.visit([](const auto& f) { return f.timeConstant(); });
                             })
      .def_property_readonly(
          "max_speed",
          [](const PyTrajectory& t) { return t.visit([](const auto& f) { return f.maxSpeed(); }); })
      .def_property_readonly("stages", [](const PyTrajectory& t) {
        return t.visit([](const auto& f) {
          return std::vector<double>(f.stages().begin(), f.stages().end());
        });
      });
}

}  // namespace wbik::python
