// TrajectoryRecorder: what it writes is read back with an independent JSON parser (nlohmann-json)
// and compared with what was recorded; recording allocates nothing once reserved; the pouring
// recording puts each command inside its interval.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pouring_scenario.hpp"
#include "support/allocation_counter.hpp"
#include "support/arm_model.hpp"
#include "support/test_support.hpp"
#include "wbik/joint_limit_cost.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/trajectory_recorder.hpp"

namespace {

using nlohmann::json;

json written(const std::vector<const wbik::TrajectoryRecorder*>& recorders) {
  std::ostringstream out;
  wbik::TrajectoryRecorder::write(out, recorders);
  return json::parse(out.str());  // throws (fails the test) on invalid JSON
}

Eigen::VectorXd vector(const json& array) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = array[i].get<double>();
  return v;
}

/// An arm whose second joint is continuous (no limits: null in the file).
wbik::Model armWithContinuousJoint() {
  wbik::ModelSpec spec = wbik_test::makeArm(3).spec();
  spec.joints[1].type = wbik::JointType::Continuous;
  return wbik::ModelBuilder(spec).build();
}

TEST(TrajectoryRecorder, WritesWhatWasRecordedAsValidJson) {
  const wbik::Model model = armWithContinuousJoint();
  wbik::Data data(model);
  wbik::TrajectoryRecorder recorder(model, "arm \"A\"\n\ttest");  // escaping
  recorder.setUrdfPath("models/arm.urdf");
  recorder.setDescription("a\\b");
  const int tip = recorder.addFrame("tip");
  const int cost = recorder.addCost("joint_limit");
  recorder.addCost("unset");
  const int box = recorder.addBox("tip_box");
  const int cone = recorder.addCone("tip_cone");
  const int scale = recorder.addStatusValue("task_scale");
  EXPECT_EQ(tip, 0);
  recorder.reserve(3);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd q(3);
    q << 0.1 * k + 1.0 / 3.0, -0.7 + 1e-12 * k, 2.0 * k;
    qs.push_back(q);
    wbik::forwardKinematics(model, data, q);
    wbik::SolverStatus status;
    status.code = k == 2 ? wbik::StepCode::NumericalFailure : wbik::StepCode::Ok;
    status.task_rows = 6 + k;
    status.min_singular_value = 0.25 * k;
    status.damping = 1e-3 * k;
    status.damped = k == 1;
    status.velocity_clamped = k == 2;
    if (k == 1) {
      ASSERT_TRUE(recorder.record(0.01 * k, q, data));  // no status: the fields are left out
    } else {
      ASSERT_TRUE(recorder.record(0.01 * k, q, data, status));
    }
    EXPECT_TRUE(recorder.setCost(cost, k == 0 ? std::numeric_limits<double>::quiet_NaN() : k));
    EXPECT_TRUE(
        recorder.setBox(box, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, 0, 0.3),
                        Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * k, Eigen::Vector3d::UnitZ())),
                        Eigen::Vector3d(1.05, 2, 3), Eigen::Vector3d(1, 2, 3.1)));
    if (k != 1) {
      EXPECT_TRUE(recorder.setCone(cone, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitZ(), 0.3,
                                   Eigen::Vector3d(0, 0.1, 1).normalized(),
                                   Eigen::Vector3d::UnitX()));
    }
    EXPECT_TRUE(recorder.setStatusValue(scale, 1.0 - 0.5 * k));
  }
  EXPECT_FALSE(recorder.setCost(7, 1.0));  // unknown id: nothing set
  EXPECT_FALSE(recorder.setStatusValue(-1, 1.0));
  EXPECT_EQ(recorder.size(), 3);

  const json file = written({&recorder});
  EXPECT_EQ(file["format"], "wbik-trajectory");
  EXPECT_EQ(file["version"], wbik::TrajectoryRecorder::kFormatVersion);
  EXPECT_EQ(file["model"]["urdf_path"], "models/arm.urdf");
  EXPECT_FALSE(file["model"].contains("urdf"));
  EXPECT_EQ(file["coordinates"]["names"].get<std::vector<std::string>>(), model.dofNames());
  EXPECT_EQ(file["coordinates"]["lower"][0].get<double>(), model.lowerLimits()[0]);
  EXPECT_EQ(file["coordinates"]["upper"][2].get<double>(), model.upperLimits()[2]);
  EXPECT_TRUE(file["coordinates"]["lower"][1].is_null());  // continuous: no limit
  EXPECT_TRUE(file["coordinates"]["upper"][1].is_null());
  ASSERT_EQ(file["trajectories"].size(), 1u);
  const json& trajectory = file["trajectories"][0];
  EXPECT_EQ(trajectory["name"], "arm \"A\"\n\ttest");
  EXPECT_EQ(trajectory["description"], "a\\b");
  EXPECT_EQ(trajectory["frames"], json::array({"tip"}));
  EXPECT_EQ(trajectory["costs"], json::array({"joint_limit", "unset"}));
  EXPECT_EQ(trajectory["dropped_samples"], 0);
  ASSERT_EQ(trajectory["samples"].size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const json& s = trajectory["samples"][static_cast<std::size_t>(k)];
    EXPECT_NEAR(s["t"].get<double>(), 0.01 * k, 1e-15);
    EXPECT_LE((vector(s["q"]) - qs[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-8);
    // The frame's pose as forward kinematics gives it, the rotation through the quaternion.
    wbik::forwardKinematics(model, data, qs[static_cast<std::size_t>(k)]);
    const Eigen::Isometry3d& pose =
        data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))];
    const json& frame = s["frames"]["tip"];
    EXPECT_LE((vector(frame["position"]) - pose.translation()).norm(), 1e-8);
    const Eigen::Vector4d xyzw = vector(frame["orientation"]);
    const Eigen::Quaterniond read(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
    EXPECT_LE((read.toRotationMatrix() - pose.linear()).cwiseAbs().maxCoeff(), 1e-8);
    if (k == 0) {
      EXPECT_TRUE(s["costs"]["joint_limit"].is_null());  // NaN
    } else {
      EXPECT_EQ(s["costs"]["joint_limit"].get<double>(), k);
    }
    EXPECT_TRUE(s["costs"]["unset"].is_null());
    const json& b = s["boxes"]["tip_box"];
    EXPECT_EQ(vector(b["centre"]), Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(vector(b["half_sizes"]), Eigen::Vector3d(0.1, 0, 0.3));
    EXPECT_NEAR(vector(b["orientation"])[2], std::sin(0.25 * k), 1e-9);  // z of the quaternion
    EXPECT_EQ(vector(b["command"]), Eigen::Vector3d(1.05, 2, 3));
    EXPECT_EQ(vector(b["actual"]), Eigen::Vector3d(1, 2, 3.1));
    if (k == 1) {
      EXPECT_TRUE(s["cones"]["tip_cone"].is_null());
      EXPECT_FALSE(s["status"].contains("code"));
    } else {
      const json& c = s["cones"]["tip_cone"];
      EXPECT_EQ(c["half_angle"].get<double>(), 0.3);
      EXPECT_LE((vector(c["command"]) - Eigen::Vector3d(0, 0.1, 1).normalized()).norm(), 1e-9);
      EXPECT_EQ(s["status"]["code"], k == 0 ? "ok" : "numerical_failure");
      EXPECT_EQ(s["status"]["task_rows"], 6 + k);
      EXPECT_EQ(s["status"]["min_singular_value"].get<double>(), 0.25 * k);
      EXPECT_EQ(s["status"]["damped"], false);
      EXPECT_EQ(s["status"]["velocity_clamped"], k == 2);
      EXPECT_EQ(s["status"]["position_clamped"], false);
    }
    EXPECT_EQ(s["status"]["task_scale"].get<double>(), 1.0 - 0.5 * k);
  }
}

TEST(TrajectoryRecorder, RecordingAllocatesNothingOnceReserved) {
  const wbik::Model model = wbik_test::makeArm(12);
  wbik::Data data(model);
  wbik::TrajectoryRecorder recorder(model);
  recorder.addFrame("tip");
  recorder.addFrame("link5");
  const int cost = recorder.addCost("joint_limit");
  const int box = recorder.addBox("box");
  const int cone = recorder.addCone("cone");
  const int extra = recorder.addStatusValue("scale");
  recorder.reserve(200);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.1);
  wbik::forwardKinematics(model, data, q);
  const wbik::SolverStatus status;
  const Eigen::Vector3d p(0.1, 0.2, 0.3);
  wbik_test::AllocationScope scope;
  for (int k = 0; k < 250; ++k) {  // 50 more than reserved: refused, still without allocating
    q[k % model.nq()] += 1e-3;
    const bool kept = recorder.record(1e-3 * k, q, data, status);
    EXPECT_EQ(kept, k < 200);
    recorder.setCost(cost, 0.5);
    recorder.setBox(box, p, p, Eigen::Quaterniond::Identity(), p, p);
    recorder.setCone(cone, p, Eigen::Vector3d::UnitZ(), 0.2, Eigen::Vector3d::UnitZ(), p);
    recorder.setStatusValue(extra, 1.0);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_EQ(recorder.size(), 200);
  EXPECT_EQ(recorder.droppedSamples(), 50);
  EXPECT_EQ(written({&recorder})["trajectories"][0]["dropped_samples"], 50);
}

TEST(TrajectoryRecorder, RejectsBadSetUpAndInput) {
  const wbik::Model model = wbik_test::makeArm(3);
  const wbik::Model other = wbik_test::makeArm(4);
  wbik::Data data(model);
  wbik::TrajectoryRecorder recorder(model);
  EXPECT_THROW(recorder.addFrame("tipp"), wbik::ModelError);
  try {
    recorder.addFrame("tipp");
  } catch (const wbik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("tip"), std::string::npos) << e.what();
  }
  recorder.addCost("c");
  EXPECT_THROW(recorder.addCost("c"), std::invalid_argument);
  EXPECT_THROW(recorder.reserve(-1), std::invalid_argument);
  EXPECT_THROW(recorder.setPrecision(0), std::invalid_argument);
  EXPECT_FALSE(recorder.record(0.0, Eigen::VectorXd::Zero(3), data));  // not reserved yet
  recorder.reserve(4);
  EXPECT_THROW(recorder.addBox("late"), std::logic_error);
  EXPECT_FALSE(recorder.setCost(0, 1.0));                              // no sample yet
  EXPECT_FALSE(recorder.record(0.0, Eigen::VectorXd::Zero(2), data));  // wrong size
  EXPECT_EQ(recorder.size(), 0);
  wbik::TrajectoryRecorder mismatched(other);
  mismatched.reserve(1);
  std::ostringstream out;
  EXPECT_THROW(wbik::TrajectoryRecorder::write(out, {&recorder, &mismatched}),
               std::invalid_argument);
  EXPECT_THROW(wbik::TrajectoryRecorder::write(out, {}), std::invalid_argument);
  EXPECT_THROW(recorder.writeFile("/nonexistent-directory/trajectory.json"), std::runtime_error);
}

// The pouring recording (as `pouring --trajectory` writes it): the box and cone of case 4 hold
// their command, the actual points are the task frames, and the cases share one file.
TEST(TrajectoryRecorder, PouringCommandsLieInsideTheirIntervals) {
  using namespace wbik::pouring;
  const wbik::Model model = makeModel(wbik_test::modelPath("asimo21.urdf"));
  Settings settings;
  settings.duration = 5.0;  // through the pouring, to the bottle upside down
  wbik::TrajectoryRecorder case1(model, "case 1"), case4(model, "case 4");
  run(model, paperCases()[0], settings, nullptr, 10, &case1);
  run(model, paperCases()[3], settings, nullptr, 10, &case4);
  const json file = written({&case1, &case4});
  ASSERT_EQ(file["trajectories"].size(), 2u);
  EXPECT_EQ(file["model"]["name"], "asimo21");
  const json& one = file["trajectories"][0];
  EXPECT_TRUE(one["boxes"].empty());
  EXPECT_TRUE(one["cones"].empty());
  const json& four = file["trajectories"][1];
  EXPECT_EQ(four["boxes"], json::array({"bottle_tip"}));
  EXPECT_EQ(four["cones"], json::array({"glass_axis"}));
  const auto& samples = four["samples"];
  EXPECT_EQ(samples.size(), 250u);
  double largest_offset = 0.0, largest_angle = 0.0;
  for (const json& s : samples) {
    const json& box = s["boxes"]["bottle_tip"];
    const Eigen::Vector3d offset = vector(box["command"]) - vector(box["centre"]);
    EXPECT_TRUE((offset.cwiseAbs().array() <= vector(box["half_sizes"]).array() + 1e-9).all())
        << offset.transpose();
    EXPECT_LE((vector(box["actual"]) - vector(s["frames"]["bottle_tip"]["position"])).norm(), 1e-8);
    const json& cone = s["cones"]["glass_axis"];
    const double angle = wbik::pouring::angleBetween(vector(cone["axis"]), vector(cone["command"]));
    EXPECT_LE(angle, cone["half_angle"].get<double>() + 1e-8);
    EXPECT_LE((vector(cone["apex"]) - vector(s["frames"]["glass_orifice"]["position"])).norm(),
              1e-8);
    largest_offset = std::max(largest_offset, offset.cwiseAbs().maxCoeff());
    largest_angle = std::max(largest_angle, angle);
    EXPECT_EQ(s["status"]["code"], "ok");
  }
  // The intervals are used, not only respected: the commands reach the rims.
  EXPECT_GT(largest_offset, 0.015);
  EXPECT_GT(largest_angle, 14.0 * kDeg);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The snippet of docs/viewer.md, compiled and run; the next test checks that the document shows
// exactly this code.
TEST(TrajectoryRecorder, DocsSnippetRecordsALoop) {
  const wbik::Model model = wbik_test::makeArm(6);
  const std::string urdf_text = "<robot name=\"arm\"/>";
  wbik::TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "tip").setReference(Eigen::Vector3d(0.8, 0.4, 0.3));
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.nq(), 0.2);
  const double dt = 0.01;
  const int steps = 50;
  const std::string path = testing::TempDir() + "/wbik_docs_snippet_trajectory.json";
  // BEGIN SNIPPET recorder
  wbik::TrajectoryRecorder recorder(model, "reaching");
  recorder.setUrdfText(urdf_text);  // or setUrdfPath("robot.urdf"), relative to the file
  recorder.addFrame("tip");
  const int cost_channel = recorder.addCost("joint_limit");
  recorder.reserve(steps);
  for (int k = 0; k < steps; ++k) {
    const wbik::SolverStatus status = solver.step(data, q, dt);
    wbik::forwardKinematics(model, data, q);  // the recorder reads the frames' poses from data
    recorder.record((k + 1) * dt, q, data, status);
    recorder.setCost(cost_channel, cost.value(q));
  }
  recorder.writeFile(path);
  // END SNIPPET recorder
  const json file = json::parse(readText(path));
  EXPECT_EQ(file["model"]["urdf"], urdf_text);
  const json& samples = file["trajectories"][0]["samples"];
  ASSERT_EQ(samples.size(), 50u);
  EXPECT_NEAR(samples[49]["t"].get<double>(), 0.5, 1e-12);
  EXPECT_LE((vector(samples[49]["q"]) - q).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_NEAR(samples[49]["costs"]["joint_limit"].get<double>(), cost.value(q), 1e-8);
  EXPECT_LE((vector(samples[49]["frames"]["tip"]["position"]) -
             data.frame_pose[static_cast<std::size_t>(model.frameIndex("tip"))].translation())
                .norm(),
            1e-8);
  EXPECT_EQ(samples[0]["status"]["code"], "ok");
  std::remove(path.c_str());
}

TEST(TrajectoryRecorder, DocsShowTheCompiledSnippet) {
  const std::string source =
      readText(std::string(WBIK_SOURCE_DIR) + "/tests/test_trajectory_recorder.cpp");
  const std::string begin = "  // BEGIN SNIPPET recorder\n", end = "  // END SNIPPET recorder";
  const std::size_t from = source.find(begin) + begin.size(), to = source.find(end);
  ASSERT_LT(from, to);
  std::istringstream lines(source.substr(from, to - from));
  std::string code, line;
  while (std::getline(lines, line))
    code += (line.size() >= 2 ? line.substr(2) : std::string()) + "\n";
  const std::string doc = readText(std::string(WBIK_SOURCE_DIR) + "/docs/viewer.md");
  const std::string marker = "<!-- snippet: recorder -->\n```cpp\n";
  const std::size_t at = doc.find(marker);
  ASSERT_NE(at, std::string::npos) << "docs/viewer.md lacks the recorder snippet";
  const std::size_t start = at + marker.size();
  EXPECT_EQ(doc.substr(start, doc.find("```\n", start) - start), code);
}

}  // namespace
