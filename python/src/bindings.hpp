#pragma once
// Shared by the translation units of the `wbik` Python module: pybind11 with its Eigen and STL
// conversions, a conversion for Eigen::Isometry3d (a 4x4 numpy array) and the helpers that give
// numpy views of Data's and Model's fixed-size buffers.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "wbik/wbik.hpp"

namespace pybind11::detail {

/// Eigen::Isometry3d <-> numpy float64 (4, 4). Python gets a copy; a matrix from Python must be
/// a rigid transform (bottom row 0 0 0 1, orthonormal rotation with determinant +1, to 1e-9),
/// else ValueError: a sheared or scaled placement would make every pose silently wrong.
template <>
struct type_caster<Eigen::Isometry3d> {
  PYBIND11_TYPE_CASTER(Eigen::Isometry3d, const_name("numpy.ndarray[numpy.float64[4, 4]]"));

  bool load(handle source, bool convert) {
    type_caster<Eigen::Matrix4d> matrix;
    if (!matrix.load(source, convert)) return false;
    const Eigen::Matrix4d& m = matrix;
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    const bool rigid = m.allFinite() && (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() < 1e-9 &&
                       (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
                       r.determinant() > 0.0;
    if (!rigid)
      throw value_error(
          "a pose must be a 4x4 rigid transform: a rotation (orthonormal, determinant +1), a "
          "finite translation and the bottom row 0 0 0 1");
    value.matrix() = m;
    return true;
  }

  static handle cast(const Eigen::Isometry3d& source, return_value_policy, handle) {
    Eigen::Matrix4d copy = source.matrix();
    return type_caster<Eigen::Matrix4d>::cast(std::move(copy), return_value_policy::move, {});
  }
};

}  // namespace pybind11::detail

namespace wbik::python {

namespace py = pybind11;

static_assert(sizeof(Eigen::Isometry3d) == 16 * sizeof(double),
              "the numpy views of pose arrays assume a packed 4x4 matrix per pose");
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double),
              "the numpy views of axis arrays assume packed 3-vectors");

/// A numpy (n, 4, 4) view of a vector of poses that never changes size; `owner` is kept alive
/// by the view. Read-only unless `writeable`.
inline py::array poseArrayView(const std::vector<Eigen::Isometry3d>& poses, py::handle owner,
                               bool writeable) {
  constexpr py::ssize_t d = sizeof(double);
  py::array view(py::dtype::of<double>(),
                 {static_cast<py::ssize_t>(poses.size()), py::ssize_t{4}, py::ssize_t{4}},
                 {16 * d, d, 4 * d}, poses.empty() ? nullptr : poses.front().data(), owner);
  if (!writeable)
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

/// A numpy (n, 3) view of a vector of 3-vectors that never changes size.
inline py::array vectorArrayView(const std::vector<Eigen::Vector3d>& vectors, py::handle owner,
                                 bool writeable) {
  constexpr py::ssize_t d = sizeof(double);
  py::array view(py::dtype::of<double>(),
                 {static_cast<py::ssize_t>(vectors.size()), py::ssize_t{3}}, {3 * d, d},
                 vectors.empty() ? nullptr : vectors.front().data(), owner);
  if (!writeable)
    py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

/// A writable float64 vector argument used in place (no copy): a 1-D, contiguous, writeable
/// numpy array of dtype float64, else TypeError naming `what`. Its size is not checked here:
/// the C++ call reports a wrong size in its status.
inline Eigen::Map<Eigen::VectorXd> inPlaceVector(const py::handle& object, const char* what) {
  if (!py::isinstance<py::array>(object))
    throw py::type_error(std::string(what) + " must be a numpy.ndarray of dtype float64, got " +
                         std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  auto array = py::reinterpret_borrow<py::array>(object);
  if (!array.dtype().is(py::dtype::of<double>()) && !array.dtype().equal(py::dtype::of<double>()))
    throw py::type_error(std::string(what) +
                         " must have dtype float64 (it is updated in place), got " +
                         std::string(py::str(array.dtype())));
  if (array.ndim() != 1)
    throw py::type_error(std::string(what) + " must be 1-dimensional, got " +
                         std::to_string(array.ndim()) + " dimensions");
  if (!(array.flags() & py::array::c_style))
    throw py::type_error(std::string(what) + " must be contiguous (e.g. numpy.ascontiguousarray)");
  if (!array.writeable()) throw py::type_error(std::string(what) + " must be writeable");
  return Eigen::Map<Eigen::VectorXd>(static_cast<double*>(array.mutable_data()), array.shape(0));
}

/// What a TaskSet holds for an interval made in Python: the interval itself stays owned by its
/// Python object (and by this), so that replacing or detaching it never leaves a Python reference
/// to a deleted object. Each interval knows at most one holder (holderOf), so that it cannot be
/// attached to two tasks at once: the first would then move the second's command.
class SharedInterval final : public Interval {
 public:
  explicit SharedInterval(std::shared_ptr<Interval> target) : target_(std::move(target)) {}
  ~SharedInterval() override {
    auto& holders = registry();
    const auto it = holders.find(target_.get());
    if (it != holders.end() && it->second == this) holders.erase(it);
  }
  SharedInterval(const SharedInterval&) = delete;
  SharedInterval& operator=(const SharedInterval&) = delete;

  void bind(Task& task) override {
    target_->bind(task);
    task_ = &task;
    registry()[target_.get()] = this;
  }
  void apply(const Eigen::Ref<const Eigen::VectorXd>& task_gradient) override {
    target_->apply(task_gradient);
  }
  void reset() override { target_->reset(); }
  void rollback() override { target_->rollback(); }
  const std::shared_ptr<Interval>& target() const { return target_; }
  /// The task it was attached to (alive as long as this holder: both belong to one TaskSet).
  const Task& task() const { return *task_; }

  /// The holder through which a TaskSet applies `interval`, or null.
  static const SharedInterval* holderOf(const Interval* interval) {
    const auto it = registry().find(interval);
    return it == registry().end() ? nullptr : it->second;
  }

 private:
  // Touched only with the GIL held (attach, detach and the destruction of a TaskSet).
  static std::unordered_map<const Interval*, const SharedInterval*>& registry() {
    static std::unordered_map<const Interval*, const SharedInterval*> holders;
    return holders;
  }

  std::shared_ptr<Interval> target_;
  const Task* task_ = nullptr;
};

/// WeightedCostSum keeps its terms private; the binding remembers them, to refuse cycles (a sum
/// that contains itself would recurse without end in value()) and terms added once a solver has
/// sized its kinematic subset from the sum's frames (their poses would not be updated).
struct PyWeightedCostSum : WeightedCostSum {
  using WeightedCostSum::WeightedCostSum;
  std::vector<const Cost*> terms;
  mutable bool in_solver = false;  // set once, when a solver takes the sum as its cost

  bool contains(const Cost* cost) const {
    for (const Cost* term : terms) {
      if (term == cost) return true;
      const auto* sum = dynamic_cast<const PyWeightedCostSum*>(term);
      if (sum && sum->contains(cost)) return true;
    }
    return false;
  }
  /// Marks this sum and the sums among its terms as a solver's cost.
  static void markInSolver(const Cost* cost) {
    const auto* sum = dynamic_cast<const PyWeightedCostSum*>(cost);
    if (!sum) return;
    sum->in_solver = true;
    for (const Cost* term : sum->terms)
      markInSolver(term);
  }
};

/// ValueError unless every frame `task` reads and every column it writes exist in `model`: a task
/// made for a bigger model would read past the end of Data's arrays. (A task that reads any frame,
/// such as the centre of mass, cannot be checked this way.)
inline void checkTaskFits(const Task& task, const Model& model) {
  std::vector<int> frames, columns;
  bool fits = true;
  if (task.framesRead(frames))
    for (int f : frames)
      fits = fits && f < model.numFrames();
  if (fits && task.columnsWritten(model, columns))
    for (int c : columns)
      fits = fits && c < model.nv();
  if (!fits)
    throw py::value_error("task '" + task.name() + "' was made for another model than '" +
                          model.spec().name +
                          "' (it reads frames or writes coordinates the model " + "does not have)");
}

inline void checkTasksFit(const TaskSet& tasks, const Model& model) {
  for (int i = 0; i < tasks.numTasks(); ++i)
    checkTaskFits(tasks.task(i), model);
}

/// Python's repr of a value (for __repr__ of the option and status structs).
inline std::string reprOf(const py::handle& value) {
  return std::string(py::repr(value));
}

void bindModel(py::module_& m);
void bindKinematics(py::module_& m);
void bindTasks(py::module_& m);
void bindIntervals(py::module_& m);
void bindSolver(py::module_& m);
void bindTrajectoryRecorder(py::module_& m);
void bindCollision(py::module_& m);  // after bindSolver: needs the Cost base

}  // namespace wbik::python
