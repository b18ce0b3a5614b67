// The code snippet of docs/collision.md, compiled and run so that it cannot rot. It lies between
// "BEGIN SNIPPET name" and "END SNIPPET name" comments and must equal the block that follows
// "<!-- snippet: name -->" in the document (the last test checks that).

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "wbik/tasks/position_task.hpp"
#include "wbik/wbik.hpp"

namespace {

std::string readFile(const std::string& path) {
  std::ifstream file(path);
  std::stringstream s;
  s << file.rdbuf();
  return s.str();
}

TEST(DocsCollisionSnippets, Collision) {
  const std::string urdf_path = std::string(WBIK_MODELS_DIR) + "/asimo21.urdf";
  const std::string srdf_path = testing::TempDir() + "/wbik_docs_collision.srdf";
  std::ofstream(srdf_path) << R"(<robot name="asimo21">
  <disable_collisions link1="l_forearm" link2="upper_body" reason="Adjacent"/>
</robot>)";
  // BEGIN SNIPPET collision
  const wbik::Model model = wbik::loadUrdfFile(urdf_path);
  wbik::collision::CollisionModel shapes = wbik::collision::loadUrdfCollisionFile(model, urdf_path);
  wbik::collision::applySrdfFile(shapes, srdf_path);  // optional exclusions
  std::cout << shapes.summary() << "\n";              // lists the links without shapes
  shapes.addShape("forearm", "l_forearm", wbik::collision::Shape::capsule(0.04, 0.25));
  const int table = shapes.addObstacle("table", wbik::collision::Shape::box({1.0, 0.8, 0.05}),
                                       Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.0, 0.7)));

  const wbik::JointLimitCost limits(model);
  wbik::CollisionCost collision(model, shapes, /*safety_distance=*/0.05, /*weight=*/1.0);
  wbik::WeightedCostSum cost(model);
  cost.add(limits, 1.0).add(collision, 10.0);
  // END SNIPPET collision
  wbik::TaskSet tasks;
  tasks.add<wbik::PositionTask>(model, "l_hand_ref");
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  collision.setObstaclePose(table, Eigen::Isometry3d(Eigen::Translation3d(0.6, 0.1, 0.7)));
  EXPECT_TRUE(solver.step(data, q, 1e-3).ok());
  EXPECT_EQ(shapes.pairs().size(), 1u);  // the forearm against the table
  EXPECT_EQ(collision.collisionModel()
                .shapes()[static_cast<std::size_t>(table)]
                .placement.translation()
                .y(),
            0.1);
  std::remove(srdf_path.c_str());
}

// The snippet's body, unindented by two spaces.
std::map<std::string, std::string> sourceSnippets() {
  std::map<std::string, std::string> snippets;
  std::istringstream in(
      readFile(std::string(WBIK_SOURCE_DIR) + "/tests/test_docs_collision_snippets.cpp"));
  std::string line, name, body;
  const std::string begin = "// BEGIN SNIPPET ", end = "// END SNIPPET ";
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    const std::string text = first == std::string::npos ? "" : line.substr(first);
    if (text.rfind(begin, 0) == 0 && text.find('"') == std::string::npos) {
      name = text.substr(begin.size());
      body.clear();
    } else if (text.rfind(end, 0) == 0 && text.find('"') == std::string::npos) {
      snippets[name] = body;
      name.clear();
    } else if (!name.empty()) {
      body += (line.size() >= 2 ? line.substr(2) : std::string()) + "\n";
    }
  }
  return snippets;
}

std::map<std::string, std::string> documentSnippets() {
  std::map<std::string, std::string> snippets;
  std::istringstream in(readFile(std::string(WBIK_SOURCE_DIR) + "/docs/collision.md"));
  std::string line, name, body;
  bool inside = false;
  const std::string marker = "<!-- snippet: ";
  while (std::getline(in, line)) {
    if (line.rfind(marker, 0) == 0) {
      name = line.substr(marker.size(), line.find(" -->") - marker.size());
    } else if (!name.empty() && !inside && line == "```cpp") {
      inside = true;
      body.clear();
    } else if (inside && line == "```") {
      snippets[name] = body;
      inside = false;
      name.clear();
    } else if (inside) {
      body += line + "\n";
    }
  }
  return snippets;
}

TEST(DocsCollisionSnippets, DocumentShowsExactlyTheCompiledCode) {
  const auto source = sourceSnippets();
  const auto document = documentSnippets();
  ASSERT_EQ(source.size(), 1u);
  for (const auto& [name, code] : source) {
    const auto it = document.find(name);
    ASSERT_NE(it, document.end()) << "docs/collision.md lacks snippet '" << name << "'";
    EXPECT_EQ(it->second, code) << "snippet '" << name << "' differs";
  }
  EXPECT_EQ(document.size(), source.size());
}

}  // namespace
