// The umbrella header compiles on its own and gives the whole API.
#include "wbik/wbik.hpp"

#include <gtest/gtest.h>

TEST(UmbrellaHeader, DeclaresTheWholeApi) {
  const wbik::Model model = wbik::loadUrdfFile(std::string(WBIK_MODELS_DIR) + "/asimo21.urdf");
  wbik::TaskSet tasks;
  auto& relative = tasks.add<wbik::RelativePositionTask>(model, "bottle_tip", "glass_orifice");
  tasks.attachInterval<wbik::BoxInterval>(relative, Eigen::Vector3d::Constant(0.01), 0.1, 1e-3);
  const wbik::JointLimitCost cost(model);
  wbik::Solver solver(model, tasks, &cost);
  wbik::Data data(model);
  Eigen::VectorXd q = model.zeroPoints();
  EXPECT_TRUE(solver.step(data, q, 1e-3).ok());
  wbik::TrajectoryRecorder recorder(model);
  recorder.reserve(1);
  EXPECT_TRUE(recorder.record(0.0, q, data));
}
