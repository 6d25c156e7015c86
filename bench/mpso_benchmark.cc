// mpso on the paper's experiment (docs/paper.md section 5): PUMA 560, uniform
// noise, cases 2-4, n = 10, 20, 40 stations, T seeded trials each (data seed
// = solver seed = trial + 1). Measures, asserts nothing. Per (case, n):
//  - the median of the paper's error ||X^ - X||_F^2 + ||Z^ - Z||_F^2 and of
//    the rotation / translation errors, for mpso and for its peer (the
//    paper's LM, `dornaika-lm`, when registered; `kronecker` otherwise);
//  - the fraction of runs far from the optimum: fitness (16) (MpsoFitness)
//    above 1.05 times that of a reference optimum, the lower of PolishMpso
//    started from the truth and from the peer's answer (in brackets: paper
//    error above 3 times the reference's);
//  - the median solve time, wall clock (CPU time of all threads in
//    brackets; the machine is shared, so the load average is printed).
// Three mpso variants: the defaults; one swarm (num_swarms = 1, polish on:
// what the restarts buy); the swarms alone (polish off: what the paper's
// algorithm reaches by itself). Then the time at n = 20 for 1 thread and for
// all cores.
//
//   build/bench/axzb_mpso_benchmark [--trials T] [--history FILE] [--no-model]
//
// --no-model runs instead the comparison without a noise model (mpso then
// estimates its weights from the residuals, mpso.h): mpso against
// dornaika-lm on data the simulator does not produce by default: the PUMA
// 560 and the UR5, stations from joint-space samples and random flange
// poses (uniform rotations, translations in a 1 m box), in mm and in m,
// n = 10 and 20, Gaussian noise on A and B (the paper's deviations), the
// `noise` block removed; per cell the median translation error of X and of
// Z of each method, their ratios, and the gross failures (rotation error
// above 5 degrees or translation error above 10% of the data's scale).
//
// --history FILE writes the best fitness per iteration (n = 20, cases 1 and
// 4, solver seeds 1-5; the defaults, and the paper's algorithm alone: one
// swarm of 40, 600 iterations, no polish) as CSV for
// scripts/plot_mpso_convergence.py; --trials 0 skips the tables.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include "axzb/calibration/solve.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/kinematics.h"
#include "axzb/simulation/simulator.h"
#include "axzb/solvers/mpso.h"

namespace {

using axzb::CalibrationResult;
using axzb::MpsoOptions;
using axzb::Median;
using axzb::Simulation;

struct Timed {
  CalibrationResult result;
  double wall_ms = 0.0;
  double cpu_ms = 0.0;
};

template <typename Solve>
Timed Time(Solve solve) {
  Timed t;
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  t.result = solve();
  const auto wall1 = std::chrono::steady_clock::now();
  const std::clock_t cpu1 = std::clock();
  t.wall_ms = 1e3 * std::chrono::duration<double>(wall1 - wall0).count();
  t.cpu_ms = 1e3 * static_cast<double>(cpu1 - cpu0) / CLOCKS_PER_SEC;
  return t;
}

Simulation Data(int case_number, int n, uint64_t seed) {
  axzb::SimulationOptions o;
  o.noise_case = static_cast<axzb::NoiseCase>(case_number);
  o.num_stations = n;
  o.seed = seed;
  return axzb::Simulate(o);
}

double Fitness(const Simulation& sim, const CalibrationResult& r) {
  return axzb::MpsoFitness(sim.problem, r.X, r.Z).value;
}

struct Variant {
  const char* name;
  MpsoOptions options;
};

std::vector<Variant> Variants() {
  MpsoOptions one;
  one.num_swarms = 1;
  MpsoOptions alone;
  alone.polish = false;
  return {{"mpso", MpsoOptions()}, {"1-swarm", one}, {"no-polish", alone}};
}

// Per (case, n) and per mpso variant / the peer.
struct Cell {
  std::vector<double> error, rot_deg, trans, wall_ms, cpu_ms;
  int far = 0, far_error = 0, runs = 0;
};

void Add(Cell* c, const Simulation& sim, const Timed& t) {
  const axzb::TruthError e = axzb::CompareToTruth(t.result.X, t.result.Z, sim.X_true, sim.Z_true);
  c->error.push_back(e.paper_error);
  c->rot_deg.push_back(std::max(e.rot_err_x_deg, e.rot_err_z_deg));
  c->trans.push_back(std::max(e.trans_err_x, e.trans_err_z));
  c->wall_ms.push_back(t.wall_ms);
  c->cpu_ms.push_back(t.cpu_ms);
  ++c->runs;
}

void WriteHistory(const std::string& path) {
  std::ofstream out(path);
  out << "variant,case,stations,seed,iteration,best_fitness,final_fitness\n";
  MpsoOptions paper;
  paper.num_swarms = 1;
  paper.swarm_size = 40;
  paper.max_iterations = 600;
  paper.polish = false;
  paper.stagnation_iterations = paper.max_iterations;  // never stops early
  const std::pair<const char*, MpsoOptions> variants[] = {{"default", MpsoOptions()},
                                                          {"paper", paper}};
  for (int case_number : {1, 4}) {
    const Simulation sim = Data(case_number, 20, 1);
    for (const auto& [name, base] : variants) {
      for (uint64_t seed = 1; seed <= 5; ++seed) {
        MpsoOptions o = base;
        o.seed = seed;
        const axzb::Solution<axzb::MpsoSummary> s = axzb::SolveMpso(sim.problem, o);
        for (size_t k = 0; k < s.summary.history.size(); ++k) {
          out << name << ',' << case_number << ",20," << seed << ',' << k + 1 << ','
              << s.summary.history[k] << ',' << s.summary.final_fitness << '\n';
        }
      }
    }
  }
  std::printf("wrote %s\n", path.c_str());
}

// The --no-model comparison (header).
void NoModelTable(int trials) {
  // Station sets: joint-space samples of two robots, and random flange poses.
  struct Stations {
    const char* name;
    axzb::Robot robot;
    bool random_poses;
  };
  const Stations sets[] = {{"puma560", axzb::Puma560(), false},
                           {"ur5", axzb::Ur5(), false},
                           {"random", axzb::Puma560(), true}};
  const axzb::Method peer = axzb::Method::kDornaikaLm;
  std::printf("Without a noise model: median translation error of X / of Z (data unit), "
              "%d trials per row\n", trials);
  std::printf("%-8s %-4s %3s %21s %21s %8s %8s %10s %10s\n", "stations", "unit", "n", "mpso",
              "dornaika-lm", "ratio X", "ratio Z", "unweighted", "gross");
  std::vector<double> ratios, unweighted_ratios;
  int gross_mpso = 0, gross_peer = 0, gross_unweighted = 0;
  int runs = 0;
  for (const Stations& set : sets) {
    {
      for (double unit : {1.0, 1e-3}) {
        for (int n : {10, 20}) {
          std::vector<double> mx, mz, px, pz, ux, uz;
          int g_mpso = 0, g_peer = 0, g_unweighted = 0;
          for (int t = 0; t < trials; ++t) {
            axzb::SimulationOptions o;
            o.robot = set.robot;
            o.num_stations = n;
            o.noise_case = axzb::NoiseCase::kOnBoth;
            o.distribution = axzb::NoiseDistribution::kGaussian;
            o.seed = 1000 + t;
            Simulation sim =
                set.random_poses
                    ? axzb::SimulateStations(
                          axzb::RandomFlangePoses(n, 7000 + t, Eigen::Vector3d(-500, -500, 0),
                                                  Eigen::Vector3d(500, 500, 1000)),
                          o)
                    : axzb::Simulate(o);
            sim.problem.pairs = axzb::ScaleTranslations(sim.problem.pairs, unit);
            sim.problem.noise.reset();
            sim.X_true.translation *= unit;
            sim.Z_true.translation *= unit;
            const double scale = axzb::CharacteristicLength(sim.problem.pairs);
            ++runs;
            axzb::MpsoOptions mo;
            mo.seed = t + 1;
            const CalibrationResult m = axzb::SolveMpso(sim.problem, mo);
            const CalibrationResult p = axzb::Solve(peer, sim.problem);
            mo.estimate_weights = false;  // the data's scale throughout, as before
            const CalibrationResult u = axzb::SolveMpso(sim.problem, mo);
            if (!m.ok() || !p.ok() || !u.ok()) {
              g_mpso += !m.ok();
              g_peer += !p.ok();
              g_unweighted += !u.ok();
              continue;
            }
            const axzb::TruthError eu = axzb::CompareToTruth(u.X, u.Z, sim.X_true, sim.Z_true);
            const axzb::TruthError em = axzb::CompareToTruth(m.X, m.Z, sim.X_true, sim.Z_true);
            const axzb::TruthError ep = axzb::CompareToTruth(p.X, p.Z, sim.X_true, sim.Z_true);
            const auto gross = [scale](const axzb::TruthError& e) {
              return std::max(e.rot_err_x_deg, e.rot_err_z_deg) > 5.0 ||
                     std::max(e.trans_err_x, e.trans_err_z) > 0.1 * scale;
            };
            g_mpso += gross(em);
            g_peer += gross(ep);
            g_unweighted += gross(eu);
            ux.push_back(eu.trans_err_x);
            uz.push_back(eu.trans_err_z);
            mx.push_back(em.trans_err_x);
            mz.push_back(em.trans_err_z);
            px.push_back(ep.trans_err_x);
            pz.push_back(ep.trans_err_z);
          }
          const double rx = Median(mx) / Median(px), rz = Median(mz) / Median(pz);
          ratios.push_back(rx);
          ratios.push_back(rz);
          const double urx = Median(ux) / Median(px), urz = Median(uz) / Median(pz);
          unweighted_ratios.push_back(urx);
          unweighted_ratios.push_back(urz);
          gross_mpso += g_mpso;
          gross_peer += g_peer;
          gross_unweighted += g_unweighted;
          std::printf("%-8s %-4s %3d %10.4g / %8.4g %10.4g / %8.4g %8.3f %8.3f %4.2f %4.2f %3d/%d/%d\n",
                      set.name, unit == 1.0 ? "mm" : "m", n,
                      Median(mx), Median(mz), Median(px), Median(pz), rx, rz, urx, urz, g_mpso,
                      g_peer, g_unweighted);
        }
      }
    }
  }
  std::printf("mpso / dornaika-lm translation error (medians): median %.3f, range %.3f to %.3f "
              "over %zu (cell, X or Z)\n",
              Median(ratios), *std::min_element(ratios.begin(), ratios.end()),
              *std::max_element(ratios.begin(), ratios.end()), ratios.size());
  std::printf("the same with the data's scale throughout (estimate_weights = false): median %.3f, "
              "range %.3f to %.3f\n",
              Median(unweighted_ratios),
              *std::min_element(unweighted_ratios.begin(), unweighted_ratios.end()),
              *std::max_element(unweighted_ratios.begin(), unweighted_ratios.end()));
  std::printf("gross failures (mpso / dornaika-lm / unweighted mpso): %d / %d / %d of %d runs each\n",
              gross_mpso, gross_peer, gross_unweighted, runs);
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 100;
  std::string history;
  bool no_model = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--trials" && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (arg == "--history" && i + 1 < argc) {
      history = argv[++i];
    } else if (arg == "--no-model") {
      no_model = true;
    } else {
      std::fprintf(stderr, "usage: %s [--trials T] [--history FILE] [--no-model]\n", argv[0]);
      return 1;
    }
  }
  if (!history.empty()) WriteHistory(history);
  if (no_model) {
    NoModelTable(trials);
    return 0;
  }
  if (trials <= 0) return 0;

  const axzb::Method peer = axzb::StringToMethod("dornaika-lm").value_or(axzb::Method::kKronecker);
  const std::vector<Variant> variants = Variants();
  const int cases[] = {2, 3, 4};
  const int sizes[] = {10, 20, 40};
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    char load[64] = {0};
    if (std::fgets(load, sizeof load, f)) std::printf("load average at start: %s", load);
    std::fclose(f);
  }
  std::printf("mpso on the paper's experiment: uniform noise, %d trials per row, peer %s\n",
              trials, axzb::MethodToString(peer));

  // cells[case][n][variant], the peer last.
  std::vector<std::vector<std::vector<Cell>>> cells(
      3, std::vector<std::vector<Cell>>(3, std::vector<Cell>(variants.size() + 1)));
  std::vector<std::vector<Cell>> reference(3, std::vector<Cell>(3));
  for (int ci = 0; ci < 3; ++ci) {
    for (int ni = 0; ni < 3; ++ni) {
      for (int t = 0; t < trials; ++t) {
        const Simulation sim = Data(cases[ci], sizes[ni], t + 1);
        const Timed p = Time([&] { return axzb::Solve(peer, sim.problem); });
        Add(&cells[ci][ni].back(), sim, p);
        // The reference optimum.
        Timed ref;
        ref.result = axzb::PolishMpso(sim.problem, sim.X_true, sim.Z_true);
        if (p.result.ok()) {
          CalibrationResult from_peer = axzb::PolishMpso(sim.problem, p.result.X, p.result.Z);
          if (Fitness(sim, from_peer) < Fitness(sim, ref.result)) ref.result = from_peer;
        }
        Add(&reference[ci][ni], sim, ref);
        const double f_ref = Fitness(sim, ref.result);
        const double e_ref = reference[ci][ni].error.back();
        for (size_t v = 0; v < variants.size(); ++v) {
          MpsoOptions o = variants[v].options;
          o.seed = t + 1;
          const Timed m = Time([&] { return axzb::SolveMpso(sim.problem, o); });
          Cell& c = cells[ci][ni][v];
          Add(&c, sim, m);
          c.far += Fitness(sim, m.result) > 1.05 * f_ref;
          c.far_error += c.error.back() > 3.0 * e_ref;
        }
      }
    }
  }

  const size_t np = variants.size();
  std::printf("\nMedian paper error ||X^-X||_F^2 + ||Z^-Z||_F^2 (mm^2)\n");
  std::printf("%4s %4s", "case", "n");
  for (const Variant& v : variants) std::printf(" %11s", v.name);
  std::printf(" %11s %11s %10s\n", axzb::MethodToString(peer), "optimum", "mpso/peer");
  for (int ci = 0; ci < 3; ++ci) {
    for (int ni = 0; ni < 3; ++ni) {
      const auto& row = cells[ci][ni];
      std::printf("%4d %4d", cases[ci], sizes[ni]);
      for (size_t v = 0; v <= np; ++v) std::printf(" %11.4f", Median(row[v].error));
      std::printf(" %11.4f %10.3f\n", Median(reference[ci][ni].error),
                  Median(row[0].error) / Median(row[np].error));
    }
  }
  std::printf("\nMedian rotation error (deg) / translation error (mm), worse of X and Z\n");
  std::printf("%4s %4s %19s %19s\n", "case", "n", "mpso", axzb::MethodToString(peer));
  for (int ci = 0; ci < 3; ++ci) {
    for (int ni = 0; ni < 3; ++ni) {
      const auto& row = cells[ci][ni];
      std::printf("%4d %4d %9.4f / %7.3f %9.4f / %7.3f\n", cases[ci], sizes[ni],
                  Median(row[0].rot_deg), Median(row[0].trans), Median(row[np].rot_deg),
                  Median(row[np].trans));
    }
  }
  std::printf("\nRuns far from the optimum: fitness > 1.05 x the reference optimum's "
              "(in brackets: paper error > 3 x the reference's)\n");
  std::printf("%4s %4s", "case", "n");
  for (const Variant& v : variants) std::printf(" %15s", v.name);
  std::printf("\n");
  std::vector<int> far_total(np, 0);
  int runs_total = 0;
  for (int ci = 0; ci < 3; ++ci) {
    for (int ni = 0; ni < 3; ++ni) {
      std::printf("%4d %4d", cases[ci], sizes[ni]);
      for (size_t v = 0; v < np; ++v) {
        const Cell& c = cells[ci][ni][v];
        std::printf("   %5.1f%% (%4.1f%%)", 100.0 * c.far / c.runs, 100.0 * c.far_error / c.runs);
        far_total[v] += c.far;
      }
      runs_total += cells[ci][ni][0].runs;
      std::printf("\n");
    }
  }
  std::printf("%9s", "all");
  for (size_t v = 0; v < np; ++v) {
    std::printf("   %5.2f%% of %-5d", 100.0 * far_total[v] / runs_total, runs_total);
  }
  std::printf("\n\nMedian solve time, ms: wall (CPU of all threads)\n");
  std::printf("%4s %4s", "case", "n");
  for (const Variant& v : variants) std::printf(" %17s", v.name);
  std::printf(" %17s\n", axzb::MethodToString(peer));
  for (int ci = 0; ci < 3; ++ci) {
    for (int ni = 0; ni < 3; ++ni) {
      std::printf("%4d %4d", cases[ci], sizes[ni]);
      for (size_t v = 0; v <= np; ++v) {
        const Cell& c = cells[ci][ni][v];
        std::printf("   %6.2f (%6.2f)", Median(c.wall_ms), Median(c.cpu_ms));
      }
      std::printf("\n");
    }
  }

  std::printf("\nThreads, n = 20, case 4, %d solves each: median wall ms (CPU)\n", trials);
  const Simulation sim = Data(4, 20, 1);
  for (int threads : {1, 0}) {
    std::vector<double> wall, cpu;
    MpsoOptions o;
    o.num_threads = threads;
    for (int t = 0; t < trials; ++t) {
      const Timed m = Time([&] { return axzb::SolveMpso(sim.problem, o); });
      wall.push_back(m.wall_ms);
      cpu.push_back(m.cpu_ms);
    }
    std::printf("  num_threads = %d%s: %7.2f (%7.2f)\n", threads, threads == 0 ? " (all cores)" : "",
                Median(wall), Median(cpu));
  }
  return 0;
}
