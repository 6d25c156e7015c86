// mpso on the paper's experiment (SPEC.md section 5): PUMA 560, uniform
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
//   build/bench/axzb_mpso_benchmark [--trials T] [--history FILE]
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

#include "axzb/calibration/method.h"
#include "axzb/model/metrics.h"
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
        const axzb::MpsoSolution s = axzb::SolveMpsoWithHistory(sim.problem, o);
        for (size_t k = 0; k < s.history.size(); ++k) {
          out << name << ',' << case_number << ",20," << seed << ',' << k + 1 << ','
              << s.history[k] << ',' << s.result.info.at("final_fitness") << '\n';
        }
      }
    }
  }
  std::printf("wrote %s\n", path.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 100;
  std::string history;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--trials" && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (arg == "--history" && i + 1 < argc) {
      history = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--trials T] [--history FILE]\n", argv[0]);
      return 1;
    }
  }
  if (!history.empty()) WriteHistory(history);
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
