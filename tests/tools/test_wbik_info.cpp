// wbik-info on real files: its JSON must parse and agree with the Model the library loads from
// the same file (counts, names, limits, mimic couplings, frame positions), and the text output
// must name what the JSON holds.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "wbik/data.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/urdf.hpp"

namespace {

struct ToolRun {
  int status = -1;
  std::string output;
};

ToolRun run(const std::string& arguments) {
  ToolRun r;
  const std::string command = std::string(WBIK_INFO_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0)
    r.output.append(buffer, n);
  r.status = pclose(pipe);
  return r;
}

double limitOf(const nlohmann::json& value) {
  return value.is_null() ? INFINITY : value.get<double>();
}

void checkAgainstModel(const std::string& path, std::size_t expected_mimics) {
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent";
  const ToolRun r = run("--json " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json info = nlohmann::json::parse(r.output);
  const wbik::Model model = wbik::loadUrdfFile(path);

  const auto& n = info.at("counts");
  EXPECT_EQ(n.at("links").get<std::size_t>(), model.spec().links.size());
  EXPECT_EQ(n.at("joints").get<std::size_t>(), model.spec().joints.size());
  EXPECT_EQ(n.at("coordinates").get<int>(), model.nq());
  EXPECT_EQ(n.at("velocity_coordinates").get<int>(), model.nv());
  EXPECT_EQ(n.at("elementary_joints").get<int>(), model.numJoints());
  EXPECT_EQ(n.at("frames").get<int>(), model.numFrames());
  EXPECT_EQ(n.at("mimic_joints").get<std::size_t>(), expected_mimics);
  EXPECT_EQ(info.at("mimic").size(), expected_mimics);
  EXPECT_EQ(info.at("joints").size(), model.spec().joints.size());
  EXPECT_EQ(info.at("collisions").size(), n.at("collisions").get<std::size_t>());
  EXPECT_NEAR(info.at("total_mass").get<double>(), model.totalMass(), 1e-9);
  EXPECT_EQ(info.at("root").get<std::string>(), model.rootName());

  // Every coordinate, with its limits and zero point.
  ASSERT_EQ(info.at("coordinates").size(), static_cast<std::size_t>(model.nq()));
  for (int i = 0; i < model.nq(); ++i) {
    const auto& c = info["coordinates"][static_cast<std::size_t>(i)];
    EXPECT_EQ(c.at("name").get<std::string>(), model.dofNames()[static_cast<std::size_t>(i)]);
    EXPECT_EQ(limitOf(c.at("lower")), model.lowerLimits()[i]);
    EXPECT_EQ(limitOf(c.at("upper")), model.upperLimits()[i]);
    EXPECT_EQ(c.at("zero_point").get<double>(), model.zeroPoints()[i]);
  }
  // Every coordinate is driven by exactly one listed joint.
  std::size_t listed = 0;
  for (const auto& j : info["joints"])
    for (const auto& c : j.at("coordinates")) {
      EXPECT_TRUE(model.hasDof(c.get<std::string>())) << c;
      ++listed;
    }
  EXPECT_EQ(listed, static_cast<std::size_t>(model.nq()));
  // Mimic joints: leader and multiplier as the model resolved them.
  for (const auto& m : info["mimic"]) {
    const std::size_t e =
        static_cast<std::size_t>(model.jointIndex(m.at("joint").get<std::string>()));
    EXPECT_EQ(model.dofIndex(m.at("leader").get<std::string>()), model.jointDofs()[e]);
    EXPECT_EQ(m.at("multiplier").get<double>(), model.mimicMultipliers()[e]);
  }
  // Frame names and positions at the zero points, from an independent forward kinematics call.
  wbik::Data data(model);
  wbik::forwardKinematics(model, data, model.zeroPoints());
  ASSERT_EQ(info.at("frames").size(), static_cast<std::size_t>(model.numFrames()));
  for (int f = 0; f < model.numFrames(); ++f) {
    const auto& jf = info["frames"][static_cast<std::size_t>(f)];
    EXPECT_EQ(jf.at("name").get<std::string>(), model.frame(f).name);
    const auto& p = jf.at("position_at_zero_points");
    const Eigen::Vector3d expected = data.frame_pose[static_cast<std::size_t>(f)].translation();
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(p[static_cast<std::size_t>(k)].get<double>(), expected[k], 1e-12);
  }
  // The tree holds every link once.
  std::size_t links = 0;
  std::function<void(const nlohmann::json&)> count = [&](const nlohmann::json& node) {
    ++links;
    for (const auto& child : node.at("children"))
      count(child.at("child"));
  };
  count(info.at("tree"));
  EXPECT_EQ(links, model.spec().links.size());

  // The text output names every frame.
  const ToolRun text = run(path);
  ASSERT_EQ(text.status, 0) << text.output;
  for (int f = 0; f < model.numFrames(); ++f)
    EXPECT_NE(text.output.find(model.frame(f).name), std::string::npos) << model.frame(f).name;
}

}  // namespace

TEST(WbikInfo, Asimo21AgreesWithTheModel) {
  checkAgainstModel(std::string(WBIK_MODELS_DIR) + "/asimo21.urdf", 0);
}

TEST(WbikInfo, PandaAgreesWithTheModelWithItsMimicFingerAndCollisionBoxes) {
  const std::string path = std::string(WBIK_SHARED_URDF_DIR) + "/panda.urdf";
  checkAgainstModel(path, 1);
  if (IsSkipped()) return;
  const nlohmann::json info = nlohmann::json::parse(run("--json " + path).output);
  EXPECT_EQ(info["mimic"][0]["joint"], "panda_finger_joint2");
  EXPECT_EQ(info["mimic"][0]["leader"], "panda_finger_joint1");
  // The URDF's collision elements: a mesh per arm link and the hand, four boxes per finger.
  std::size_t boxes = 0, meshes = 0;
  for (const auto& c : info["collisions"]) {
    boxes += c["geometry"]["type"] == "box";
    meshes += c["geometry"]["type"] == "mesh";
  }
  EXPECT_EQ(boxes, 8u);
  EXPECT_EQ(meshes, 9u);
}

TEST(WbikInfo, FloatingRootAddsSevenPositionAndSixVelocityCoordinates) {
  const std::string path = std::string(WBIK_MODELS_DIR) + "/asimo21.urdf";
  const nlohmann::json fixed = nlohmann::json::parse(run("--json " + path).output);
  const ToolRun r = run("--json --root-joint floating " + path);
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json floating = nlohmann::json::parse(r.output);
  EXPECT_EQ(floating["counts"]["coordinates"].get<int>(),
            fixed["counts"]["coordinates"].get<int>() + 7);
  EXPECT_EQ(floating["counts"]["velocity_coordinates"].get<int>(),
            fixed["counts"]["velocity_coordinates"].get<int>() + 6);
  EXPECT_EQ(floating["coordinates"][6]["name"].get<std::string>(), "root_joint_qw");
  EXPECT_TRUE(floating["coordinates"][6]["velocity_index"].is_null());
}

TEST(WbikInfo, BadInputFailsWithAMessage) {
  const ToolRun missing = run("/nonexistent/robot.urdf");
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.output.find("robot.urdf"), std::string::npos) << missing.output;
  const ToolRun help = run("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("--json"), std::string::npos) << help.output;
}
