// A step is a transaction: Ok with a finite q inside its limits, or a failure code with nothing
// observable changed. Each case is a failure that once returned Ok with a NaN q, or rejected the
// step but left the intervals advanced. The strongest check is a twin: a setup that saw the
// rejected steps must continue bit for bit like one that never saw them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/arm_model.hpp"
#include "support/task_test_helpers.hpp"
#include "support/test_support.hpp"
#include "wbik/intervals/box_interval.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/solver.hpp"
#include "wbik/tasks/position_task.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
namespace pouring = wbik::pouring;

bool bitwiseEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  return true;
}
bool bitwiseEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return bitwiseEqual(Eigen::VectorXd(a), Eigen::VectorXd(b));
}

const wbik::Model& pouringModel() {
  static const wbik::Model model = pouring::makeModel(wbik_test::modelPath("asimo21.urdf"));
  return model;
}

// What a step may change, of the pouring scenario: q, the interval states, the task commands.
struct PouringState {
  Eigen::VectorXd q, box_displacement, relative_command, inclination_command;
  Eigen::Vector3d cone_command, cone_reference, glass_command;

  explicit PouringState(pouring::Scenario& s)
      : q(s.q()),
        box_displacement(s.box()->displacement()),
        relative_command(s.relativePosition().command()),
        inclination_command(s.inclination().command()),
        cone_command(s.cone()->commandAxis()),
        cone_reference(s.cone()->referenceAxis()),
        glass_command(s.glassAxis().commandAxis()) {}

  void expectEqual(const PouringState& o) const {
    EXPECT_TRUE(bitwiseEqual(q, o.q));
    EXPECT_TRUE(bitwiseEqual(box_displacement, o.box_displacement));
    EXPECT_TRUE(bitwiseEqual(relative_command, o.relative_command));
    EXPECT_TRUE(bitwiseEqual(inclination_command, o.inclination_command));
    EXPECT_TRUE(bitwiseEqual(cone_command, o.cone_command));
    EXPECT_TRUE(bitwiseEqual(cone_reference, o.cone_reference));
    EXPECT_TRUE(bitwiseEqual(glass_command, o.glass_command));
  }
};

// Two identical runs of case 4 (box and cone), stepped into the pour so that both intervals are
// displaced and the inclination task holds a tilt axis.
struct PouringTwin {
  pouring::Settings settings;
  pouring::Scenario faulty{pouringModel(), pouring::paperCases()[3], settings};
  pouring::Scenario clean{pouringModel(), pouring::paperCases()[3], settings};
  wbik::Data data{pouringModel()};

  PouringTwin() {
    for (int k = 0; k < 700; ++k) {
      EXPECT_TRUE(faulty.step().ok());
      EXPECT_TRUE(clean.step().ok());
    }
    EXPECT_GT(faulty.box()->displacement().norm(), 1e-3);
    EXPECT_GT(faulty.cone()->displacementAngle(), 1e-3);
  }

  // After the faults, both runs must go on identically.
  void expectTwinsStayEqual() {
    PouringState(faulty).expectEqual(PouringState(clean));
    for (int k = 0; k < 300; ++k) {
      ASSERT_TRUE(faulty.step().ok());
      ASSERT_TRUE(clean.step().ok());
    }
    PouringState(faulty).expectEqual(PouringState(clean));
  }
};

TEST(HostileStep, ATimeStepOf1e310IsRejectedAndChangesNothing) {
  PouringTwin twin;
  const PouringState before(twin.faulty);
  for (int k = 0; k < 1000; ++k) {
    const wbik::SolverStatus status = twin.faulty.solver().step(twin.data, twin.faulty.q(), 1e-310);
    ASSERT_EQ(status.code, wbik::StepCode::NonFiniteVelocity) << wbik::toString(status.code);
  }
  PouringState(twin.faulty).expectEqual(before);
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, AReferenceOf1e306MetresIsRejectedAndChangesNothing) {
  PouringTwin twin;
  const PouringState before(twin.faulty);
  const Eigen::VectorXd reference = twin.faulty.relativePosition().reference();
  for (int k = 0; k < 1000; ++k) {
    twin.faulty.relativePosition().setReference(Eigen::Vector3d(0.0, 0.0, 1e306));
    const wbik::SolverStatus status = twin.faulty.solver().step(twin.data, twin.faulty.q(), 0.002);
    ASSERT_EQ(status.code, wbik::StepCode::NonFiniteVelocity) << wbik::toString(status.code);
  }
  twin.faulty.relativePosition().setReference(reference);
  PouringState(twin.faulty).expectEqual(before);
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, AFloatingBaseTwistThatOverflowsTheExponentialIsRejected) {
  // dt * v is finite (q + dt v passes its check), but the SE(3) exponential of a rotation of
  // 8.6e307 rad is not (found by fuzz_solver): the step is refused and nothing moves.
  const wbik::Model& model = wbik_test::smallTree();
  wbik::TaskSet tasks;
  wbik::Solver solver(model, tasks, nullptr);
  solver.setHeldOut({"base_wx"});
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  const Eigen::VectorXd before = q;
  Eigen::VectorXd held = Eigen::VectorXd::Zero(model.nv());
  held[model.velocityIndex("base_wx")] = -0.477;
  for (int k = 0; k < 3; ++k) {
    const wbik::SolverStatus status = solver.step(data, q, DBL_MAX, held);
    ASSERT_EQ(status.code, wbik::StepCode::NonFiniteVelocity) << wbik::toString(status.code);
    EXPECT_TRUE(bitwiseEqual(q, before));
  }
  ASSERT_TRUE(solver.step(data, q, 0.01, held).ok());
  EXPECT_TRUE(q.allFinite());
  EXPECT_FALSE(bitwiseEqual(q, before));
}

TEST(HostileStep, ARejectedStepDoesNotMoveTheIntervalsOfThePaperCase) {
  // 1000 rejections used to walk the box from 0.018 to 0.030 m and the cone from 0.10 to 0.20
  // rad while q stayed put. dt = 1e-309 makes the task velocity overflow after the intervals ran.
  PouringTwin twin;
  const double box = twin.faulty.box()->displacement().norm();
  const double cone = twin.faulty.cone()->displacementAngle();
  for (int k = 0; k < 1000; ++k)
    ASSERT_FALSE(twin.faulty.solver().step(twin.data, twin.faulty.q(), 1e-309).ok());
  EXPECT_EQ(twin.faulty.box()->displacement().norm(), box);
  EXPECT_EQ(twin.faulty.cone()->displacementAngle(), cone);
}

// ---- a small arm with faults injected into a task and the cost ----

// A position task that can produce a NaN error (its Jacobian stays finite) or a NaN in one
// column of its Jacobian.
class FaultyPositionTask : public wbik::PositionTask {
 public:
  using PositionTask::PositionTask;
  bool nan_error = false;
  int nan_column = -1;
  void update(const wbik::Model& model, const wbik::Data& data,
              Eigen::Ref<Eigen::MatrixXd> jacobian) override {
    PositionTask::update(model, data, jacobian);
    if (nan_column >= 0) jacobian(0, nan_column) = kNaN;
  }
  void error(Eigen::Ref<Eigen::VectorXd> e) const override {
    PositionTask::error(e);
    if (nan_error) e[1] = kNaN;
  }
};

// The joint-limit cost with a NaN in one gradient entry on demand.
class FaultyCost : public wbik::Cost {
 public:
  explicit FaultyCost(const wbik::Model& model) : inner_(model) { setModel(model); }
  int nan_entry = -1;
  double value(const wbik::Model& m, const wbik::Data& d,
               const Eigen::Ref<const Eigen::VectorXd>& q) const override {
    return inner_.value(m, d, q);
  }
  void gradient(const wbik::Model& m, const wbik::Data& d,
                const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::VectorXd> g) const override {
    inner_.gradient(m, d, q, g);
    if (nan_entry >= 0) g[nan_entry] = kNaN;
  }
  bool framesRead(std::vector<int>&) const override { return true; }

 private:
  wbik::JointLimitCost inner_;
};

// The arm with a box interval on the tip, a held-out coordinate moving at 0.3 rad/s and a cost.
struct ArmSetup {
  const wbik::Model& model;
  wbik::TaskSet tasks;
  FaultyPositionTask& tip;
  wbik::BoxInterval& box;
  FaultyCost cost;
  wbik::Solver solver;
  wbik::Data data;
  Eigen::VectorXd q, held;

  explicit ArmSetup(const wbik::Model& m)
      : model(m),
        tip(tasks.add<FaultyPositionTask>(m, "tip")),
        box(tasks.attachInterval<wbik::BoxInterval>(tip, Eigen::Vector3d::Constant(0.05), 2.0,
                                                    0.01)),
        cost(m),
        solver(m, tasks, &cost),
        data(m),
        q(Eigen::VectorXd::Constant(m.nv(), 0.3)),
        held(Eigen::VectorXd::Zero(m.nv())) {
    solver.setHeldOut({"j3"});
    held[3] = 0.3;
    tip.setReference(Eigen::Vector3d(0.9, 0.4, 0.3));
  }
  wbik::SolverStatus step() { return solver.step(data, q, 0.01, held); }
};

const wbik::Model& arm() {
  static const wbik::Model model = wbik_test::makeArm(7);
  return model;
}

struct ArmTwin {
  ArmSetup faulty{arm()}, clean{arm()};
  ArmTwin() {
    for (int k = 0; k < 50; ++k) {
      EXPECT_TRUE(faulty.step().ok());
      EXPECT_TRUE(clean.step().ok());
    }
    EXPECT_GT(faulty.box.displacement().norm(), 1e-4);
  }
  void expectTwinsStayEqual() {
    for (int k = 0; k < 50; ++k) {
      ASSERT_TRUE(faulty.step().ok());
      ASSERT_TRUE(clean.step().ok());
      ASSERT_TRUE(bitwiseEqual(faulty.q, clean.q)) << "step " << k;
      ASSERT_TRUE(bitwiseEqual(faulty.box.displacement(), clean.box.displacement()));
      ASSERT_TRUE(bitwiseEqual(faulty.tip.command(), clean.tip.command()));
    }
  }
};

TEST(HostileStep, ANaNTaskErrorAfterTheIntervalsRanIsUndone) {
  ArmTwin twin;
  const Eigen::VectorXd q = twin.faulty.q, box = twin.faulty.box.displacement();
  const Eigen::VectorXd command = twin.faulty.tip.command();
  twin.faulty.tip.nan_error = true;
  for (int k = 0; k < 1000; ++k)
    ASSERT_EQ(twin.faulty.step().code, wbik::StepCode::NumericalFailure);
  twin.faulty.tip.nan_error = false;
  EXPECT_TRUE(bitwiseEqual(twin.faulty.q, q));
  EXPECT_TRUE(bitwiseEqual(twin.faulty.box.displacement(), box));
  EXPECT_TRUE(bitwiseEqual(twin.faulty.tip.command(), command));
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, ANaNInAMovingHeldOutColumnIsUndone) {
  ArmTwin twin;
  const Eigen::VectorXd q = twin.faulty.q, box = twin.faulty.box.displacement();
  twin.faulty.tip.nan_column = 3;  // j3, held out and moving
  for (int k = 0; k < 1000; ++k)
    ASSERT_EQ(twin.faulty.step().code, wbik::StepCode::NumericalFailure);
  twin.faulty.tip.nan_column = -1;
  EXPECT_TRUE(bitwiseEqual(twin.faulty.q, q));
  EXPECT_TRUE(bitwiseEqual(twin.faulty.box.displacement(), box));
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, ACostGradientWithOneNaNEntryIsReportedAndUndone) {
  ArmTwin twin;
  const Eigen::VectorXd q = twin.faulty.q, box = twin.faulty.box.displacement();
  for (int entry : {0, 2, 6}) {
    twin.faulty.cost.nan_entry = entry;
    for (int k = 0; k < 100; ++k)
      ASSERT_EQ(twin.faulty.step().code, wbik::StepCode::InvalidGradient) << "entry " << entry;
  }
  twin.faulty.cost.nan_entry = -1;
  EXPECT_TRUE(bitwiseEqual(twin.faulty.q, q));
  EXPECT_TRUE(bitwiseEqual(twin.faulty.box.displacement(), box));
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, AHeldOutEntryOfTheGradientIsNotUsed) {
  // The gradient enters q-dot through the active columns only; a NaN where the balance
  // controller owns the coordinate changes nothing, and the step goes through.
  ArmTwin twin;
  twin.faulty.cost.nan_entry = 3;
  twin.clean.cost.nan_entry = -1;
  twin.expectTwinsStayEqual();
}

TEST(HostileStep, SolveReportsANaNGradientWithoutTouchingTheOutput) {
  ArmSetup s(arm());
  const int nv = arm().nv();
  Eigen::MatrixXd J = Eigen::MatrixXd::Random(3, nv);
  Eigen::VectorXd xdot = Eigen::VectorXd::Ones(3), g = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd qdot = Eigen::VectorXd::Constant(nv, 7.0);
  g[1] = kNaN;
  EXPECT_EQ(s.solver.solve(J, xdot, g, qdot).code, wbik::StepCode::InvalidGradient);
  g[1] = 0.0;
  J(2, 2) = kNaN;
  EXPECT_EQ(s.solver.solve(J, xdot, g, qdot).code, wbik::StepCode::NumericalFailure);
  J(2, 2) = 0.0;
  xdot[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.solver.solve(J, xdot, g, qdot).code, wbik::StepCode::InvalidReference);
  EXPECT_TRUE((qdot.array() == 7.0).all());
}

// ---- the invariant over extreme inputs ----

// Ok: q finite, and every bounded, solver-driven coordinate that started inside its limits is
// still inside them; one that started outside (docs/limits.md) has not moved away from its
// range, and has moved by at most its velocity limit times dt. Otherwise: q bit for bit as
// before, and the task commands and interval displacements too.
void expectTransaction(pouring::Scenario& s, wbik::Data& data, Eigen::VectorXd q_start, double dt,
                       const char* what) {
  SCOPED_TRACE(what);
  const wbik::Model& model = s.model();
  s.q() = q_start;
  const PouringState before(s);
  const wbik::SolverStatus status = s.solver().step(data, s.q(), dt);
  if (status.ok()) {
    ASSERT_TRUE(s.q().allFinite());
    for (int i = 0; i < model.nv(); ++i) {
      if (!model.bounded()[static_cast<std::size_t>(i)] || s.solver().heldOut(i)) continue;
      const double lower = model.lowerLimits()[i], upper = model.upperLimits()[i];
      const double start = q_start[i], end = s.q()[i];
      if (start >= lower && start <= upper) {
        EXPECT_GE(end, lower) << model.dofNames()[std::size_t(i)];
        EXPECT_LE(end, upper) << model.dofNames()[std::size_t(i)];
        continue;
      }
      auto outside = [&](double x) { return std::max({0.0, lower - x, x - upper}); };
      EXPECT_LE(outside(end), outside(start)) << model.dofNames()[std::size_t(i)];
      const double v = model.velocityLimits()[i];
      if (v > 0.0 && std::isfinite(v)) {
        EXPECT_LE(std::abs(end - start), v * dt * (1.0 + 1e-12) + 1e-12 * std::abs(start))
            << model.dofNames()[std::size_t(i)];
      }
    }
  } else {
    PouringState(s).expectEqual(before);
  }
}

TEST(HostileStep, ExtremeConfigurationsAndTimeStepsKeepTheInvariant) {
  pouring::Settings settings;
  pouring::Scenario s(pouringModel(), pouring::paperCases()[3], settings);
  for (int k = 0; k < 700; ++k)
    ASSERT_TRUE(s.step().ok());
  wbik::Data data(pouringModel());
  const Eigen::VectorXd q0 = s.q();
  const wbik::Model& model = pouringModel();
  const double extremes[] = {DBL_MAX, -DBL_MAX, 1e300, -1e300, 1e-310, DBL_MIN, 1e15};
  for (int i = 0; i < model.nv(); ++i) {
    for (double x : extremes) {
      Eigen::VectorXd q = q0;
      q[i] = x;
      expectTransaction(s, data, q, settings.dt, model.dofNames()[std::size_t(i)].c_str());
    }
  }
  for (double dt : {1e-310, 1e-300, DBL_MIN, 1e-12, 1e3, 1e300, DBL_MAX})
    expectTransaction(s, data, q0, dt, "extreme dt");
  for (double r : {1e306, -1e306, DBL_MAX, 1e150}) {
    const Eigen::VectorXd reference = s.relativePosition().reference();
    s.relativePosition().setReference(Eigen::Vector3d(r, 0.0, 0.1));
    expectTransaction(s, data, q0, settings.dt, "extreme reference");
    s.relativePosition().setReference(reference);
  }
}

TEST(HostileStep, ACoordinateAtDblMaxWithTheJointLimitCostIsRejected) {
  // This used to return Ok with a NaN q. Whatever the outcome, q is finite or untouched.
  const wbik::Model& model = arm();
  wbik::TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.5, 0.5, 0.5));
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  wbik::SolverOptions no_clamp;
  no_clamp.clamp_position = false;
  no_clamp.clamp_velocity = false;
  for (const wbik::SolverOptions& options : {wbik::SolverOptions(), no_clamp}) {
    solver.setOptions(options);
    Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nv(), 0.2);
    q[2] = DBL_MAX;
    const Eigen::VectorXd before = q;
    const wbik::SolverStatus status = solver.step(data, q, 0.01);
    if (status.ok()) {
      EXPECT_TRUE(q.allFinite());
    } else {
      EXPECT_TRUE(bitwiseEqual(q, before)) << wbik::toString(status.code);
    }
  }
}

}  // namespace
