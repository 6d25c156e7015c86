// The station planner (planning/plan.h) in simulation, errors measured
// against the truth. Measures, asserts nothing.
//
// Three candidate sets, the paper's noise on A and B (uniform, case 4; the
// planner is told its standard deviations), X and Z the paper's:
//  - puma560: 10000 uniform joint samples of the PUMA 560;
//  - ur5:     10000 uniform joint samples of the UR5;
//  - eye-in-hand views: 10000 flange poses that put a camera (1280 x 1024,
//    f = 1400 px) at 400-700 mm from a 9 x 6 chessboard of 25 mm squares,
//    tilted up to 50 deg from its normal, any roll, kept when the whole
//    target is in the image (candidates.h: VisibleCandidates).
// For each: the planned set (A-optimal, exchange) against random sets of the
// same size drawn from the same candidates, for K = 4..20 stations:
//  - expected (predicted) RMS errors of X and Z and the normalized total
//    tr(C_n) (plan.h), for the plan's prefixes and the median over random
//    sets;
//  - measured: T seeded trials of `ml` on noisy data at the planned stations
//    and at a fresh random set per trial, RMS error against the truth, and
//    the ratio predicted / measured;
//  - planned (exchange and guard) against plain greedy A-optimal (no
//    exchange, no guard), and the time to
//    choose 20 of the 10000.
// Writes DIR/plan_curve.csv (scenario,stations,kind,...) and
// DIR/plan_summary.csv; scripts/plot_plan.py draws docs/plan.png from them.
//
//   build/bench/axzb_plan_benchmark [--trials T] [--candidates N] [--out DIR]
//                                   [--exchange-passes P] [--exchange-candidates M]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "axzb/candidates/candidates.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/uncertainty.h"
#include "axzb/planning/plan.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/ml.h"

namespace {

using namespace axzb;

struct Errors {
  double x_rot_deg = 0, x_trans = 0, z_rot_deg = 0, z_trans = 0, trace = 0;
};

NoiseModel PaperNoise() {
  const SimulationOptions o;
  NoiseModel n;
  n.A = {o.rotation_sigma_deg * kRadPerDeg, o.translation_sigma};
  n.B = n.A;
  return n;
}

std::vector<PosePair> NoiseFree(const std::vector<Rigid3>& flanges) {
  std::vector<PosePair> pairs;
  const Rigid3 X = PaperX(), Z = PaperZ();
  for (const Rigid3& B : flanges) pairs.push_back({Z * B * X.Inverse(), B});
  return pairs;
}

Errors Predicted(const std::vector<Rigid3>& flanges) {
  Errors e;
  const StatusOr<Uncertainty> u = FirstOrderCovariance(NoiseFree(flanges), PaperX(), PaperZ(), PaperNoise());
  if (!u.ok()) {
    e.x_rot_deg = e.x_trans = e.z_rot_deg = e.z_trans = e.trace = NAN;
    return e;
  }
  e.x_rot_deg = u.value.x_rotation_deg();
  e.x_trans = u.value.x_translation();
  e.z_rot_deg = u.value.z_rotation_deg();
  e.z_trans = u.value.z_translation();
  e.trace = NormalizedTrace(u.value.covariance, NoiseScaleOf(PaperNoise(), 1.0));
  return e;
}

std::vector<Rigid3> RandomSet(const std::vector<Rigid3>& candidates, int k, Rng& rng) {
  std::vector<Rigid3> set;
  std::vector<char> used(candidates.size(), 0);
  while (static_cast<int>(set.size()) < k) {
    const size_t i = static_cast<size_t>(rng.Uniform() * candidates.size());
    if (used[i]) continue;
    used[i] = 1;
    set.push_back(candidates[i]);
  }
  return set;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

// RMS errors of `ml` against the truth over `trials` noisy data sets; `sets`
// gives the stations of each trial.
Errors Measured(const std::vector<std::vector<Rigid3>>& sets, uint64_t seed, Errors* predicted_rms) {
  Errors m, p;
  int n = 0;
  for (size_t t = 0; t < sets.size(); ++t) {
    SimulationOptions o;
    o.seed = DeriveSeed(seed, t);
    const Simulation s = SimulateStations(sets[t], o);
    const Solution<MlSummary> ml = SolveMl(s.problem);
    if (!ml.ok()) continue;
    ++n;
    m.x_rot_deg += std::pow(kDegPerRad * RotationAngle(ml.X.rotation, s.X_true.rotation), 2);
    m.x_trans += (ml.X.translation - s.X_true.translation).squaredNorm();
    m.z_rot_deg += std::pow(kDegPerRad * RotationAngle(ml.Z.rotation, s.Z_true.rotation), 2);
    m.z_trans += (ml.Z.translation - s.Z_true.translation).squaredNorm();
    const Errors e = Predicted(sets[t]);
    p.x_rot_deg += e.x_rot_deg * e.x_rot_deg;
    p.x_trans += e.x_trans * e.x_trans;
    p.z_rot_deg += e.z_rot_deg * e.z_rot_deg;
    p.z_trans += e.z_trans * e.z_trans;
  }
  for (Errors* e : {&m, &p}) {
    e->x_rot_deg = std::sqrt(e->x_rot_deg / n);
    e->x_trans = std::sqrt(e->x_trans / n);
    e->z_rot_deg = std::sqrt(e->z_rot_deg / n);
    e->z_trans = std::sqrt(e->z_trans / n);
  }
  *predicted_rms = p;
  return m;
}

struct Scenario {
  std::string name;
  std::vector<Rigid3> candidates;
};

}  // namespace

int main(int argc, char** argv) {
  int trials = 100, num_candidates = 10000;
  PlanOptions base;
  std::string out_dir = ".";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--trials") && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--candidates") && i + 1 < argc) {
      num_candidates = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (!std::strcmp(argv[i], "--exchange-passes") && i + 1 < argc) {
      base.exchange_passes = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--exchange-candidates") && i + 1 < argc) {
      base.exchange_candidates = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr,
                   "usage: %s [--trials T] [--candidates N] [--out DIR] [--exchange-passes P] "
                   "[--exchange-candidates M]\n",
                   argv[0]);
      return 2;
    }
  }
  const Rigid3 X = PaperX(), Z = PaperZ();
  std::vector<Scenario> scenarios;
  scenarios.push_back({"puma560", SampleJointSpace(Puma560(), num_candidates, 1).base_from_flange});
  scenarios.push_back({"ur5", SampleJointSpace(Ur5(), num_candidates, 2).base_from_flange});
  {
    ViewConstraint view;
    view.camera.K << 1400, 0, 640, 0, 1400, 512, 0, 0, 1;
    view.camera.width = 1280;
    view.camera.height = 1024;
    view.target.cols = 9;
    view.target.rows = 6;
    view.target.square = 25.0;
    const std::vector<Rigid3> poses =
        FlangePosesForViews(CameraSetup::kEyeInHand, view.target, X, Z, num_candidates, 3);
    const std::vector<int> visible = VisibleCandidates(poses, X, Z, view).value;
    Scenario s{"eye-in-hand views", {}};
    for (int i : visible) s.candidates.push_back(poses[i]);
    std::printf("eye-in-hand views: %zu of %d candidate poses see the whole target\n",
                s.candidates.size(), num_candidates);
    scenarios.push_back(s);
  }

  const std::string curve_path = out_dir + "/plan_curve.csv";
  const std::string summary_path = out_dir + "/plan_summary.csv";
  FILE* curve = std::fopen(curve_path.c_str(), "w");
  FILE* summary = std::fopen(summary_path.c_str(), "w");
  if (!curve || !summary) {
    std::fprintf(stderr, "cannot write into %s\n", out_dir.c_str());
    return 1;
  }
  std::fprintf(curve, "scenario,stations,kind,x_rot_deg,x_trans_mm,z_rot_deg,z_trans_mm,normalized_trace\n");
  std::fprintf(summary,
               "scenario,stations,kind,quantity,x_rot_deg,x_trans_mm,z_rot_deg,z_trans_mm,normalized_trace\n");
  const NoiseModel noise = PaperNoise();
  const int k_max = 20;
  for (const Scenario& sc : scenarios) {
    std::printf("\n== %s: %zu candidates, paper noise (case 4), %d trials\n", sc.name.c_str(),
                sc.candidates.size(), trials);
    PlanInput input;
    input.X = X;
    input.Z = Z;
    input.noise = noise;
    input.candidates = sc.candidates;
    PlanOptions options = base;
    options.count = k_max;
    // Time: best of 3 (20 of all the candidates).
    const auto best_of_3 = [&input](const PlanOptions& o, Plan* plan) {
      double best = 1e30;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        *plan = PlanStations(input, o).value;
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      return best;
    };
    Plan plan20;
    const double best_seconds = best_of_3(options, &plan20);
    PlanOptions greedy_options = options;
    greedy_options.exchange_passes = 0;
    greedy_options.guard_rounds = 0;
    Plan greedy20;
    const double greedy_seconds = best_of_3(greedy_options, &greedy20);
    std::printf("time to choose 20 of %zu: %.3f s with the exchange (%d swaps), %.3f s plain greedy\n",
                sc.candidates.size(), best_seconds, plan20.exchanges, greedy_seconds);
    std::fprintf(summary, "%s,20,planned,seconds,%.6f,,,,\n", sc.name.c_str(), best_seconds);
    std::fprintf(summary, "%s,20,greedy,seconds,%.6f,,,,\n", sc.name.c_str(), greedy_seconds);

    // The curve: the plan's prefixes (its visiting order) against random sets.
    Rng rng(DeriveSeed(17, sc.candidates.size()));
    std::vector<double> random_trace_by_k(k_max + 1, NAN);
    std::vector<Rigid3> prefix;
    for (int k = 1; k <= k_max; ++k) {
      prefix.push_back(plan20.stations[k - 1].base_from_flange);
      if (k < 4) continue;
      const Errors p = Predicted(prefix);
      std::fprintf(curve, "%s,%d,planned,%.6g,%.6g,%.6g,%.6g,%.6g\n", sc.name.c_str(), k, p.x_rot_deg,
                   p.x_trans, p.z_rot_deg, p.z_trans, p.trace);
      std::vector<double> xr, xt, zr, zt, tr;
      for (int t = 0; t < 200; ++t) {
        const Errors r = Predicted(RandomSet(sc.candidates, k, rng));
        if (std::isnan(r.trace)) continue;
        xr.push_back(r.x_rot_deg);
        xt.push_back(r.x_trans);
        zr.push_back(r.z_rot_deg);
        zt.push_back(r.z_trans);
        tr.push_back(r.trace);
      }
      random_trace_by_k[k] = Median(tr);
      std::fprintf(curve, "%s,%d,random,%.6g,%.6g,%.6g,%.6g,%.6g\n", sc.name.c_str(), k, Median(xr),
                   Median(xt), Median(zr), Median(zt), Median(tr));
    }

    // K = 10 and 20: plan, greedy, random; expected and measured.
    std::printf("%-8s %-3s %-10s | %9s %9s %9s %9s | %10s\n", "kind", "K", "quantity", "X rot deg",
                "X t mm", "Z rot deg", "Z t mm", "tr(C_n)");
    for (int k : {10, 20}) {
      PlanOptions o = options;
      o.count = k;
      const Plan planned = PlanStations(input, o).value;
      o.exchange_passes = 0;
      o.guard_rounds = 0;
      const Plan greedy = PlanStations(input, o).value;
      std::vector<Rigid3> set;
      for (const PlannedStation& s : planned.stations) set.push_back(s.base_from_flange);
      const Errors expected = Predicted(set);
      std::vector<std::vector<Rigid3>> planned_sets(trials, set), random_sets;
      for (int t = 0; t < trials; ++t) random_sets.push_back(RandomSet(sc.candidates, k, rng));
      Errors pred_planned, pred_random;
      const Errors measured_planned = Measured(planned_sets, DeriveSeed(5, k), &pred_planned);
      const Errors measured_random = Measured(random_sets, DeriveSeed(6, k), &pred_random);
      const auto row = [&](const char* kind, const char* quantity, const Errors& e, double trace) {
        std::printf("%-8s %-3d %-10s | %9.4f %9.4f %9.4f %9.4f | %10.4g\n", kind, k, quantity,
                    e.x_rot_deg, e.x_trans, e.z_rot_deg, e.z_trans, trace);
        std::fprintf(summary, "%s,%d,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g\n", sc.name.c_str(), k, kind,
                     quantity, e.x_rot_deg, e.x_trans, e.z_rot_deg, e.z_trans, trace);
      };
      row("planned", "expected", expected, planned.normalized_trace);
      row("planned", "measured", measured_planned, NAN);
      row("random", "expected", pred_random, random_trace_by_k[k]);
      row("random", "measured", measured_random, NAN);
      const Errors ratio_p{pred_planned.x_rot_deg / measured_planned.x_rot_deg,
                           pred_planned.x_trans / measured_planned.x_trans,
                           pred_planned.z_rot_deg / measured_planned.z_rot_deg,
                           pred_planned.z_trans / measured_planned.z_trans, NAN};
      const Errors ratio_r{pred_random.x_rot_deg / measured_random.x_rot_deg,
                           pred_random.x_trans / measured_random.x_trans,
                           pred_random.z_rot_deg / measured_random.z_rot_deg,
                           pred_random.z_trans / measured_random.z_trans, NAN};
      row("planned", "pred/meas", ratio_p, NAN);
      row("random", "pred/meas", ratio_r, NAN);
      std::printf("   K=%d: tr(C_n) planned %.4g, plain greedy %.4g (planned/greedy %.4f), random median %.4g "
                  "(planned/random %.3f)\n",
                  k, planned.normalized_trace, greedy.normalized_trace,
                  planned.normalized_trace / greedy.normalized_trace, random_trace_by_k[k],
                  planned.normalized_trace / random_trace_by_k[k]);
      std::fprintf(summary, "%s,%d,greedy,expected,,,,,%.6g\n", sc.name.c_str(), k, greedy.normalized_trace);
    }
    std::printf("   10 planned vs 20 random: tr(C_n) %.4g vs %.4g (ratio %.3f)\n",
                Predicted(std::vector<Rigid3>(prefix.begin(), prefix.begin() + 10)).trace,
                random_trace_by_k[20],
                Predicted(std::vector<Rigid3>(prefix.begin(), prefix.begin() + 10)).trace / random_trace_by_k[20]);
  }
  std::fclose(curve);
  std::fclose(summary);
  std::printf("\nwrote %s and %s\n", curve_path.c_str(), summary_path.c_str());
  return 0;
}
