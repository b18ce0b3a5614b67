#pragma once
// What the benchmark cases share: the models, pools of random configurations (every iteration
// takes the next one, so no case times a single cache-warm point), and the start-up checks that
// make sure the compared implementations compute the same thing before they are timed.

#include <Eigen/Core>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "wbik/model.hpp"
#include "wbik/random_configuration.hpp"
#include "wbik/urdf.hpp"

namespace wbik_bench {

inline std::string modelPath(const std::string& file) {
  return std::string(WBIK_MODELS_DIR) + "/" + file;
}
inline std::string sharedUrdfPath(const std::string& file) {
  return std::string(WBIK_SHARED_URDF_DIR) + "/" + file;
}

inline const wbik::Model& asimo() {
  static const wbik::Model model = wbik::loadUrdfFile(modelPath("asimo21.urdf"));
  return model;
}

using wbik::randomConfiguration;

/// Ends the program with `message`: set-up failures of a benchmark leave nothing worth timing.
[[noreturn]] inline void fail(const std::string& message) {
  std::fprintf(stderr, "wbik_bench: %s\n", message.c_str());
  std::exit(EXIT_FAILURE);
}

/// A fixed-seed pool of configurations handed out round-robin. Its size is a power of two, so
/// the next index costs a mask; 1024 configurations of a 40-DoF robot (330 kB) outgrow L1 and
/// L2 caches of many machines, which keeps the figures honest about memory traffic.
template <class Configuration>
class Pool {
 public:
  static constexpr std::size_t kSize = 1024;

  explicit Pool(std::vector<Configuration> items) : items_(std::move(items)) {
    if (items_.size() != kSize) fail("a configuration pool needs exactly 1024 entries");
  }
  const Configuration& next() {
    const Configuration& item = items_[index_];
    index_ = (index_ + 1) & (kSize - 1);
    return item;
  }
  const Configuration& operator[](std::size_t i) const { return items_[i]; }
  std::size_t size() const { return items_.size(); }

 private:
  std::vector<Configuration> items_;
  std::size_t index_ = 0;
};

/// 1024 configurations of `model` from the seed `seed`, drawn until `accept(q)` holds (for cases
/// that have to stay out of some region, e.g. the poles of an attitude task).
template <class Accept>
Pool<Eigen::VectorXd> configurationPool(const wbik::Model& model, unsigned seed, double margin,
                                        Accept&& accept) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> items;
  items.reserve(Pool<Eigen::VectorXd>::kSize);
  for (int drawn = 0; items.size() < Pool<Eigen::VectorXd>::kSize; ++drawn) {
    if (drawn > 100 * static_cast<int>(Pool<Eigen::VectorXd>::kSize))
      fail("too few random configurations are acceptable");
    Eigen::VectorXd q = randomConfiguration(model, rng, margin);
    if (accept(q)) items.push_back(std::move(q));
  }
  return Pool<Eigen::VectorXd>(std::move(items));
}

inline Pool<Eigen::VectorXd> configurationPool(const wbik::Model& model, unsigned seed) {
  return configurationPool(model, seed, 0.0, [](const Eigen::VectorXd&) { return true; });
}

/// Prints the outcome of a start-up check and ends the program when it failed: a figure of two
/// implementations that do not agree compares nothing.
inline void reportCheck(const char* what, double max_difference, double tolerance) {
  const bool ok = max_difference <= tolerance;
  std::fprintf(stderr, "wbik_bench: check %-58s max |difference| %.1e (tolerance %.0e): %s\n", what,
               max_difference, tolerance, ok ? "ok" : "FAILED");
  if (!ok) std::exit(EXIT_FAILURE);
}

// Registration of the cases, one function per source file; each runs its checks first.
void registerKinematicsBenchmarks();
void registerPouringBenchmarks();
void registerSaturatedBenchmarks();
void registerConstrainedBenchmarks();
void registerScalingBenchmarks();
void registerStep12DBenchmarks();
void registerCollisionBenchmarks();
void registerIntervalBenchmarks();

}  // namespace wbik_bench
