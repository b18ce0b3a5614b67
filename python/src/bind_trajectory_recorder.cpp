// TrajectoryRecorder: a motion recorded for the browser viewer (docs/viewer.md), from Python.

#include <sstream>

#include "bindings.hpp"

namespace wbik::python {

namespace {

// Box orientations come from numpy as 3x3 rotation matrices (quaternion order conventions
// differ between Python libraries; a matrix is unambiguous).
Eigen::Quaterniond rotationOrThrow(const Eigen::Matrix3d& r) {
  if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      r.determinant() < 0.0)
    throw py::value_error("orientation must be a 3x3 rotation matrix (orthonormal, det +1)");
  return Eigen::Quaterniond(r);
}

std::string recordersJson(const std::vector<const TrajectoryRecorder*>& recorders) {
  std::ostringstream out;
  TrajectoryRecorder::write(out, recorders);
  return out.str();
}

}  // namespace

void bindTrajectoryRecorder(py::module_& m) {
  py::class_<TrajectoryRecorder>(m, "TrajectoryRecorder",
                                 "Records time, q, frame poses, costs, intervals and the solver "
                                 "status per sample; allocation-free after reserve().")
      .def(py::init<const Model&, std::string>(), py::arg("model"), py::arg("name") = "trajectory",
           py::keep_alive<1, 2>())
      .def_readonly_static("FORMAT_VERSION", &TrajectoryRecorder::kFormatVersion)
      .def("set_urdf_text", &TrajectoryRecorder::setUrdfText, py::arg("text"))
      .def("set_urdf_path", &TrajectoryRecorder::setUrdfPath, py::arg("path"))
      .def("set_name", &TrajectoryRecorder::setName, py::arg("name"))
      .def("set_description", &TrajectoryRecorder::setDescription, py::arg("text"))
      .def("set_precision", &TrajectoryRecorder::setPrecision, py::arg("digits"))
      .def("add_frame", &TrajectoryRecorder::addFrame, py::arg("frame"))
      .def("add_cost", &TrajectoryRecorder::addCost, py::arg("name"))
      .def("add_box", &TrajectoryRecorder::addBox, py::arg("name"))
      .def("add_cone", &TrajectoryRecorder::addCone, py::arg("name"))
      .def("add_status_value", &TrajectoryRecorder::addStatusValue, py::arg("name"))
      .def("reserve", &TrajectoryRecorder::reserve, py::arg("samples"))
      .def(
          "record",
          [](TrajectoryRecorder& r, double t, const Eigen::Ref<const Eigen::VectorXd>& q,
             const Data& data, const SolverStatus* status) {
            return status ? r.record(t, q, data, *status) : r.record(t, q, data);
          },
          py::arg("t"), py::arg("q"), py::arg("data"), py::arg("status") = nullptr,
          "Starts a sample; False (nothing recorded) when not reserved, full or q is the wrong "
          "size.")
      .def("set_cost", &TrajectoryRecorder::setCost, py::arg("id"), py::arg("value"))
      .def(
          "set_box",
          [](TrajectoryRecorder& r, int id, const Eigen::Vector3d& centre,
             const Eigen::Vector3d& half_sizes, const Eigen::Matrix3d& orientation,
             const Eigen::Vector3d& command, const Eigen::Vector3d& actual) {
            return r.setBox(id, centre, half_sizes, rotationOrThrow(orientation), command, actual);
          },
          py::arg("id"), py::arg("centre"), py::arg("half_sizes"), py::arg("orientation"),
          py::arg("command"), py::arg("actual"))
      .def("set_cone", &TrajectoryRecorder::setCone, py::arg("id"), py::arg("apex"),
           py::arg("axis"), py::arg("half_angle"), py::arg("command"), py::arg("actual"))
      .def("set_status", &TrajectoryRecorder::setStatus, py::arg("status"))
      .def("set_status_value", &TrajectoryRecorder::setStatusValue, py::arg("id"), py::arg("value"))
      .def_property_readonly("name", &TrajectoryRecorder::name)
      .def_property_readonly("size", &TrajectoryRecorder::size)
      .def_property_readonly("capacity", &TrajectoryRecorder::capacity)
      .def_property_readonly("dropped_samples", &TrajectoryRecorder::droppedSamples)
      .def_property_readonly("num_frames", &TrajectoryRecorder::numFrames)
      .def_property_readonly("num_costs", &TrajectoryRecorder::numCosts)
      .def_property_readonly("num_boxes", &TrajectoryRecorder::numBoxes)
      .def_property_readonly("num_cones", &TrajectoryRecorder::numCones)
      .def_property_readonly("num_status_values", &TrajectoryRecorder::numStatusValues)
      .def("clear", &TrajectoryRecorder::clear)
      .def(
          "time",
          [](const TrajectoryRecorder& r, int i) {
            if (i < 0 || i >= r.size()) throw py::index_error("sample index out of range");
            return r.time(i);
          },
          py::arg("i"))
      .def(
          "q",
          [](const TrajectoryRecorder& r, int i) {
            if (i < 0 || i >= r.size()) throw py::index_error("sample index out of range");
            return Eigen::VectorXd(r.q(i));
          },
          py::arg("i"), "A copy of sample i's coordinates.")
      .def(
          "to_json", [](const TrajectoryRecorder& r) { return recordersJson({&r}); },
          "The trajectory file's text with this one trajectory.")
      .def("write_file",
           py::overload_cast<const std::string&>(&TrajectoryRecorder::writeFile, py::const_),
           py::arg("path"))
      .def_static(
          "write_file_many",
          [](const std::string& path, const std::vector<const TrajectoryRecorder*>& recorders) {
            TrajectoryRecorder::writeFile(path, recorders);
          },
          py::arg("path"), py::arg("recorders"),
          "One file with several trajectories of the same model, switchable in the viewer.")
      .def("__repr__", [](const TrajectoryRecorder& r) {
        return "TrajectoryRecorder(name=" + reprOf(py::str(r.name())) +
               ", size=" + std::to_string(r.size()) + ", capacity=" + std::to_string(r.capacity()) +
               ")";
      });
}

}  // namespace wbik::python
