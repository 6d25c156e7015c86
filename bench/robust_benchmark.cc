// The robust path (robust.h) against gross outliers: PUMA 560, Gaussian
// noise on A and B (case 4, the paper's deviations), n stations, T seeded
// trials; in each, a fraction of the pairs replaced by gross outliers
// (AddGrossOutliers, the definition the tests use). Measures, asserts
// nothing. Per (fraction, noise model given or estimated):
//  - recall: the fraction of the outliers flagged as outliers; false alarms:
//    the fraction of the clean pairs flagged as outliers; the fraction of
//    trials whose flags are exactly right;
//  - accuracy: the error of each estimate is its Mahalanobis distance to the
//    truth, sqrt(e^T C^-1 e), e the 12-vector of ErrorVector and C the
//    Cramer-Rao bound of the clean pairs of that trial (so rotation and
//    translation weigh by what the data can tell). Compared, per trial, with
//    `ml` on the clean pairs only (the oracle: what a perfect outlier
//    detector gives) and with `ml` on the uncontaminated data of all n
//    stations (outlier-free ml); the fraction of trials within 1.2x of each,
//    and the ratio of RMS errors over the trials;
//  - `ml` without --robust on the contaminated data, for scale;
//  - the median solve time.
//
//   build/bench/axzb_robust_benchmark [--trials T] [--stations N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "axzb/calibration/robust.h"
#include "axzb/calibration/solve.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/outliers.h"
#include "axzb/simulation/simulator.h"

namespace {

using axzb::CalibrationResult;

using axzb::Median;

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

double Fraction(const std::vector<double>& ratios, double limit) {
  return static_cast<double>(std::count_if(ratios.begin(), ratios.end(),
                                           [&](double r) { return r <= limit; })) /
         static_cast<double>(ratios.size());
}

struct Row {
  std::vector<double> robust, oracle, clean, plain;  // Mahalanobis errors
  long outliers = 0, flagged = 0, clean_pairs = 0, false_alarms = 0;
  int exact = 0, failures = 0, trials = 0;
  std::vector<double> ms;
};

void Print(const char* label, const Row& row) {
  std::vector<double> vs_oracle, vs_clean;
  for (size_t k = 0; k < row.robust.size(); ++k) {
    vs_oracle.push_back(row.robust[k] / row.oracle[k]);
    vs_clean.push_back(row.robust[k] / row.clean[k]);
  }
  std::printf("%-22s %6.1f%% %6.2f%% %6.1f%% | %6.1f%% %6.3f | %6.1f%% %6.3f | %8.1f | %6.2f | %d\n",
              label, 100.0 * row.flagged / std::max(1L, row.outliers),
              100.0 * row.false_alarms / std::max(1L, row.clean_pairs),
              100.0 * row.exact / std::max(1, row.trials), 100.0 * Fraction(vs_oracle, 1.2),
              Rms(row.robust) / Rms(row.oracle), 100.0 * Fraction(vs_clean, 1.2),
              Rms(row.robust) / Rms(row.clean), Rms(row.plain) / Rms(row.clean), Median(row.ms),
              row.failures);
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 300, n = 20;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string flag = argv[k];
    if (flag == "--trials") trials = std::atoi(argv[k + 1]);
    else if (flag == "--stations") n = std::atoi(argv[k + 1]);
  }
  if (trials < 1 || n < 8) {
    std::fprintf(stderr, "usage: axzb_robust_benchmark [--trials T >= 1] [--stations N >= 8]\n");
    return 2;
  }
  std::printf("robust calibration, PUMA 560, Gaussian noise case 4, n = %d, %d trials per row\n",
              n, trials);
  std::printf("errors: Mahalanobis distance to the truth under the clean pairs' Cramer-Rao bound\n\n");
  std::printf("%-22s %7s %7s %7s | %-14s | %-14s | %8s | %6s | %s\n", "outliers, noise model",
              "recall", "f.alarm", "exact", "vs oracle ml", "vs clean ml", "plain ml", "ms", "fail");
  std::printf("%-22s %7s %7s %7s | %7s %6s | %7s %6s | %8s | %6s |\n", "", "", "", "", "<=1.2x",
              "RMS", "<=1.2x", "RMS", "RMS x", "median");
  for (double fraction : {0.1, 0.2, 0.3}) {
    for (bool with_model : {true, false}) {
      Row row;
      for (int t = 0; t < trials; ++t) {
        axzb::SimulationOptions so;
        so.num_stations = n;
        so.noise_case = axzb::NoiseCase::kOnBoth;
        so.distribution = axzb::NoiseDistribution::kGaussian;
        so.seed = static_cast<uint64_t>(t + 1);
        const axzb::Simulation sim = axzb::Simulate(so);
        axzb::OutlierOptions oo;
        oo.fraction = fraction;
        oo.seed = static_cast<uint64_t>(t + 1);
        const axzb::ContaminatedProblem c = axzb::AddGrossOutliers(sim.problem, oo);
        axzb::Problem contaminated = c.problem, clean = sim.problem, inliers_only;
        if (!with_model) {
          contaminated.noise.reset();
          clean.noise.reset();
        }
        inliers_only.noise = contaminated.noise;
        std::vector<axzb::PosePair> true_inliers;
        for (int i = 0; i < n; ++i) {
          if (c.is_outlier[i]) continue;
          inliers_only.pairs.push_back(c.problem.pairs[i]);
          axzb::PosePair exact;
          exact.B = sim.problem.pairs[i].B;  // only the ratio of errors matters: the
          exact.A = sim.Z_true * exact.B * sim.X_true.Inverse();  // bound at the truth
          true_inliers.push_back(exact);
        }
        const auto bound = axzb::CramerRaoBound(true_inliers, sim.X_true, sim.Z_true,
                                                *sim.problem.noise);
        if (!bound.ok()) {
          ++row.failures;
          continue;
        }
        const auto info = bound.value.covariance.ldlt();
        const auto distance = [&](const CalibrationResult& r) {
          const Eigen::Matrix<double, 12, 1> e = axzb::ErrorVector(r.X, r.Z, sim.X_true, sim.Z_true);
          return std::sqrt(e.dot(info.solve(e)));
        };
        const auto start = std::chrono::steady_clock::now();
        const CalibrationResult robust = axzb::SolveRobust(axzb::Method::kMl, contaminated);
        const auto stop = std::chrono::steady_clock::now();
        const CalibrationResult oracle = axzb::Solve(axzb::Method::kMl, inliers_only);
        const CalibrationResult outlier_free = axzb::Solve(axzb::Method::kMl, clean);
        const CalibrationResult plain = axzb::Solve(axzb::Method::kMl, contaminated);
        ++row.trials;
        if (!robust.ok() || !oracle.ok() || !outlier_free.ok() || !plain.ok()) {
          ++row.failures;
          continue;
        }
        row.ms.push_back(1e3 * std::chrono::duration<double>(stop - start).count());
        row.robust.push_back(distance(robust));
        row.oracle.push_back(distance(oracle));
        row.clean.push_back(distance(outlier_free));
        row.plain.push_back(distance(plain));
        bool exact = true;
        for (int i = 0; i < n; ++i) {
          const bool flagged = !(*robust.inliers)[i];
          if (c.is_outlier[i]) {
            ++row.outliers;
            row.flagged += flagged;
          } else {
            ++row.clean_pairs;
            row.false_alarms += flagged;
          }
          exact &= flagged == c.is_outlier[i];
        }
        row.exact += exact;
      }
      char label[64];
      std::snprintf(label, sizeof label, "%2.0f%%, %s", 100.0 * fraction,
                    with_model ? "given" : "estimated");
      Print(label, row);
    }
  }
  std::printf("\nrecall: outliers flagged; f.alarm: clean pairs flagged; exact: trials with every "
              "flag right.\nvs oracle ml: robust error / error of ml on the clean pairs only; vs "
              "clean ml: / ml on all n uncontaminated pairs\n(the floor there is sqrt(n / n_clean) "
              "in RMS: fewer pairs). plain ml: ml on the contaminated data, RMS error / clean ml's.\n");
  return 0;
}
