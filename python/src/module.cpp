// The `wbik` Python module: the C++ API with snake_case names (docs/python.md has the mapping).

#include "bindings.hpp"

PYBIND11_MODULE(wbik, m) {
  namespace py = pybind11;
  m.doc() =
      "Whole-body inverse kinematics with task intervals (Gienger, Janssen, Goerick 2005).\n"
      "The C++ library wbik with numpy arrays; see docs/python.md.";
  m.attr("__version__") = WBIK_VERSION;
  wbik::python::bindModel(m);
  wbik::python::bindKinematics(m);
  wbik::python::bindTasks(m);
  wbik::python::bindIntervals(m);
  wbik::python::bindSolver(m);
  wbik::python::bindTrajectoryRecorder(m);
  wbik::python::bindCollision(m);
}
