// wbik_bench: runs the start-up checks of every case (wbik against KDL, wbik against the
// hand-written reference), then Google Benchmark with the usual command line.

#include <benchmark/benchmark.h>

#include "bench_support.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  wbik_bench::registerKinematicsBenchmarks();
  wbik_bench::registerPouringBenchmarks();
  wbik_bench::registerSaturatedBenchmarks();
  wbik_bench::registerScalingBenchmarks();
  wbik_bench::registerStep12DBenchmarks();
  wbik_bench::registerCollisionBenchmarks();
  wbik_bench::registerConstrainedBenchmarks();
  wbik_bench::registerIntervalBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
