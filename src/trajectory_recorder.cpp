#include "wbik/trajectory_recorder.hpp"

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

TrajectoryRecorder::TrajectoryRecorder(const Model& model, std::string name)
    : model_(model), name_(std::move(name)) {}

int TrajectoryRecorder::addFrame(const std::string& frame) {
  checkOpen("addFrame");
  frame_indices_.push_back(model_.frameIndex(frame));
  frame_names_.push_back(frame);
  return static_cast<int>(frame_names_.size()) - 1;
}

int TrajectoryRecorder::addStatusValue(const std::string& name) {
  return addChannel(status_value_names_, name, "addStatusValue");
}

void TrajectoryRecorder::reserve(int samples) {
  if (samples < 0)
    throw std::invalid_argument("TrajectoryRecorder::reserve: negative sample count " +
                                std::to_string(samples));
  stride_ = kTimeSize + model_.nq() + kFrameSize * numFrames() + numCosts() +
            kBoxSize * numBoxes() + kConeSize * numCones() + kSolverStatusSize + numStatusValues();
  capacity_ = std::max(capacity_, samples);
  values_.reserve(static_cast<std::size_t>(capacity_) * static_cast<std::size_t>(stride_));
  reserved_ = true;
}

bool TrajectoryRecorder::record(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Data& data) {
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

bool TrajectoryRecorder::record(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Data& data, const SolverStatus& status) {
  if (!record(t, q, data)) return false;
  setStatus(status);
  return true;
}

bool TrajectoryRecorder::setCost(int id, double value) {
  double* v = channel(id, numCosts(), costsOffset(), 1);
  if (v) v[0] = value;
  return v != nullptr;
}

bool TrajectoryRecorder::setBox(int id, const Eigen::Vector3d& centre,
                                const Eigen::Vector3d& half_sizes,
                                const Eigen::Quaterniond& orientation,
                                const Eigen::Vector3d& command, const Eigen::Vector3d& actual) {
  double* v = channel(id, numBoxes(), boxesOffset(), kBoxSize);
  if (!v) return false;
  store(v, centre);
  store(v + 3, half_sizes);
  store(v + 6, orientation.coeffs());
  store(v + 10, command);
  store(v + 13, actual);
  return true;
}

bool TrajectoryRecorder::setCone(int id, const Eigen::Vector3d& apex, const Eigen::Vector3d& axis,
                                 double half_angle, const Eigen::Vector3d& command,
                                 const Eigen::Vector3d& actual) {
  double* v = channel(id, numCones(), conesOffset(), kConeSize);
  if (!v) return false;
  store(v, apex);
  store(v + 3, axis);
  v[6] = half_angle;
  store(v + 7, command);
  store(v + 10, actual);
  return true;
}

bool TrajectoryRecorder::setStatus(const SolverStatus& status) {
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

bool TrajectoryRecorder::setStatusValue(int id, double value) {
  double* v = channel(id, numStatusValues(), statusValuesOffset(), 1);
  if (v) v[0] = value;
  return v != nullptr;
}

void TrajectoryRecorder::clear() {
  values_.clear();
  size_ = 0;
  dropped_ = 0;
}

Eigen::Map<const Eigen::VectorXd> TrajectoryRecorder::q(int i) const {
  return Eigen::Map<const Eigen::VectorXd>(sample(i) + kTimeSize, model_.nq());
}

void TrajectoryRecorder::write(std::ostream& out,
                               const std::vector<const TrajectoryRecorder*>& recorders) {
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

void TrajectoryRecorder::writeFile(const std::string& path,
                                   const std::vector<const TrajectoryRecorder*>& recorders) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("TrajectoryRecorder: cannot write '" + path + "'");
  write(out, recorders);
  out.flush();
  if (!out) throw std::runtime_error("TrajectoryRecorder: writing '" + path + "' failed");
}

void TrajectoryRecorder::setPrecision(int digits) {
  if (digits < 1 || digits > 17)
    throw std::invalid_argument(
        "TrajectoryRecorder::setPrecision: digits must be in [1, 17], got " +
        std::to_string(digits));
  precision_ = digits;
}

double* TrajectoryRecorder::sample(int i) {
  return values_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(stride_);
}

const double* TrajectoryRecorder::sample(int i) const {
  return values_.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(stride_);
}

double* TrajectoryRecorder::channel(int id, int count, int offset, int size) {
  if (size_ == 0 || id < 0 || id >= count) return nullptr;
  return sample(size_ - 1) + offset + size * id;
}

void TrajectoryRecorder::checkOpen(const char* what) const {
  if (reserved_)
    throw std::logic_error(std::string("TrajectoryRecorder::") + what +
                           ": channels are fixed once reserve() was called");
}

int TrajectoryRecorder::addChannel(std::vector<std::string>& names, const std::string& name,
                                   const char* what) {
  checkOpen(what);
  for (const std::string& n : names)
    if (n == name)
      throw std::invalid_argument(std::string("TrajectoryRecorder::") + what + ": '" + name +
                                  "' is already recorded");
  names.push_back(name);
  return static_cast<int>(names.size()) - 1;
}

void TrajectoryRecorder::writeString(std::ostream& out, const std::string& text) {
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

void TrajectoryRecorder::writeStrings(std::ostream& out, const std::vector<std::string>& texts) {
  out << '[';
  for (std::size_t i = 0; i < texts.size(); ++i) {
    if (i) out << ',';
    writeString(out, texts[i]);
  }
  out << ']';
}

void TrajectoryRecorder::writeNumber(std::ostream& out, double value, int precision) {
  if (!std::isfinite(value)) {
    out << "null";
    return;
  }
  char buffer[40];
  const std::to_chars_result r =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::general, precision);
  out.write(buffer, r.ptr - buffer);
}

void TrajectoryRecorder::writeNumbers(std::ostream& out, const double* values, int count,
                                      int precision) {
  out << '[';
  for (int i = 0; i < count; ++i) {
    if (i) out << ',';
    writeNumber(out, values[i], precision);
  }
  out << ']';
}

void TrajectoryRecorder::writeVector(std::ostream& out, const double* values, int count) const {
  writeNumbers(out, values, count, precision_);
}

void TrajectoryRecorder::writeKey(std::ostream& out, const std::string& key) const {
  writeString(out, key);
  out << ':';
}

void TrajectoryRecorder::writeTrajectory(std::ostream& out) const {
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

const char* TrajectoryRecorder::codeName(StepCode code) {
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

void TrajectoryRecorder::writeSample(std::ostream& out, const double* s) const {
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

}  // namespace wbik
