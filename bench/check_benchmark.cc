// The drift check (planning/drift.h) in simulation. Measures, asserts
// nothing.
//
// Per trial: a calibration by `ml` from 20 PUMA 560 stations with the
// paper's noise on A and B (uniform, case 4), then 10 new stations (fresh
// joint samples, fresh noise) after X or Z changed by a rotation of 0.5 or
// 1 deg about a random axis, or a translation of 1 or 2 mm in a random
// direction, or nothing. Reports, over T seeded trials, the fraction
// flagged (exit status 3 of `axzb check`) by the test of the change of X and
// Z (the verdict), and for comparison by the joint chi-square of every
// residual (6 x 10 degrees of freedom) at the same level: the test designed
// for "X or Z changed" against the sum of every residual. Writes
// DIR/check_rates.csv.
//
//   build/bench/axzb_check_benchmark [--trials T] [--stations M] [--out DIR]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "axzb/candidates/candidates.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/planning/drift.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace {

using namespace axzb;
using Vector12d = Eigen::Matrix<double, 12, 1>;

struct Case {
  std::string name;
  int block;  // 0 w_X, 3 v_X, 6 w_Z, 9 v_Z; -1 none
  double size;  // radians or mm
};

}  // namespace

int main(int argc, char** argv) {
  int trials = 500, stations = 10;
  std::string out_dir = ".";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--stations") && i + 1 < argc) {
      stations = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out_dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--trials T] [--stations M] [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  const std::vector<Case> cases = {
      {"unchanged", -1, 0.0},
      {"X rotation 0.5 deg", 0, 0.5 * kRadPerDeg}, {"X rotation 1 deg", 0, 1.0 * kRadPerDeg},
      {"X translation 1 mm", 3, 1.0},             {"X translation 2 mm", 3, 2.0},
      {"Z rotation 0.5 deg", 6, 0.5 * kRadPerDeg}, {"Z rotation 1 deg", 6, 1.0 * kRadPerDeg},
      {"Z translation 1 mm", 9, 1.0},             {"Z translation 2 mm", 9, 2.0},
  };
  std::vector<int> flagged(cases.size(), 0), joint_flagged(cases.size(), 0), right_block(cases.size(), 0);
  std::vector<double> estimate_error(cases.size(), 0.0);
  int done = 0;
  for (int t = 0; t < trials; ++t) {
    SimulationOptions o;
    o.seed = DeriveSeed(4242, 3 * t);
    o.num_stations = 20;
    const Simulation calibration_data = Simulate(o);
    const Solution<MlSummary> ml = SolveMl(calibration_data.problem);
    if (!ml.ok()) continue;
    ++done;
    CalibrationEstimate estimate;
    estimate.X = ml.X;
    estimate.Z = ml.Z;
    estimate.noise = *calibration_data.problem.noise;
    estimate.covariance = ml.uncertainty->covariance;
    const std::vector<Rigid3> flanges =
        SampleJointSpace(o.robot, stations, DeriveSeed(4242, 3 * t + 1)).base_from_flange;
    Rng rng(DeriveSeed(4242, 3 * t + 2));
    for (size_t c = 0; c < cases.size(); ++c) {
      Eigen::Vector3d dir(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      dir.normalize();
      Vector12d change = Vector12d::Zero();
      if (cases[c].block >= 0) change.segment<3>(cases[c].block) = cases[c].size * dir;
      SimulationOptions later = o;
      later.seed = DeriveSeed(9000 + c, t);
      later.X = Rigid3(o.X.rotation * ExpSO3(change.segment<3>(0)), o.X.translation + change.segment<3>(3));
      later.Z = Rigid3(o.Z.rotation * ExpSO3(change.segment<3>(6)), o.Z.translation + change.segment<3>(9));
      const Simulation check_data = SimulateStations(flanges, later);
      const StatusOr<DriftReport> r = CheckDrift(estimate, check_data.problem.pairs);
      if (!r.ok()) continue;
      if (!r.value.consistent) ++flagged[c];
      if (r.value.joint_p_value < DriftOptions().alpha) ++joint_flagged[c];
      if (cases[c].block >= 0) {
        const bool x = cases[c].block < 6;
        if ((x ? r.value.X.changed : r.value.Z.changed)) ++right_block[c];
        const ChangeTest& test = x ? r.value.X : r.value.Z;
        const double size = cases[c].block % 6 == 0 ? test.rotation_deg * kRadPerDeg : test.translation;
        estimate_error[c] += std::abs(size - cases[c].size) / cases[c].size;
      }
    }
  }
  const std::string path = out_dir + "/check_rates.csv";
  FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv, "case,trials,flagged_rate,right_part_rate,joint_test_rate,mean_relative_size_error\n");
  std::printf("drift check: calibration from 20 PUMA 560 stations (paper noise, case 4), %d check "
              "stations, %d trials, alpha = %.2f\n\n",
              stations, done, DriftOptions().alpha);
  std::printf("%-22s | %10s | %14s | %14s | %s\n", "change", "flagged", "right X/Z part",
              "joint chi2", "size error");
  for (size_t c = 0; c < cases.size(); ++c) {
    const double n = done;
    std::printf("%-22s | %9.1f%% | %13.1f%% | %13.1f%% | %s\n", cases[c].name.c_str(),
                100.0 * flagged[c] / n, cases[c].block >= 0 ? 100.0 * right_block[c] / n : 0.0,
                100.0 * joint_flagged[c] / n,
                cases[c].block >= 0 ? (std::to_string(100.0 * estimate_error[c] / n) + "%").c_str() : "-");
    std::fprintf(csv, "%s,%d,%.4f,%.4f,%.4f,%.4f\n", cases[c].name.c_str(), done, flagged[c] / n,
                 cases[c].block >= 0 ? right_block[c] / n : 0.0, joint_flagged[c] / n,
                 cases[c].block >= 0 ? estimate_error[c] / n : 0.0);
  }
  std::fclose(csv);
  std::printf("\nwrote %s\n", path.c_str());
  return 0;
}
