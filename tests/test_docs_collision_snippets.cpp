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

#include "support/doc_snippets.hpp"
#include "wbik/tasks/position_task.hpp"
#include "wbik/wbik.hpp"

namespace {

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

TEST(DocsCollisionSnippets, CollisionConstraint) {
  const std::string urdf_path = std::string(WBIK_MODELS_DIR) + "/asimo21.urdf";
  const wbik::Model model = wbik::loadUrdfFile(urdf_path);
  wbik::collision::CollisionModel shapes(model);
  shapes.addShape("hand", "l_hand_ref", wbik::collision::Shape::sphere(0.05));
  const Eigen::Vector3d hand = [&] {
    wbik::Data d(model);
    wbik::forwardKinematics(model, d, model.zeroPoints());
    return wbik::framePoint(d, model.frameIndex("l_hand_ref"), Eigen::Vector3d::Zero());
  }();
  shapes.addObstacle("post", wbik::collision::Shape::sphere(0.05),
                     Eigen::Isometry3d(Eigen::Translation3d(hand + Eigen::Vector3d(0.13, 0, 0))));
  wbik::TaskSet tasks;
  auto& reach = tasks.add<wbik::PositionTask>(model, "l_hand_ref");
  const wbik::JointLimitCost limits(model);
  wbik::Solver solver(model, tasks, &limits);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  const double dt = 1e-2;
  // BEGIN SNIPPET collision_constraint
  wbik::CollisionConstraintOptions o;
  o.safety_distance = 0.01;     // d_s, m
  o.influence_distance = 0.05;  // d_i, m
  o.approach_speed = 0.5;       // xi, m/s at d_i
  o.max_pairs = 8;              // the closest pairs held per step (rows, fixed at set-up)
  wbik::CollisionConstraint constraint(model, shapes, o);
  solver.setCollisionConstraint(&constraint);  // set-up time; nullptr removes it
  // ... in the loop:
  const wbik::SolverStatus status = solver.step(data, q, dt);
  // status.distances: pairs within d_i, rows held, the closest pair and its distance, met, scale
  // END SNIPPET collision_constraint
  EXPECT_TRUE(status.ok());
  // The hand reaches for the post's centre: it stops at d_s from it.
  reach.setReference(hand + Eigen::Vector3d(0.13, 0, 0));
  for (int k = 0; k < 200; ++k)
    ASSERT_TRUE(solver.step(data, q, dt).ok());
  wbik::forwardKinematics(model, data, q);
  EXPECT_GT(wbik::collision::closestPair(shapes, data.frame_pose).result.distance, 0.009);
}

TEST(DocsCollisionSnippets, DocumentShowsExactlyTheCompiledCode) {
  const auto source = wbik_test::sourceSnippets(std::string(WBIK_SOURCE_DIR) +
                                                "/tests/test_docs_collision_snippets.cpp");
  const auto document =
      wbik_test::documentSnippets(std::string(WBIK_SOURCE_DIR) + "/docs/collision.md");
  ASSERT_EQ(source.size(), 2u);
  for (const auto& [name, code] : source) {
    const auto it = document.find(name);
    ASSERT_NE(it, document.end()) << "docs/collision.md lacks snippet '" << name << "'";
    EXPECT_EQ(it->second, code) << "snippet '" << name << "' differs";
  }
  EXPECT_EQ(document.size(), source.size());
}

}  // namespace
