#pragma once
// Records a motion for the browser viewer (viewer/, docs/viewer.md): per sample the time, the
// coordinates, the world poses of chosen frames, costs, the shapes of box and cone intervals with
// their command, and the solver's status. reserve() allocates all storage; record() and the
// set*() calls of a sample then allocate nothing, throw nothing and print nothing, so the
// recorder can sit inside a 1 kHz control loop. write() produces the trajectory file (JSON,
// format "wbik-trajectory", version 1) with a small built-in writer: no JSON library needed.

#include <Eigen/Geometry>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "wbik/data.hpp"
#include "wbik/model.hpp"
#include "wbik/solver.hpp"

namespace wbik {

class TrajectoryRecorder {
 public:
  /// The file format's version; readers reject files of a newer major version.
  static constexpr int kFormatVersion = 1;

  /// Records `model`'s coordinates; the model must outlive the recorder. `name` labels the
  /// trajectory in the viewer (e.g. "case 4").
  explicit TrajectoryRecorder(const Model& model, std::string name = "trajectory");

  // ---- Set-up: before reserve(); channels added later throw std::logic_error. ----

  /// The robot the viewer draws: the URDF's text (embedded in the file, the file stands alone)
  /// or a path or URL relative to the trajectory file. The text wins when both are set.
  void setUrdfText(std::string text) { urdf_text_ = std::move(text); }
  void setUrdfPath(std::string path) { urdf_path_ = std::move(path); }
  void setName(std::string name) { name_ = std::move(name); }
  /// Free text shown with the trajectory (what the case is).
  void setDescription(std::string text) { description_ = std::move(text); }

  /// A frame whose world pose is recorded with every sample; throws ModelError for an unknown
  /// name (naming the nearest ones). Returns the frame's channel id.
  int addFrame(const std::string& frame);
  /// A scalar cost plotted over time (setCost()).
  int addCost(const std::string& name) { return addChannel(cost_names_, name, "addCost"); }
  /// A box interval drawn in place (setBox()).
  int addBox(const std::string& name) { return addChannel(box_names_, name, "addBox"); }
  /// A cone interval drawn in place (setCone()).
  int addCone(const std::string& name) { return addChannel(cone_names_, name, "addCone"); }
  /// A further scalar of the per-sample "status" object, next to SolverStatus's fields (e.g. a
  /// task scale or a collision distance).
  int addStatusValue(const std::string& name);

  /// Allocates room for `samples` samples and fixes the channels. Called again, keeps the
  /// samples recorded so far and may grow the room (allocating).
  void reserve(int samples);

  // ---- Per sample: no allocation, no exception. ----

  /// Starts a sample at time `t` with coordinates `q`; the frames' poses are read from `data`,
  /// which must hold the forward kinematics of `q`. Costs, shapes and status of the sample are
  /// absent (null in the file) until set. Returns false and records nothing when not reserved,
  /// when full (counted in droppedSamples()) or when q has the wrong size.
  bool record(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Data& data);
  /// record() followed by setStatus(status).
  bool record(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Data& data,
              const SolverStatus& status);

  /// Sets a value of the latest sample; false (nothing set) for an unknown id or no sample.
  bool setCost(int id, double value);
  /// The box's centre in world coordinates, its half-sizes along its own axes, the world
  /// orientation of those axes, the commanded point (centre + displacement) and the actual
  /// point, both in world coordinates.
  bool setBox(int id, const Eigen::Vector3d& centre, const Eigen::Vector3d& half_sizes,
              const Eigen::Quaterniond& orientation, const Eigen::Vector3d& command,
              const Eigen::Vector3d& actual);
  /// The cone's apex (world point), its reference axis and half-angle [rad], the commanded
  /// axis inside it and the actual axis (world directions).
  bool setCone(int id, const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double half_angle,
               const Eigen::Vector3d& command, const Eigen::Vector3d& actual);
  /// SolverStatus's fields of the latest sample; false when there is no sample.
  bool setStatus(const SolverStatus& status);
  bool setStatusValue(int id, double value);

  // ---- Queries ----

  const std::string& name() const { return name_; }
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  /// Samples record() refused because the reserved room was full.
  long droppedSamples() const { return dropped_; }
  /// Forgets the samples (keeps channels and room).
  void clear();
  int numFrames() const { return static_cast<int>(frame_names_.size()); }
  int numCosts() const { return static_cast<int>(cost_names_.size()); }
  int numBoxes() const { return static_cast<int>(box_names_.size()); }
  int numCones() const { return static_cast<int>(cone_names_.size()); }
  int numStatusValues() const { return static_cast<int>(status_value_names_.size()); }
  /// Time of sample i, and its coordinates.
  double time(int i) const { return sample(i)[0]; }
  Eigen::Map<const Eigen::VectorXd> q(int i) const;
  const Model& model() const { return model_; }

  // ---- Output (allocates; not for the control loop) ----

  /// The trajectory file with this one trajectory.
  void write(std::ostream& out) const { write(out, {this}); }
  /// One file with several trajectories of the same model (e.g. the cases of one scenario),
  /// switchable in the viewer. Throws std::invalid_argument when the list is empty or the
  /// recorders' coordinate names differ; the model entry is the first recorder's.
  static void write(std::ostream& out, const std::vector<const TrajectoryRecorder*>& recorders);
  /// write() into the file `path`; throws std::runtime_error naming the file when it cannot be
  /// written.
  void writeFile(const std::string& path) const { writeFile(path, {this}); }
  static void writeFile(const std::string& path,
                        const std::vector<const TrajectoryRecorder*>& recorders);

  /// Significant digits of the numbers written (default 9: 1e-9 relative, a third of the
  /// file size of the full 17).
  void setPrecision(int digits);

 private:
  static constexpr int kTimeSize = 1;
  static constexpr int kFrameSize = 7;         // position, quaternion x y z w
  static constexpr int kBoxSize = 16;          // centre, half-sizes, quaternion, command, actual
  static constexpr int kConeSize = 13;         // apex, axis, half-angle, command, actual
  static constexpr int kSolverStatusSize = 7;  // the fields of SolverStatus
  static constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

  int framesOffset() const { return kTimeSize + model_.nq(); }
  int costsOffset() const { return framesOffset() + kFrameSize * numFrames(); }
  int boxesOffset() const { return costsOffset() + numCosts(); }
  int conesOffset() const { return boxesOffset() + kBoxSize * numBoxes(); }
  int solverStatusOffset() const { return conesOffset() + kConeSize * numCones(); }
  int statusValuesOffset() const { return solverStatusOffset() + kSolverStatusSize; }

  template <class Vector>
  static void store(double* out, const Eigen::DenseBase<Vector>& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      out[i] = v.coeff(i);
  }

  double* sample(int i);
  const double* sample(int i) const;
  double* channel(int id, int count, int offset, int size);

  void checkOpen(const char* what) const;
  int addChannel(std::vector<std::string>& names, const std::string& name, const char* what);

  static void writeString(std::ostream& out, const std::string& text);
  static void writeStrings(std::ostream& out, const std::vector<std::string>& texts);
  /// JSON has no NaN or infinity: a non-finite value (absent, or an unbounded limit) is null.
  /// std::to_chars is locale-independent, unlike the stream's own formatting.
  void writeNumber(std::ostream& out, double value) const { writeNumber(out, value, precision_); }
  static void writeNumber(std::ostream& out, double value, int precision);
  static void writeNumbers(std::ostream& out, const double* values, int count, int precision = 17);
  void writeVector(std::ostream& out, const double* values, int count) const;
  void writeKey(std::ostream& out, const std::string& key) const;

  void writeTrajectory(std::ostream& out) const;

  /// A stable identifier per code for the file; toString()'s text may change.
  static const char* codeName(StepCode code);

  void writeSample(std::ostream& out, const double* s) const;

  const Model& model_;
  std::string name_, description_, urdf_text_, urdf_path_;
  std::vector<std::string> frame_names_, cost_names_, box_names_, cone_names_, status_value_names_;
  std::vector<int> frame_indices_;
  std::vector<double> values_;
  int stride_ = 0, capacity_ = 0, size_ = 0;
  long dropped_ = 0;
  int precision_ = 9;
  bool reserved_ = false;
};

}  // namespace wbik
