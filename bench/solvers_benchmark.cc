// Solve time of every method against OpenCV's calibrateRobotWorldHandEye,
// on the same simulated data (the paper's PUMA 560, noise case 4), in the
// same run. After the Google Benchmark table, prints each method's time per
// n and its speed ratio to OpenCV's Li and Shah (ratio > 1: we are faster).
//
//   build/bench/axzb_benchmarks                      # everything
//   build/bench/axzb_benchmarks --benchmark_filter=kronecker
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "axzb/calibration/solve.h"
#include "axzb/simulation/simulator.h"
#ifdef AXZB_WITH_OPENCV
#include "reference/opencv_reference.h"
#endif

namespace {

using axzb::Problem;

const Problem& Data(int n) {
  static std::map<int, Problem> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    axzb::SimulationOptions o;
    o.num_stations = n;
    o.noise_case = axzb::NoiseCase::kOnBoth;
    o.seed = 1000 + n;
    it = cache.emplace(n, axzb::Simulate(o).problem).first;
  }
  return it->second;
}

// Station counts per method: the closed forms up to 10000 (to show linear
// growth), iterative searches up to 1000; n = 50 for the ml target (issue:
// under 1 ms at n = 50).
std::vector<int> Sizes(bool closed_form) {
  if (closed_form) return {10, 50, 100, 1000, 10000};
  return {10, 50, 100, 1000};
}

// Records the real time per iteration of every run, by name.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      seconds_[run.benchmark_name()] =
          run.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(run.time_unit);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  const std::map<std::string, double>& seconds() const { return seconds_; }

 private:
  std::map<std::string, double> seconds_;
};

std::string Name(const std::string& method, int n) { return method + "/n:" + std::to_string(n); }

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> ours;
  for (const axzb::MethodInfo& info : axzb::AllMethods()) {
    ours.push_back(info.name);
    for (int n : Sizes(info.exact_on_noise_free_data)) {
      benchmark::RegisterBenchmark(Name(info.name, n).c_str(), [method = info.method, n](benchmark::State& state) {
        const Problem& problem = Data(n);
        for (auto _ : state) {
          axzb::CalibrationResult r = axzb::Solve(method, problem);
          benchmark::DoNotOptimize(r);
          if (!r.ok()) state.SkipWithError(r.message.c_str());
        }
      })->Unit(benchmark::kMicrosecond);
    }
  }
#ifdef AXZB_WITH_OPENCV
  const std::pair<const char*, axzb::reference::OpenCvMethod> peers[] = {
      {"opencv-li", axzb::reference::OpenCvMethod::kLi},
      {"opencv-shah", axzb::reference::OpenCvMethod::kShah}};
  for (const auto& [name, method] : peers) {
    for (int n : Sizes(true)) {
      benchmark::RegisterBenchmark(Name(name, n).c_str(), [method = method, n](benchmark::State& state) {
        const axzb::reference::OpenCvProblem problem(Data(n).pairs);  // converted once, not timed
        for (auto _ : state) {
          auto r = problem.Solve(method);
          benchmark::DoNotOptimize(r);
        }
      })->Unit(benchmark::kMicrosecond);
    }
  }
#endif
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  const auto& s = reporter.seconds();
  auto get = [&](const std::string& name) {
    const auto it = s.find(name);
    return it == s.end() ? -1.0 : it->second;
  };
  std::printf("\nSolve time (us) and speed ratio to OpenCV on the same data (> 1: faster than OpenCV)\n");
  std::printf("%-16s %6s %12s %12s %12s\n", "method", "n", "time_us", "vs_li", "vs_shah");
  for (const std::string& method : ours) {
    for (int n : Sizes(true)) {
      const double t = get(Name(method, n));
      if (t <= 0) continue;
      const double li = get(Name("opencv-li", n)), shah = get(Name("opencv-shah", n));
      std::printf("%-16s %6d %12.1f %12s %12s\n", method.c_str(), n, 1e6 * t,
                  li > 0 ? (std::to_string(li / t).substr(0, 6) + "x").c_str() : "-",
                  shah > 0 ? (std::to_string(shah / t).substr(0, 6) + "x").c_str() : "-");
    }
  }
  for (const char* peer : {"opencv-li", "opencv-shah"}) {
    for (int n : Sizes(true)) {
      const double t = get(Name(peer, n));
      if (t > 0) std::printf("%-16s %6d %12.1f\n", peer, n, 1e6 * t);
    }
  }
  benchmark::Shutdown();
  return 0;
}
