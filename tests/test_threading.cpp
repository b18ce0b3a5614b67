// One Model shared by several threads, each with its own Data, tasks, cost and solver, gives the
// same result as one thread alone; URDF files load concurrently. Run under ThreadSanitizer by
// the `tsan` preset (docs/reliability.md), where a data race fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <thread>
#include <vector>

#include "pouring_scenario.hpp"
#include "support/test_support.hpp"
#include "wbik/urdf.hpp"

namespace {

namespace pouring = wbik::pouring;
constexpr int kThreads = 4;

// The pouring run of case 4 for `steps` steps: the final q.
Eigen::VectorXd pour(const wbik::Model& model, int steps) {
  pouring::Settings settings;
  pouring::Scenario scenario(model, pouring::paperCases()[3], settings);
  for (int k = 0; k < steps; ++k)
    if (!scenario.step().ok()) return Eigen::VectorXd();
  return scenario.q();
}

TEST(Threading, SolversOnOneSharedModelMatchASingleThread) {
  const wbik::Model model = pouring::makeModel(wbik_test::modelPath("asimo21.urdf"));
  const int steps = 300;
  const Eigen::VectorXd expected = pour(model, steps);
  ASSERT_EQ(expected.size(), model.nv());
  std::vector<Eigen::VectorXd> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] { results[static_cast<std::size_t>(t)] = pour(model, steps); });
  for (std::thread& thread : threads)
    thread.join();
  for (const Eigen::VectorXd& q : results)
    EXPECT_EQ(q, expected);  // the same operations in the same order: bit for bit
}

TEST(Threading, UrdfFilesLoadConcurrently) {
  std::vector<std::string> files = {wbik_test::modelPath("asimo21.urdf")};
  if (wbik_test::haveSharedUrdfs())
    for (const char* name : {"talos_full_v2.urdf", "pr2.urdf", "icub.urdf"}) {
      const std::string path = wbik_test::sharedUrdfDir() + "/" + name;
      if (std::filesystem::exists(path)) files.push_back(path);
    }
  std::vector<int> expected;
  for (const std::string& f : files)
    expected.push_back(wbik::loadUrdfFile(f).nv());
  std::atomic<int> mismatches{0}, failures{0};
  std::vector<std::thread> threads;
  std::vector<std::vector<std::uint64_t>> ids(kThreads);
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 3; ++round)
        for (std::size_t i = 0; i < files.size(); ++i) {
          try {
            const wbik::Model m = wbik::loadUrdfFile(files[i]);
            if (m.nv() != expected[i]) ++mismatches;
            ids[static_cast<std::size_t>(t)].push_back(m.id());
          } catch (const std::exception&) {
            ++failures;
          }
          // Errors are parsed concurrently too.
          try {
            wbik::loadUrdfString("<robot name='r'><link name='a'/><joint/></robot>");
            ++failures;
          } catch (const wbik::ModelError&) {
          }
        }
    });
  for (std::thread& thread : threads)
    thread.join();
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_EQ(failures.load(), 0);
  std::vector<std::uint64_t> all;
  for (const auto& v : ids)
    all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end()) << "model ids are unique";
}

}  // namespace
