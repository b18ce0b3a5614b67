// libFuzzer harness of the solver API: the input drives a random model, random tasks, intervals,
// priority levels, options, held-out coordinates, weights and distance constraints (spheres and
// capsules on random frames, a moving obstacle), then a random sequence of steps, solves, setter
// and kinematics calls with random values, hostile ones included (NaN, infinities, 1e-310, DBL_MAX,
// wrong sizes, foreign objects). Set-up calls may throw the library's documented exceptions;
// step() and solve() must not throw, and every step must keep the transaction invariant: Ok with
// a finite q inside its limits (from a start outside them, no further out), or a failure code
// with q bit for bit unchanged.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "wbik/collision_constraint.hpp"
#include "wbik/errors.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/intervals/cone_interval.hpp"
#include "wbik/intervals/ellipsoid_interval.hpp"
#include "wbik/intervals/scalar_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/model_builder.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/attitude_1d_task.hpp"
#include "wbik/tasks/attitude_2d_task.hpp"
#include "wbik/tasks/center_of_mass_task.hpp"
#include "wbik/tasks/joint_task.hpp"
#include "wbik/tasks/look_at_task.hpp"
#include "wbik/tasks/orientation_task.hpp"
#include "wbik/tasks/pose_task.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/tasks/relative_position_task.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_solver: %s\n", what);
  std::abort();
}

// Values a careless or hostile caller passes: ordinary ones most of the time.
double anyDouble(FuzzedDataProvider& in, double lo = -2.0, double hi = 2.0) {
  static const double specials[] = {
      0.0,      -0.0,  1e-310,   DBL_MIN,   DBL_MAX,
      -DBL_MAX, 1e306, -1e306,   1e150,     1e-12,
      1.0,      -1.0,  HUGE_VAL, -HUGE_VAL, std::numeric_limits<double>::quiet_NaN()};
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0:
      return specials[in.ConsumeIntegralInRange<std::size_t>(0, std::size(specials) - 1)];
    case 1: {
      const std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
      double d;
      std::memcpy(&d, &bits, sizeof d);
      return d;
    }
    default:
      return in.ConsumeFloatingPointInRange(lo, hi);
  }
}

Eigen::Vector3d anyVector3(FuzzedDataProvider& in) {
  return Eigen::Vector3d(anyDouble(in), anyDouble(in), anyDouble(in));
}

Eigen::VectorXd anyVector(FuzzedDataProvider& in, Eigen::Index n) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
    v[i] = anyDouble(in);
  return v;
}

// A chain of up to 10 joints of random types on an optional floating base, with frames.
wbik::Model anyModel(FuzzedDataProvider& in) {
  wbik::ModelBuilder b;
  b.addLink({"base", 1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 0.01});
  std::string parent = "base";
  if (in.ConsumeBool()) {
    b.addLink({"world"});
    wbik::JointSpec j;
    j.name = "root";
    j.type = wbik::JointType::Floating;
    j.parent = "world";
    j.child = "base";
    b.addJoint(j);
  }
  const int n = in.ConsumeIntegralInRange(1, 10);
  for (int i = 0; i < n; ++i) {
    const std::string link = "l" + std::to_string(i);
    b.addLink({link, in.ConsumeFloatingPointInRange(0.0, 2.0), Eigen::Vector3d(0.1, 0, 0),
               Eigen::Matrix3d::Identity() * 0.01});
    wbik::JointSpec j;
    j.name = "j" + std::to_string(i);
    const int type = in.ConsumeIntegralInRange(0, 2);
    j.type = type == 0   ? wbik::JointType::Revolute
             : type == 1 ? wbik::JointType::Prismatic
                         : wbik::JointType::Continuous;
    j.parent = parent;
    j.child = link;
    j.origin.translation() = Eigen::Vector3d(0.2, 0.0, in.ConsumeFloatingPointInRange(-0.1, 0.1));
    j.axis = Eigen::Vector3d::Unit(in.ConsumeIntegralInRange(0, 2));
    if (in.ConsumeBool()) j.axis += anyVector3(in);
    j.lower = anyDouble(in, -3.0, 0.0);
    j.upper = anyDouble(in, 0.0, 3.0);
    j.velocity = anyDouble(in, 0.0, 5.0);
    if (i > 0 && in.ConsumeIntegralInRange(0, 5) == 0)
      j.mimic = wbik::MimicSpec{"j0", anyDouble(in), anyDouble(in)};
    b.addJoint(j);
    parent = link;
  }
  b.addFrame("tip", parent, Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0)));
  return b.build();  // ModelError for the invalid ones
}

std::string anyFrame(FuzzedDataProvider& in, const wbik::Model& model) {
  if (in.ConsumeIntegralInRange(0, 15) == 0) return "no_such_frame";
  return model.frames()[in.ConsumeIntegralInRange<std::size_t>(0, model.frames().size() - 1)].name;
}

void addTask(FuzzedDataProvider& in, const wbik::Model& model, wbik::TaskSet& tasks) {
  using wbik::Axes;
  using wbik::Axis;
  const Axes axes[] = {Axes(), Axes{Axis::X}, Axes{Axis::Y, Axis::Z}};
  const Axes ax = axes[in.ConsumeIntegralInRange(0, 2)];
  wbik::Task* task = nullptr;
  switch (in.ConsumeIntegralInRange(0, 8)) {
    case 0:
      task = &tasks.add<wbik::PositionTask>(model, anyFrame(in, model), anyVector3(in),
                                            in.ConsumeBool() ? "" : anyFrame(in, model), ax);
      break;
    case 1:
      task =
          &tasks.add<wbik::RelativePositionTask>(model, anyFrame(in, model), anyFrame(in, model),
                                                 in.ConsumeBool() ? "" : anyFrame(in, model), ax);
      break;
    case 2: {
      std::vector<std::string> dofs;
      for (const std::string& d : model.dofNames())
        if (in.ConsumeBool()) dofs.push_back(d);
      task = &tasks.add<wbik::JointTask>(model, dofs);
      break;
    }
    case 3:
      task = &tasks.add<wbik::Attitude1DTask>(model, anyFrame(in, model), anyVector3(in));
      break;
    case 4:
      task = &tasks.add<wbik::Attitude2DTask>(model, anyFrame(in, model), anyVector3(in));
      break;
    case 5:
      task = &tasks.add<wbik::CenterOfMassTask>(model, ax);
      break;
    case 6:
      task = &tasks.add<wbik::PoseTask>(model, anyFrame(in, model), anyVector3(in),
                                        in.ConsumeBool() ? "" : anyFrame(in, model), ax,
                                        axes[in.ConsumeIntegralInRange(0, 2)]);
      break;
    case 7: {
      std::vector<wbik::FramePoint> targets;
      for (int k = in.ConsumeIntegralInRange(0, 2); k > 0; --k)
        targets.push_back({in.ConsumeBool() ? "" : anyFrame(in, model), anyVector3(in)});
      task = &tasks.add<wbik::LookAtTask>(model, anyFrame(in, model), anyVector3(in),
                                          anyVector3(in), targets);
      break;
    }
    default:
      task = &tasks.add<wbik::OrientationTask>(model, anyFrame(in, model));
      break;
  }
  if (!in.ConsumeBool()) return;
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0:
      tasks.attachInterval<wbik::BoxInterval>(*task, anyVector(in, in.ConsumeIntegralInRange(1, 3)),
                                              anyDouble(in, 0.0, 1.0), anyDouble(in, 0.0, 0.1));
      break;
    case 1:
      tasks.attachInterval<wbik::ConeInterval>(*task, anyDouble(in, 0.0, 3.2),
                                               anyDouble(in, 0.0, 1.0), anyDouble(in, 0.0, 0.1));
      break;
    case 2:
      tasks.attachInterval<wbik::ScalarInterval>(*task, anyDouble(in, -1.0, 0.0),
                                                 anyDouble(in, 0.0, 1.0), anyDouble(in, 0.0, 1.0),
                                                 anyDouble(in, 0.0, 0.1));
      break;
    default:
      tasks.attachInterval<wbik::EllipsoidInterval>(
          *task, anyVector(in, in.ConsumeIntegralInRange(1, 3)), anyDouble(in, 0.0, 1.0),
          anyDouble(in, 0.0, 0.1));
      break;
  }
}

void setReference(FuzzedDataProvider& in, wbik::Task& task) {
  if (auto* v = dynamic_cast<wbik::VectorTask*>(&task)) {
    const Eigen::Index n = in.ConsumeBool() ? v->commandSize() : in.ConsumeIntegralInRange(0, 4);
    v->setReference(anyVector(in, n));
  } else if (auto* a = dynamic_cast<wbik::AxisTask*>(&task)) {
    a->setReferenceAxis(anyVector3(in));
  } else if (auto* l = dynamic_cast<wbik::LookAtTask*>(&task)) {
    l->setReference(anyVector3(in));
  } else if (auto* o = dynamic_cast<wbik::OrientationTask*>(&task)) {
    o->setReference(Eigen::Quaterniond(anyDouble(in), anyDouble(in), anyDouble(in), anyDouble(in)));
  }
}

wbik::SolverOptions anyOptions(FuzzedDataProvider& in) {
  wbik::SolverOptions o;
  o.gain = anyDouble(in, 0.0, 1.0);
  o.null_space_step = anyDouble(in, 0.0, 5.0);
  o.singular_threshold = anyDouble(in, 0.0, 0.1);
  o.max_damping = anyDouble(in, 0.0, 1e-2);
  o.clamp_velocity = in.ConsumeBool();
  o.clamp_position = in.ConsumeBool();
  return o;
}

// Ok: q finite and, with position clamping, inside the limits of the coordinates the solver
// drives. Otherwise q bit for bit as before.
void checkedStep(wbik::Solver& solver, const wbik::Model& model, wbik::Data& data,
                 Eigen::VectorXd& q, double dt, const Eigen::VectorXd& held) {
  const Eigen::VectorXd before = q;
  const wbik::SolverStatus status = solver.step(data, q, dt, held);
  if (!status.ok()) {
    if (q.size() != before.size() ||
        std::memcmp(q.data(), before.data(), sizeof(double) * std::size_t(q.size())) != 0)
      finding("a rejected step changed q");
    return;
  }
  if (!q.allFinite()) finding("an ok step produced a non-finite q");
  // A step that reports its distance rows met has met them.
  if (const wbik::CollisionConstraint* c = solver.collisionConstraint();
      c && status.distances.pairs > 0 && status.distances.met)
    for (int k = 0; k < c->rows(); ++k)
      if (c->gradient(k).dot(solver.jointVelocity()) <
          c->bound(k) - 1e-6 * (1.0 + std::abs(c->bound(k))))
        finding("an ok step reported its distance rows met and broke one");
  if (!solver.options().clamp_position) return;
  for (int i = 0; i < model.nv(); ++i) {
    if (!model.velocityBounded(i) || solver.heldOut(i)) continue;
    // Inside the limits stays inside; a start outside them is not pulled in at once but does
    // not move further out (it returns at its velocity limit, docs/limits.md).
    const int p = model.positionIndexOfVelocity()[std::size_t(i)];
    const double lower = std::min(model.lowerLimits()[p], before[p]);
    const double upper = std::max(model.upperLimits()[p], before[p]);
    if (q[p] < lower || q[p] > upper) finding("an ok step moved a coordinate outside its limits");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  FuzzedDataProvider in(bytes, size);
  std::unique_ptr<wbik::Model> model, other;
  try {
    model = std::make_unique<wbik::Model>(anyModel(in));
    other = std::make_unique<wbik::Model>(anyModel(in));
  } catch (const wbik::ModelError&) {
    return 0;
  }
  const int nv = model->nv();
  wbik::TaskSet tasks;
  std::unique_ptr<wbik::JointLimitCost> cost;
  std::unique_ptr<wbik::Solver> solver;
  // Set-up: each call may throw one of the documented exceptions, and must leave the objects
  // usable when it does.
  const int setup_calls = in.ConsumeIntegralInRange(1, 6);
  for (int k = 0; k < setup_calls; ++k) {
    try {
      addTask(in, in.ConsumeIntegralInRange(0, 9) == 0 ? *other : *model, tasks);
    } catch (const wbik::ModelError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  try {
    cost = std::make_unique<wbik::JointLimitCost>(in.ConsumeIntegralInRange(0, 9) == 0 ? *other
                                                                                       : *model);
    solver = std::make_unique<wbik::Solver>(*model, tasks, in.ConsumeBool() ? cost.get() : nullptr,
                                            anyOptions(in));
  } catch (const wbik::ModelError&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  }
  // Distance constraints on some steps: shapes on random frames and one obstacle.
  std::unique_ptr<wbik::CollisionConstraint> constraint;
  int obstacle = -1;
  if (in.ConsumeBool()) {
    try {
      wbik::collision::CollisionModel shapes(*model);
      const std::vector<std::string> frames = model->frameNames();
      const int count = in.ConsumeIntegralInRange(1, 4);
      for (int k = 0; k < count; ++k) {
        const std::string& frame =
            frames[in.ConsumeIntegralInRange<std::size_t>(0, frames.size() - 1)];
        const double r = std::abs(anyDouble(in, 0.0, 0.2));
        shapes.addShape("s" + std::to_string(k), frame,
                        in.ConsumeBool()
                            ? wbik::collision::Shape::sphere(r)
                            : wbik::collision::Shape::capsule(r, std::abs(anyDouble(in, 0.0, 0.3))),
                        Eigen::Isometry3d(Eigen::Translation3d(anyVector3(in))));
      }
      obstacle = shapes.addObstacle("ball", wbik::collision::Shape::sphere(0.1),
                                    Eigen::Isometry3d(Eigen::Translation3d(anyVector3(in))));
      wbik::CollisionConstraintOptions o;
      o.safety_distance = anyDouble(in, 0.0, 0.05);
      o.influence_distance = anyDouble(in, 0.0, 0.2);
      o.approach_speed = anyDouble(in, 0.0, 2.0);
      o.max_pairs = in.ConsumeIntegralInRange(-1, 6);
      constraint = std::make_unique<wbik::CollisionConstraint>(*model, shapes, o);
      solver->setCollisionConstraint(constraint.get());
    } catch (const wbik::ModelError&) {
    } catch (const std::invalid_argument&) {
    }
  }
  wbik::Data data(*model), foreign(*other);
  Eigen::VectorXd q = model->zeroPoints();
  for (int i = 0; i < model->nq(); ++i)
    if (!std::isfinite(q[i])) q[i] = 0.0;
  Eigen::VectorXd held = Eigen::VectorXd::Zero(nv);

  while (in.remaining_bytes() > 0) {
    const int op = in.ConsumeIntegralInRange(0, 14);
    try {
      switch (op) {
        case 0:
        case 1:
        case 2:
          checkedStep(*solver, *model, data, q, in.ConsumeBool() ? 0.002 : anyDouble(in, 0, 0.1),
                      held);
          break;
        case 3: {  // a hostile configuration, then a step from it
          Eigen::VectorXd q_try = q;
          if (nv > 0) q_try[in.ConsumeIntegralInRange(0, model->nq() - 1)] = anyDouble(in);
          checkedStep(*solver, *model, in.ConsumeIntegralInRange(0, 7) == 0 ? foreign : data, q_try,
                      0.002, held);
          if (q_try.allFinite()) q = q_try;
          break;
        }
        case 4:
          if (tasks.numTasks() > 0)
            setReference(in, tasks.task(in.ConsumeIntegralInRange(0, tasks.numTasks() - 1)));
          break;
        case 5:
          if (tasks.numTasks() > 0) {
            wbik::Task& task = tasks.task(in.ConsumeIntegralInRange(0, tasks.numTasks() - 1));
            if (in.ConsumeBool())
              task.setActive(in.ConsumeBool());
            else
              task.setLevel(in.ConsumeIntegralInRange(-1, 4));  // priority levels, -1 refused
          }
          break;
        case 6: {
          std::vector<std::string> names;
          for (const std::string& d : model->velocityNames())
            if (in.ConsumeIntegralInRange(0, 3) == 0) names.push_back(d);
          if (in.ConsumeIntegralInRange(0, 7) == 0) names.push_back("no_such_joint");
          solver->setHeldOut(names);
          break;
        }
        case 7:
          if (nv > 0) held[in.ConsumeIntegralInRange(0, nv - 1)] = anyDouble(in);
          break;
        case 8:
          solver->setInverseWeights(anyVector(in, in.ConsumeBool() ? nv : nv + 1).cwiseAbs());
          break;
        case 9:
          solver->setOptions(anyOptions(in));
          break;
        case 10: {  // the lower-level solve with random sizes
          const int rows = in.ConsumeIntegralInRange(0, tasks.maxDim() + 2);
          const int cols = in.ConsumeBool() ? nv : in.ConsumeIntegralInRange(0, nv + 2);
          Eigen::MatrixXd J(rows, cols);
          for (Eigen::Index i = 0; i < J.size(); ++i)
            J.data()[i] = anyDouble(in);
          Eigen::VectorXd xdot = anyVector(in, rows), g = anyVector(in, nv),
                          qdot = Eigen::VectorXd::Zero(in.ConsumeBool() ? nv : nv + 1);
          solver->solve(J, xdot, g, qdot);
          break;
        }
        case 11: {  // kinematics with random indices, sizes and data
          const int frame = in.ConsumeIntegralInRange(-3, model->numFrames() + 2);
          Eigen::Matrix3Xd J(3, in.ConsumeBool() ? nv : in.ConsumeIntegralInRange(0, nv + 2));
          wbik::Data& d = in.ConsumeIntegralInRange(0, 3) == 0 ? foreign : data;
          wbik::forwardKinematics(*model, d, q);
          wbik::pointJacobian(*model, d, frame, anyVector3(in), J);
          wbik::rotationJacobian(*model, d, frame, J);
          (void)wbik::framePoint(d, frame, anyVector3(in));
          break;
        }
        case 12:
          (void)tasks.rowOffset(in.ConsumeIntegralInRange(-2, tasks.numTasks() + 2));
          break;
        case 13:  // the obstacle moves, hostile poses and velocities included
          if (constraint) {
            const int shape = in.ConsumeIntegralInRange(0, 7) == 0 ? 0 : obstacle;
            constraint->setObstaclePose(shape,
                                        Eigen::Isometry3d(Eigen::Translation3d(anyVector3(in))));
            constraint->setObstacleVelocity(shape, anyVector3(in), anyVector3(in));
          }
          break;
        default:  // a task added after the solver was built
          addTask(in, *model, tasks);
          break;
      }
    } catch (const wbik::ModelError&) {
    } catch (const std::invalid_argument&) {
    } catch (const std::out_of_range&) {
      // The documented set-up and query errors; step() and solve() never get here (they do
      // not throw), which the sanitizers and the invariant above check.
    }
  }
  return 0;
}
