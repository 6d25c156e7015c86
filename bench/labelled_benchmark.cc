// The joint calibration of several cameras and targets (calibration/
// labelled.h) on simulated cells (simulation/cell.h: a backbone of pairs,
// weak pairs seen only at narrow stations of a few degrees). Measures,
// asserts nothing. Over T seeded cells:
//  - accuracy: the RMS error of every X and Z (rotation in degrees,
//    translation in metres) of the joint ml under the strict model
//    (rigid_cell: these cells are rigid), against the same unknown
//    estimated from one camera-target pair alone (`Calibrate` with ml on
//    that pair's measurements; of the unknown's pairs, the one with the most
//    measurements), over the unknowns that appear in two or more pairs;
//    pairs that are undetermined alone are counted as failures of the
//    per-pair solve;
//  - consistency: the mean NEES per degree of freedom of the joint result
//    under its own covariance;
//  - speed: the median solve time of the joint problem for a large cell
//    (8 cameras, 16 targets, about 2000 measurements), strict and pooled;
//  - partial pooling on non-rigid cells (each camera-target pair's own X_p,
//    Z_p deviating from the shared ones by `nonrigid` per axis): every
//    fourth measurement of each pair held out, the rest calibrated three
//    ways: pooled (the default), strict (rigid_cell) and each pair alone
//    (`Calibrate` on its measurements). Per pair, the RMS error of
//    predicting its held-out A_m from B_m (Z_p B_m X_p^-1, per axis in units
//    of the noise of A), against the measured A_m (what real data allow) and
//    against the noise-free A^_m (the estimation error alone); the ratios to
//    the pair alone, their median over the pairs of all cells and over the
//    third of each cell's pairs that are weakest alone (largest error
//    alone); pairs that are undetermined alone are counted and left out.
//    The estimated spreads against the simulated ones.
//
//   build/bench/axzb_labelled_benchmark [--trials T] [--pooling-trials P]
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/labelled.h"
#include "axzb/core/so3.h"
#include "axzb/model/residual.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/cell.h"

namespace {

using axzb::CalibrateLabelled;
using axzb::CellOptions;
using axzb::CellSimulation;
using axzb::Rigid3;

double RotationErrorDeg(const Rigid3& a, const Rigid3& b) {
  return axzb::kDegPerRad * axzb::LogSO3(a.rotation.transpose() * b.rotation).norm();
}

double TranslationError(const Rigid3& a, const Rigid3& b) { return (a.translation - b.translation).norm(); }

struct Errors {
  double rotation2 = 0.0, translation2 = 0.0;
  int count = 0;
  void Add(const Rigid3& estimate, const Rigid3& truth) {
    rotation2 += std::pow(RotationErrorDeg(estimate, truth), 2);
    translation2 += std::pow(TranslationError(estimate, truth), 2);
    ++count;
  }
  double RmsRotation() const { return count ? std::sqrt(rotation2 / count) : NAN; }
  double RmsTranslation() const { return count ? std::sqrt(translation2 / count) : NAN; }
};

// The unknown (x side when is_x) of label index k: its pair with the most
// measurements, solved alone.
bool SolveAlone(const CellSimulation& sim, bool is_x, int k, Rigid3* estimate) {
  const axzb::LabelledProblem& p = sim.problem;
  std::vector<int> counts(is_x ? p.z_labels.size() : p.x_labels.size(), 0);
  for (const axzb::LabelledPair& m : p.pairs) {
    if ((is_x ? m.x : m.z) == k) ++counts[is_x ? m.z : m.x];
  }
  const int other = static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  if (counts[other] < 3) return false;
  const axzb::Problem alone = is_x ? axzb::PairProblem(p, k, other) : axzb::PairProblem(p, other, k);
  const axzb::CalibrationReport r = axzb::Calibrate(alone);
  if (!r.result.ok()) return false;
  *estimate = is_x ? r.result.X : r.result.Z;
  return true;
}

int PairsOf(const CellSimulation& sim, bool is_x, int k) {
  std::vector<bool> seen(is_x ? sim.problem.z_labels.size() : sim.problem.x_labels.size(), false);
  for (const axzb::LabelledPair& m : sim.problem.pairs) {
    if ((is_x ? m.x : m.z) == k) seen[is_x ? m.z : m.x] = true;
  }
  return static_cast<int>(std::count(seen.begin(), seen.end(), true));
}

// ------------------------------------------------------------- pooling ---

// The RMS prediction error of pair (x, z) with (X, Z) over the held-out
// measurements `held` of `pairs`, per axis in units of `sigma`.
double PredictionError(const std::vector<axzb::LabelledPair>& pairs, const std::vector<size_t>& held, int x, int z,
                       const Rigid3& X, const Rigid3& Z, const axzb::NoiseLevel& sigma) {
  double sum = 0.0;
  int count = 0;
  for (size_t m : held) {
    if (pairs[m].x != x || pairs[m].z != z) continue;
    const axzb::Vector6d e = axzb::PairError({pairs[m].A, pairs[m].B}, X, Z);
    sum += e.head<3>().squaredNorm() / (sigma.rotation_rad * sigma.rotation_rad) +
           e.tail<3>().squaredNorm() / (sigma.translation * sigma.translation);
    ++count;
  }
  return std::sqrt(sum / (6.0 * count));
}

// Ratios to the pair alone, over all cells: every pair's and the weakest
// third's.
struct Ratios {
  std::vector<double> all, weakest;
  // Adds one cell's pairs: `method` and `alone` errors per pair (alone
  // finite).
  void Add(const std::vector<double>& method, const std::vector<double>& alone) {
    std::vector<size_t> order(alone.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return alone[a] > alone[b]; });
    for (size_t i = 0; i < order.size(); ++i) {
      const double r = method[order[i]] / alone[order[i]];
      all.push_back(r);
      if (3 * i < order.size()) weakest.push_back(r);
    }
  }
};

struct PoolingRow {
  Ratios strict_measured, pooled_measured, strict_exact, pooled_exact;
  std::vector<double> spread_deg, spread_translation, seconds;
  int pairs = 0, alone_failed = 0, failed = 0;
};

PoolingRow RunPooling(const CellOptions& base, int trials) {
  PoolingRow row;
  for (int t = 1; t <= trials; ++t) {
    CellOptions o = base;
    o.seed = static_cast<uint64_t>(t);
    const CellSimulation sim = axzb::SimulateCell(o);
    axzb::LabelledProblem train = sim.problem;
    train.pairs.clear();
    std::vector<size_t> held;
    std::map<std::pair<int, int>, int> seen;
    for (size_t m = 0; m < sim.problem.pairs.size(); ++m) {
      const axzb::LabelledPair& pair = sim.problem.pairs[m];
      if (seen[{pair.x, pair.z}]++ % 4 == 3) {
        held.push_back(m);
      } else {
        train.pairs.push_back(pair);
      }
    }
    const axzb::LabelledCalibrationReport pooled = CalibrateLabelled(train);
    axzb::CalibrateOptions rigid;
    rigid.rigid_cell = true;
    const axzb::LabelledCalibrationReport strict = CalibrateLabelled(train, rigid);
    if (!pooled.ok() || !strict.ok()) {
      ++row.failed;
      continue;
    }
    row.spread_deg.push_back(pooled.pooling_rotation_deg);
    row.spread_translation.push_back(pooled.pooling_translation);
    row.seconds.push_back(pooled.solve_seconds);
    std::vector<double> errors[2][3];  // [measured, exact][pooled, strict, alone]
    for (const axzb::PairUnknowns& own : pooled.pair_unknowns) {
      ++row.pairs;
      const axzb::CalibrationReport alone = axzb::Calibrate(axzb::PairProblem(train, own.x, own.z));
      if (!alone.result.ok()) {
        ++row.alone_failed;
        continue;
      }
      const Rigid3 X[3] = {own.X, strict.X[own.x], alone.result.X};
      const Rigid3 Z[3] = {own.Z, strict.Z[own.z], alone.result.Z};
      for (int k = 0; k < 3; ++k) {
        errors[0][k].push_back(PredictionError(sim.problem.pairs, held, own.x, own.z, X[k], Z[k], o.noise.A));
        errors[1][k].push_back(PredictionError(sim.noise_free, held, own.x, own.z, X[k], Z[k], o.noise.A));
      }
    }
    row.pooled_measured.Add(errors[0][0], errors[0][2]);
    row.strict_measured.Add(errors[0][1], errors[0][2]);
    row.pooled_exact.Add(errors[1][0], errors[1][2]);
    row.strict_exact.Add(errors[1][1], errors[1][2]);
  }
  return row;
}

void PrintPooling(int trials) {
  std::printf("\npartial pooling: held-out prediction, ratio to each pair alone (median over pairs / over the "
              "weakest third alone), %d cells of 8 cameras x 16 targets each\n",
              trials);
  std::printf("nonrigid (deg, mm)  spread est. (deg, mm)   vs measured A: strict  pooled  | weakest: strict  pooled"
              "   vs noise-free A: strict  pooled | weakest: strict  pooled   pairs  alone failed  pooled s\n");
  for (const auto& [deg, mm] : std::vector<std::pair<double, double>>{{0.0, 0.0}, {0.03, 0.3}, {0.1, 1.0}, {0.3, 3.0}}) {
    CellOptions o;
    o.num_cameras = 8;
    o.num_targets = 16;
    o.num_stations = 40;
    o.nonrigid = axzb::NoiseLevel{deg * axzb::kRadPerDeg, mm * 1e-3};
    const PoolingRow r = RunPooling(o, trials);
    const auto med = [](const std::vector<double>& v) { return v.empty() ? NAN : axzb::Median(v); };
    std::printf("%5.2f, %4.1f          %6.3f, %6.3f          %6.3f  %6.3f  |          %6.3f  %6.3f"
                "                     %6.3f  %6.3f |          %6.3f  %6.3f  %6d  %12d  %8.3f\n",
                deg, mm, med(r.spread_deg), 1e3 * med(r.spread_translation), med(r.strict_measured.all),
                med(r.pooled_measured.all), med(r.strict_measured.weakest), med(r.pooled_measured.weakest),
                med(r.strict_exact.all), med(r.pooled_exact.all), med(r.strict_exact.weakest),
                med(r.pooled_exact.weakest), r.pairs, r.alone_failed, med(r.seconds));
    if (r.failed > 0) std::printf("  (%d cells failed to calibrate)\n", r.failed);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 20;
  int pooling_trials = 10;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--trials") trials = std::atoi(argv[i + 1]);
    if (std::string(argv[i]) == "--pooling-trials") pooling_trials = std::atoi(argv[i + 1]);
  }
  if (trials < 1 || pooling_trials < 1) {
    std::fprintf(stderr, "axzb_labelled_benchmark: --trials and --pooling-trials must be at least 1\n");
    return 2;
  }
  std::printf("cell (cameras x targets)  unknowns  joint rot deg  alone rot deg  joint trans m  alone trans m  "
              "alone failed  NEES/dof\n");
  for (const auto& [cameras, targets] : std::vector<std::pair<int, int>>{{3, 2}, {4, 4}, {8, 16}}) {
    Errors joint, alone;
    int shared = 0, failed = 0, nees_count = 0;
    double nees = 0.0;
    for (int t = 1; t <= trials; ++t) {
      CellOptions o;
      o.num_cameras = cameras;
      o.num_targets = targets;
      o.num_stations = 40;
      o.seed = static_cast<uint64_t>(t);
      const CellSimulation sim = axzb::SimulateCell(o);
      axzb::CalibrateOptions rigid;
      rigid.rigid_cell = true;
      const axzb::LabelledCalibrationReport r = CalibrateLabelled(sim.problem, rigid);
      if (!r.ok()) continue;
      Eigen::VectorXd e(6 * (r.X.size() + r.Z.size()));
      for (size_t k = 0; k < r.X.size(); ++k) {
        e.segment<3>(6 * k) = axzb::LogSO3(sim.X_true[k].rotation.transpose() * r.X[k].rotation);
        e.segment<3>(6 * k + 3) = r.X[k].translation - sim.X_true[k].translation;
      }
      for (size_t k = 0; k < r.Z.size(); ++k) {
        const size_t o6 = 6 * (r.X.size() + k);
        e.segment<3>(o6) = axzb::LogSO3(sim.Z_true[k].rotation.transpose() * r.Z[k].rotation);
        e.segment<3>(o6 + 3) = r.Z[k].translation - sim.Z_true[k].translation;
      }
      if (r.covariance.rows() == e.size()) {
        nees += e.dot(r.covariance.ldlt().solve(e)) / static_cast<double>(e.size());
        ++nees_count;
      }
      for (bool is_x : {true, false}) {
        const size_t count = is_x ? r.X.size() : r.Z.size();
        for (size_t k = 0; k < count; ++k) {
          if (PairsOf(sim, is_x, static_cast<int>(k)) < 2) continue;
          ++shared;
          const Rigid3& truth = is_x ? sim.X_true[k] : sim.Z_true[k];
          joint.Add(is_x ? r.X[k] : r.Z[k], truth);
          Rigid3 one;
          if (SolveAlone(sim, is_x, static_cast<int>(k), &one)) {
            alone.Add(one, truth);
          } else {
            ++failed;
          }
        }
      }
    }
    std::printf("%2d x %-2d                   %8d  %13.4f  %13.4f  %13.5f  %13.5f  %12d  %8.3f\n", cameras,
                targets, shared, joint.RmsRotation(), alone.RmsRotation(), joint.RmsTranslation(),
                alone.RmsTranslation(), failed, nees_count ? nees / nees_count : NAN);
  }

  // Speed: the joint solve of a large cell.
  CellOptions big;
  big.num_cameras = 8;
  big.num_targets = 16;
  big.num_stations = 40;
  big.seed = 1;
  const CellSimulation large = axzb::SimulateCell(big);
  const int measurements = static_cast<int>(large.problem.pairs.size());
  for (bool rigid_cell : {true, false}) {
    axzb::CalibrateOptions options;
    options.rigid_cell = rigid_cell;
    std::vector<double> seconds;
    for (int run = 0; run < 5; ++run) {
      const axzb::LabelledCalibrationReport r = CalibrateLabelled(large.problem, options);
      if (r.ok()) seconds.push_back(r.solve_seconds);
    }
    std::printf("joint solve (%s), 8 cameras x 16 targets, %d measurements: median %.3f s over %zu runs\n",
                rigid_cell ? "strict" : "pooled", measurements, seconds.empty() ? NAN : axzb::Median(seconds),
                seconds.size());
  }
  PrintPooling(pooling_trials);
  return 0;
}
