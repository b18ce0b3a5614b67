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
  explicit TrajectoryRecorder(const Model& model, std::string name = "trajectory")
      : model_(model), name_(std::move(name)) {}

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
  int addFrame(const std::string& frame) {
    checkOpen("addFrame");
    frame_indices_.push_back(model_.frameIndex(frame));
    frame_names_.push_back(frame);
    return static_cast<int>(frame_names_.size()) - 1;
  }
  /// A scalar cost plotted over time (setCost()).
  int addCost(const std::string& name) { return addChannel(cost_names_, name, "addCost"); }
  /// A box interval drawn in place (setBox()).
  int addBox(const std::string& name) { return addChannel(box_names_, name, "addBox"); }
  /// A cone interval drawn in place (setCone()).
  int addCone(const std::string& name) { return addChannel(cone_names_, name, "addCone"); }
  /// A further scalar of the per-sample "status" object, next to SolverStatus's fields (e.g. a
  /// task scale or a collision distance).
  int addStatusValue(const std::string& name) {
    return addChannel(status_value_names_, name, "addStatusValue");
  }

  /// Allocates room for `samples` samples and fixes the channels. Called again, keeps the
  /// samples recorded so far and may grow the room (allocating).
  void reserve(int samples) {
    if (samples < 0)
      throw std::invalid_argument("TrajectoryRecorder::reserve: negative sample count " +
                                  std::to_string(samples));
    stride_ = kTimeSize + model_.nq() + kFrameSize * numFrames() + numCosts() +
              kBoxSize * numBoxes() + kConeSize * numCones() + kSolverStatusSize +
              numStatusValues();
    capacity_ = std::max(capacity_, samples);
    values_.reserve(static_cast<std::size_t>(capacity_) * static_cast<std::size_t>(stride_));
    reserved_ = true;
  }

  // ---- Per sample: no allocation, no exception. ----

  /// Starts a sample at time `t` with coordinates `q`; the frames' poses are read from `data`,
  /// which must hold the forward kinematics of `q`. Costs, shapes and status of the sample are
  /// absent (null in the file) until set. Returns false and records nothing when not reserved,
  /// when full (counted in droppedSamples()) or when q has the wrong size.
  bool record(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Data& data) {
    if (!reserved_ || q.size() != model_.nq() ||
        data.frame_pose.size() != static_cast<std::size_t>(model_.numFrames()))
      return false;
    if (size_ >= capacity_) {
      ++dropped_;
      return false;
    }
    values_.resize(values_.size() + static_cast<std::size_t>(stride_), kAbsent);  // reserved
    double* s = sample(size_);
    ++size_;
    s[0] = t;
    store(s + kTimeSize, q);
    double* f = s + framesOffset();
    for (int i = 0; i < numFrames(); ++i, f += kFrameSize) {
      const Eigen::Isometry3d& pose =
          data.frame_pose[static_cast<std::size_t>(frame_indices_[static_cast<std::size_t>(i)])];
      store(f, pose.translation());
      store(f + 3, Eigen::Quaterniond(pose.linear()).coeffs());  // x y z w
    }
    return true;
  }
  /// record() followed by setStatus(status).
  bool record(double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Data& data,
              const SolverStatus& status) {
    if (!record(t, q, data)) return false;
    setStatus(status);
    return true;
  }

  /// Sets a value of the latest sample; false (nothing set) for an unknown id or no sample.
  bool setCost(int id, double value) {
    double* v = channel(id, numCosts(), costsOffset(), 1);
    if (v) v[0] = value;
    return v != nullptr;
  }
  /// The box's centre in world coordinates, its half-sizes along its own axes, the world
  /// orientation of those axes, the commanded point (centre + displacement) and the actual
  /// point, both in world coordinates.
  bool setBox(int id, const Eigen::Vector3d& centre, const Eigen::Vector3d& half_sizes,
              const Eigen::Quaterniond& orientation, const Eigen::Vector3d& command,
              const Eigen::Vector3d& actual) {
    double* v = channel(id, numBoxes(), boxesOffset(), kBoxSize);
    if (!v) return false;
    store(v, centre);
    store(v + 3, half_sizes);
    store(v + 6, orientation.coeffs());
    store(v + 10, command);
    store(v + 13, actual);
    return true;
  }
  /// The cone's apex (world point), its reference axis and half-angle [rad], the commanded
  /// axis inside it and the actual axis (world directions).
  bool setCone(int id, const Eigen::Vector3d& apex, const Eigen::Vector3d& axis, double half_angle,
               const Eigen::Vector3d& command, const Eigen::Vector3d& actual) {
    double* v = channel(id, numCones(), conesOffset(), kConeSize);
    if (!v) return false;
    store(v, apex);
    store(v + 3, axis);
    v[6] = half_angle;
    store(v + 7, command);
    store(v + 10, actual);
    return true;
  }
  /// SolverStatus's fields of the latest sample; false when there is no sample.
  bool setStatus(const SolverStatus& status) {
    if (size_ == 0) return false;
    double* v = sample(size_ - 1) + solverStatusOffset();
    v[0] = static_cast<double>(static_cast<int>(status.code));
    v[1] = status.task_rows;
    v[2] = status.min_singular_value;
    v[3] = status.damping;
    v[4] = status.damped ? 1.0 : 0.0;
    v[5] = status.velocity_clamped ? 1.0 : 0.0;
    v[6] = status.position_clamped ? 1.0 : 0.0;
    return true;
  }
  bool setStatusValue(int id, double value) {
    double* v = channel(id, numStatusValues(), statusValuesOffset(), 1);
    if (v) v[0] = value;
    return v != nullptr;
  }

  // ---- Queries ----

  const std::string& name() const { return name_; }
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  /// Samples record() refused because the reserved room was full.
  long droppedSamples() const { return dropped_; }
  /// Forgets the samples (keeps channels and room).
  void clear() {
    values_.clear();
    size_ = 0;
    dropped_ = 0;
  }
  int numFrames() const { return static_cast<int>(frame_names_.size()); }
  int numCosts() const { return static_cast<int>(cost_names_.size()); }
  int numBoxes() const { return static_cast<int>(box_names_.size()); }
  int numCones() const { return static_cast<int>(cone_names_.size()); }
  int numStatusValues() const { return static_cast<int>(status_value_names_.size()); }
  /// Time of sample i, and its coordinates.
  double time(int i) const { return sample(i)[0]; }
  Eigen::Map<const Eigen::VectorXd> q(int i) const {
    return Eigen::Map<const Eigen::VectorXd>(sample(i) + kTimeSize, model_.nq());
  }
  const Model& model() const { return model_; }

  // ---- Output (allocates; not for the control loop) ----

  /// The trajectory file with this one trajectory.
  void write(std::ostream& out) const { write(out, {this}); }
  /// One file with several trajectories of the same model (e.g. the cases of one scenario),
  /// switchable in the viewer. Throws std::invalid_argument when the list is empty or the
  /// recorders' coordinate names differ; the model entry is the first recorder's.
  static void write(std::ostream& out, const std::vector<const TrajectoryRecorder*>& recorders) {
    if (recorders.empty() || recorders.front() == nullptr)
      throw std::invalid_argument("TrajectoryRecorder::write: no trajectory to write");
    const TrajectoryRecorder& first = *recorders.front();
    for (const TrajectoryRecorder* r : recorders)
      if (r == nullptr || r->model_.dofNames() != first.model_.dofNames())
        throw std::invalid_argument("TrajectoryRecorder::write: trajectory '" +
                                    (r ? r->name_ : std::string("(null)")) +
                                    "' has other coordinates than '" + first.name_ + "'");
    out << "{\"format\":\"wbik-trajectory\",\"version\":" << kFormatVersion << ",\"model\":{";
    writeString(out, "name");
    out << ':';
    writeString(
        out, first.model_.spec().name.empty() ? first.model_.rootName() : first.model_.spec().name);
    if (!first.urdf_text_.empty()) {
      out << ",\"urdf\":";
      writeString(out, first.urdf_text_);
    } else if (!first.urdf_path_.empty()) {
      out << ",\"urdf_path\":";
      writeString(out, first.urdf_path_);
    }
    out << "},\"coordinates\":{\"names\":";
    writeStrings(out, first.model_.dofNames());
    out << ",\"lower\":";
    writeNumbers(out, first.model_.lowerLimits().data(), first.model_.nq());
    out << ",\"upper\":";
    writeNumbers(out, first.model_.upperLimits().data(), first.model_.nq());
    out << "},\"trajectories\":[";
    for (std::size_t i = 0; i < recorders.size(); ++i) {
      if (i) out << ',';
      recorders[i]->writeTrajectory(out);
    }
    out << "]}\n";
  }
  /// write() into the file `path`; throws std::runtime_error naming the file when it cannot be
  /// written.
  void writeFile(const std::string& path) const { writeFile(path, {this}); }
  static void writeFile(const std::string& path,
                        const std::vector<const TrajectoryRecorder*>& recorders) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("TrajectoryRecorder: cannot write '" + path + "'");
    write(out, recorders);
    out.flush();
    if (!out) throw std::runtime_error("TrajectoryRecorder: writing '" + path + "' failed");
  }

  /// Significant digits of the numbers written (default 9: 1e-9 relative, a third of the
  /// file size of the full 17).
  void setPrecision(int digits) {
    if (digits < 1 || digits > 17)
      throw std::invalid_argument(
          "TrajectoryRecorder::setPrecision: digits must be in [1, 17], got " +
          std::to_string(digits));
    precision_ = digits;
  }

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

  double* sample(int i) {
    return values_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(stride_);
  }
  const double* sample(int i) const {
    return values_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(stride_);
  }
  double* channel(int id, int count, int offset, int size) {
    if (size_ == 0 || id < 0 || id >= count) return nullptr;
    return sample(size_ - 1) + offset + size * id;
  }

  void checkOpen(const char* what) const {
    if (reserved_)
      throw std::logic_error(std::string("TrajectoryRecorder::") + what +
                             ": channels are fixed once reserve() was called");
  }
  int addChannel(std::vector<std::string>& names, const std::string& name, const char* what) {
    checkOpen(what);
    for (const std::string& n : names)
      if (n == name)
        throw std::invalid_argument(std::string("TrajectoryRecorder::") + what + ": '" + name +
                                    "' is already recorded");
    names.push_back(name);
    return static_cast<int>(names.size()) - 1;
  }

  static void writeString(std::ostream& out, const std::string& text) {
    out << '"';
    for (const char c : text) {
      switch (c) {
        case '"':
          out << "\\\"";
          break;
        case '\\':
          out << "\\\\";
          break;
        case '\n':
          out << "\\n";
          break;
        case '\r':
          out << "\\r";
          break;
        case '\t':
          out << "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20) {
            static const char* hex = "0123456789abcdef";
            out << "\\u00" << hex[(c >> 4) & 0xf] << hex[c & 0xf];
          } else {
            out << c;
          }
      }
    }
    out << '"';
  }
  static void writeStrings(std::ostream& out, const std::vector<std::string>& texts) {
    out << '[';
    for (std::size_t i = 0; i < texts.size(); ++i) {
      if (i) out << ',';
      writeString(out, texts[i]);
    }
    out << ']';
  }
  /// JSON has no NaN or infinity: a non-finite value (absent, or an unbounded limit) is null.
  /// std::to_chars is locale-independent, unlike the stream's own formatting.
  void writeNumber(std::ostream& out, double value) const { writeNumber(out, value, precision_); }
  static void writeNumber(std::ostream& out, double value, int precision) {
    if (!std::isfinite(value)) {
      out << "null";
      return;
    }
    char buffer[40];
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                                 std::chars_format::general, precision);
    out.write(buffer, r.ptr - buffer);
  }
  static void writeNumbers(std::ostream& out, const double* values, int count, int precision = 17) {
    out << '[';
    for (int i = 0; i < count; ++i) {
      if (i) out << ',';
      writeNumber(out, values[i], precision);
    }
    out << ']';
  }
  void writeVector(std::ostream& out, const double* values, int count) const {
    writeNumbers(out, values, count, precision_);
  }
  void writeKey(std::ostream& out, const std::string& key) const {
    writeString(out, key);
    out << ':';
  }

  void writeTrajectory(std::ostream& out) const {
    out << "{\"name\":";
    writeString(out, name_);
    out << ",\"description\":";
    writeString(out, description_);
    out << ",\"frames\":";
    writeStrings(out, frame_names_);
    out << ",\"costs\":";
    writeStrings(out, cost_names_);
    out << ",\"boxes\":";
    writeStrings(out, box_names_);
    out << ",\"cones\":";
    writeStrings(out, cone_names_);
    out << ",\"dropped_samples\":" << dropped_ << ",\"samples\":[";
    for (int i = 0; i < size_; ++i) {
      if (i) out << ",\n";
      writeSample(out, sample(i));
    }
    out << "]}";
  }

  /// A stable identifier per code for the file; toString()'s text may change.
  static const char* codeName(StepCode code) {
    switch (code) {  // no default: a new code must be named here (-Wswitch)
      case StepCode::Ok:
        return "ok";
      case StepCode::InvalidConfiguration:
        return "invalid_configuration";
      case StepCode::InvalidReference:
        return "invalid_reference";
      case StepCode::InvalidTimeStep:
        return "invalid_time_step";
      case StepCode::InvalidVelocity:
        return "invalid_velocity";
      case StepCode::SizeMismatch:
        return "size_mismatch";
      case StepCode::TaskSetChanged:
        return "task_set_changed";
      case StepCode::NumericalFailure:
        return "numerical_failure";
      case StepCode::InvalidGradient:
        return "invalid_gradient";
      case StepCode::NonFiniteVelocity:
        return "non_finite_velocity";
      case StepCode::ForeignData:
        return "foreign_data";
    }
    return "unknown";
  }

  void writeSample(std::ostream& out, const double* s) const {
    out << "{\"t\":";
    writeNumber(out, s[0]);
    out << ",\"q\":";
    writeVector(out, s + kTimeSize, model_.nq());
    out << ",\"frames\":{";
    const double* f = s + framesOffset();
    for (int i = 0; i < numFrames(); ++i, f += kFrameSize) {
      if (i) out << ',';
      writeKey(out, frame_names_[static_cast<std::size_t>(i)]);
      out << "{\"position\":";
      writeVector(out, f, 3);
      out << ",\"orientation\":";
      writeVector(out, f + 3, 4);
      out << '}';
    }
    out << "},\"costs\":{";
    for (int i = 0; i < numCosts(); ++i) {
      if (i) out << ',';
      writeKey(out, cost_names_[static_cast<std::size_t>(i)]);
      writeNumber(out, s[costsOffset() + i]);
    }
    out << "},\"boxes\":{";
    const double* b = s + boxesOffset();
    for (int i = 0; i < numBoxes(); ++i, b += kBoxSize) {
      if (i) out << ',';
      writeKey(out, box_names_[static_cast<std::size_t>(i)]);
      if (std::isnan(b[0])) {
        out << "null";
        continue;
      }
      out << "{\"centre\":";
      writeVector(out, b, 3);
      out << ",\"half_sizes\":";
      writeVector(out, b + 3, 3);
      out << ",\"orientation\":";
      writeVector(out, b + 6, 4);
      out << ",\"command\":";
      writeVector(out, b + 10, 3);
      out << ",\"actual\":";
      writeVector(out, b + 13, 3);
      out << '}';
    }
    out << "},\"cones\":{";
    const double* c = s + conesOffset();
    for (int i = 0; i < numCones(); ++i, c += kConeSize) {
      if (i) out << ',';
      writeKey(out, cone_names_[static_cast<std::size_t>(i)]);
      if (std::isnan(c[0])) {
        out << "null";
        continue;
      }
      out << "{\"apex\":";
      writeVector(out, c, 3);
      out << ",\"axis\":";
      writeVector(out, c + 3, 3);
      out << ",\"half_angle\":";
      writeNumber(out, c[6]);
      out << ",\"command\":";
      writeVector(out, c + 7, 3);
      out << ",\"actual\":";
      writeVector(out, c + 10, 3);
      out << '}';
    }
    out << "},\"status\":{";
    const double* st = s + solverStatusOffset();
    bool first = true;
    if (!std::isnan(st[0])) {
      const StepCode code = static_cast<StepCode>(static_cast<int>(st[0]));
      out << "\"code\":";
      writeString(out, codeName(code));
      out << ",\"message\":";
      writeString(out, toString(code));
      out << ",\"task_rows\":" << static_cast<int>(st[1]) << ",\"min_singular_value\":";
      writeNumber(out, st[2]);
      out << ",\"damping\":";
      writeNumber(out, st[3]);
      out << ",\"damped\":" << (st[4] != 0.0 ? "true" : "false")
          << ",\"velocity_clamped\":" << (st[5] != 0.0 ? "true" : "false")
          << ",\"position_clamped\":" << (st[6] != 0.0 ? "true" : "false");
      first = false;
    }
    for (int i = 0; i < numStatusValues(); ++i) {
      if (!first) out << ',';
      first = false;
      writeKey(out, status_value_names_[static_cast<std::size_t>(i)]);
      writeNumber(out, s[statusValuesOffset() + i]);
    }
    out << "}}";
  }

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
