// The certificate of global optimality (certify/certificate.h): its time and
// how often each path certifies. Measures, asserts nothing.
//
//  1. Fast path time for n = 10, 100, 1000 stations: the paper's PUMA 560
//     simulation (case 4, Gaussian, the paper's deviations), the candidate
//     `ml`'s answer; the median wall time of Certify (ml's solve not
//     included) over repeated calls, and how many certified by the fast path.
//  2. Hard instances (T seeded trials): 3-12 stations, Gaussian rotation
//     noise uniform in 1-40 degrees per axis, on A (on A and B in every
//     fourth), 1 mm translation noise, every third in metres. Per instance:
//     Certify from `ml`'s answer; the fraction certified by the fast path
//     alone and by both paths, and the times of each.
//  3. The slow path's time: the same instances certified from a far
//     candidate (ml's rotations turned by 170 degrees) with the relaxation
//     (the fast path fails there when the candidate's local minimum is not
//     global, and the relaxation then runs).
//  4. `ml` started from the certified chordal minimizer (RefineMl) against
//     `ml` as it is (started from `kronecker`): the final ML cost of each
//     against the best of both and of 8 more starts (random rotations), the
//     fraction of instances where each ends above that best (a failure:
//     a local minimum of the likelihood), where the better of the two
//     does, and where the certified start is lower, equal or higher than
//     today's.
//
//   build/bench/axzb_certify_benchmark [--trials T]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "axzb/calibration/calibrate.h"
#include "axzb/certify/certificate.h"
#include "axzb/core/so3.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace {

using namespace axzb;

double Seconds(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Problem HardInstance(uint64_t seed) { return SimulateHardInstance(seed, 50000); }

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(*rng), normal(*rng), normal(*rng), normal(*rng)).normalized().toRotationMatrix();
}

double Percent(int k, int n) { return n > 0 ? 100.0 * k / n : 0.0; }

void FastPathTimes() {
  std::printf("1. fast path, PUMA 560 case 4 (paper's deviations, Gaussian), candidate = ml's answer\n");
  std::printf("   %6s %10s %12s %12s %10s\n", "n", "calls", "median ms", "fast cert.", "refine it.");
  for (int n : {10, 100, 1000}) {
    const int instances = n == 1000 ? 5 : 20;
    const int repeats = n == 1000 ? 10 : 50;
    std::vector<double> times;
    int fast = 0, iterations = 0;
    for (int k = 0; k < instances; ++k) {
      SimulationOptions o;
      o.num_stations = n;
      o.distribution = NoiseDistribution::kGaussian;
      o.seed = 7000 + k;
      const Problem problem = Simulate(o).problem;
      const CalibrationReport ml = Calibrate(problem);
      for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const StatusOr<Certificate> c = Certify(problem, ml.result.X, ml.result.Z);
        times.push_back(Seconds(start));
        if (r == 0) {
          fast += c.value.details.fast_certified;
          iterations += c.value.details.refine_iterations;
        }
      }
    }
    std::printf("   %6d %10zu %12.3f %9d/%-2d %10.1f\n", n, times.size(), 1e3 * Median(times), fast, instances,
                static_cast<double>(iterations) / instances);
  }
}

struct MlComparison {
  int instances = 0, today_fails = 0, certified_fails = 0, both_fail = 0, lower = 0, equal = 0, higher = 0;
};

void HardInstances(int trials) {
  std::printf("\n2. hard instances (%d): 3-12 stations, rotation noise 1-40 deg, mm and m, noise on B in 1/4\n", trials);
  int fast = 0, both = 0, errors = 0;
  std::vector<double> fast_times, slow_times, far_times;
  int far_fast = 0, far_both = 0, far_relaxation = 0;
  MlComparison cmp;
  for (int t = 0; t < trials; ++t) {
    const Problem problem = HardInstance(t);
    const CalibrationReport ml = Calibrate(problem);
    if (!ml.result.ok()) {
      ++errors;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    const StatusOr<Certificate> c = Certify(problem, ml.result.X, ml.result.Z);
    const double seconds = Seconds(start);
    if (!c.ok()) {
      ++errors;
      continue;
    }
    fast += c.value.details.fast_certified;
    both += c.value.certified;
    (c.value.details.relaxation_solved ? slow_times : fast_times).push_back(seconds);

    // 3. From a far candidate.
    const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.3 * (t % 5), -0.5).normalized();
    const Rigid3 X0(ml.result.X.rotation * ExpSO3(170.0 * kRadPerDeg * axis), ml.result.X.translation);
    const Rigid3 Z0(ml.result.Z.rotation * ExpSO3(-170.0 * kRadPerDeg * axis), ml.result.Z.translation);
    const auto far_start = std::chrono::steady_clock::now();
    const StatusOr<Certificate> far = Certify(problem, X0, Z0);
    const double far_seconds = Seconds(far_start);
    far_fast += far.value.details.fast_certified;
    far_both += far.value.certified;
    if (far.value.details.relaxation_solved) {
      ++far_relaxation;
      far_times.push_back(far_seconds);
    }

    // 4. ml from the certified chordal minimizer against ml as it is.
    if (!c.value.certified) continue;
    const Solution<MlSummary> from_certified = RefineMl(problem, c.value.X, c.value.Z);
    if (!from_certified.ok()) continue;
    const double today = std::get<MlSummary>(ml.result.summary).final_cost;
    const double certified = from_certified.summary.final_cost;
    double best = std::min(today, certified);
    std::mt19937 rng(static_cast<unsigned>(t));
    for (int s = 0; s < 8; ++s) {
      const Solution<MlSummary> other =
          RefineMl(problem, Rigid3(RandomRotation(&rng), ml.result.X.translation),
                   Rigid3(RandomRotation(&rng), ml.result.Z.translation));
      if (other.ok()) best = std::min(best, other.summary.final_cost);
    }
    const double tol = 1e-6 * std::max(1.0, best);
    ++cmp.instances;
    cmp.today_fails += today > best + tol;
    cmp.certified_fails += certified > best + tol;
    cmp.both_fail += std::min(today, certified) > best + tol;
    const double diff_tol = 1e-6 * std::max(1.0, std::min(today, certified));
    if (certified < today - diff_tol) {
      ++cmp.lower;
    } else if (certified > today + diff_tol) {
      ++cmp.higher;
    } else {
      ++cmp.equal;
    }
  }
  const int n = trials - errors;
  std::printf("   candidate = ml's answer: certified by the fast path alone %d/%d (%.1f%%), by both paths %d/%d (%.1f%%)"
              "; %d errors\n",
              fast, n, Percent(fast, n), both, n, Percent(both, n), errors);
  std::printf("   median time: fast path only %.3f ms (%zu), with the relaxation %.3f ms (%zu)\n",
              fast_times.empty() ? 0.0 : 1e3 * Median(fast_times), fast_times.size(),
              slow_times.empty() ? 0.0 : 1e3 * Median(slow_times), slow_times.size());
  std::printf("\n3. slow path: candidate = ml's rotations turned by 170 deg\n");
  std::printf("   fast path certified %d/%d, both %d/%d (%.1f%%); relaxation ran %d times, median %.3f ms, max %.3f ms\n",
              far_fast, n, far_both, n, Percent(far_both, n), far_relaxation,
              far_times.empty() ? 0.0 : 1e3 * Median(far_times),
              far_times.empty() ? 0.0 : 1e3 * *std::max_element(far_times.begin(), far_times.end()));
  std::printf("\n4. ml from the certified chordal minimizer vs ml as it is (from kronecker), %d certified instances\n",
              cmp.instances);
  std::printf("   ends above the best of 10 starts: today %d (%.1f%%), from the certified start %d (%.1f%%)\n",
              cmp.today_fails, Percent(cmp.today_fails, cmp.instances), cmp.certified_fails,
              Percent(cmp.certified_fails, cmp.instances));
  std::printf("   the better of the two starts ends above it: %d (%.1f%%)\n", cmp.both_fail,
              Percent(cmp.both_fail, cmp.instances));
  std::printf("   final ML cost from the certified start: lower %d, equal %d, higher %d\n", cmp.lower, cmp.equal,
              cmp.higher);
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) == "--trials") trials = std::atoi(argv[i + 1]);
  }
  FastPathTimes();
  HardInstances(trials);
  return 0;
}
