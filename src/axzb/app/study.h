// The paper's experiment (docs/paper.md section 5) as one library call, behind
// `axzb study` (docs/formats.md): for every noise case, number of stations n,
// method and trial, simulate the PUMA 560 data (simulator.h), calibrate
// (Calibrate() of calibrate.h: validate, solve, check) and compare the
// result with the truth (TruthError of metrics.h).
//
// Seeds. Trial t at n stations uses the data seed
//     data_seed = DeriveSeed(DeriveSeed(seed, n), t)
// for every case and every method: all methods solve the same data, and the
// four cases of one trial share their stations (the simulator draws the
// stations from the seed alone), so cases and methods are compared on common
// random numbers. Different n use independent data sets (not nested
// subsets). `axzb simulate --case c --stations n --seed <data_seed>` writes
// the data set of any row of results.csv.
//
// Determinism. The work is split into one task per (case, n, trial); each
// task writes its own pre-allocated rows, threads take tasks from an atomic
// counter, so every output except solve_seconds (wall time of the solver
// call alone, measured by Calibrate()) is bit-identical for any thread count.
// Solvers with threads of their own (mpso) run on one thread inside the
// study (their results do not depend on it), so every solve_seconds is the
// single-thread time of one solve; it is measured while the other workers
// run too: compare methods within one run, not across machines or loads.
//
// Trials. kDefaultStudyTrials = 200 per (case, n, method) resolves method
// differences of the size the paper discusses (factors); every summary.md
// checks its own run (the medians of the first half of the trials against
// all, MedianStability()). How stable 200 is: docs/study/README.md.
//
// Failed solves (status != ok: too few pairs, degenerate data, no
// convergence, ...) are kept as rows with their status and message; medians
// and RMS values are taken over the ok rows only and the summary counts the
// failed ones.
//
// Cramer-Rao bound (Gaussian noise only: uniform noise has bounded support
// and the bound's regularity conditions fail; case 1 has no noise and a zero
// bound, so it is not computed). For each trial, CramerRaoBound() of
// uncertainty.h on the noise-free pairs of the same data seed with the
// case's true noise model gives the covariance C of an efficient unbiased
// estimator on those stations. Per (case, n), over the trials:
//   - rms.paper_error: the mean of ExpectedPaperError(C), the bound on the
//     mean of the paper's metric (docs/paper.md section 6: case 2, n = 10: ~0.29);
//   - rms.rot_err_x_deg, ...: sqrt(mean tr C_block), the RMS rotation
//     (degrees) and translation errors of X and Z of an efficient estimator;
//   - median: the medians of the five metrics for errors (w_X, v_X, w_Z,
//     v_Z) drawn from N(0, C), kBoundSamplesPerTrial per trial seeded from
//     the data seed, the paper's metric to first order
//     2|w_X|^2 + |v_X|^2 + 2|w_Z|^2 + |v_Z|^2: what an efficient
//     estimator's medians would be, comparable with the methods' medians
//     (the `cramer-rao` rows of summary.md, the bound line of the plot).
// Ratios to the bound (summary.md): a method's mean paper error over
// paper_error_mean, and its RMS rotation (translation) error
// sqrt(mean err^2) over the corresponding RMS bound. An efficient estimator
// has ratios near 1 (to first order; the bound is for unbiased estimators).
#ifndef AXZB_APP_STUDY_H_
#define AXZB_APP_STUDY_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "axzb/calibration/solve.h"
#include "axzb/core/status.h"
#include "axzb/model/metrics.h"
#include "axzb/simulation/simulator.h"

namespace axzb {

constexpr int kDefaultStudyTrials = 200;
constexpr int kBoundSamplesPerTrial = 200;

// Every method of AllMethods(), in its order.
std::vector<Method> AllMethodsList();

struct StudyOptions {
  std::vector<NoiseCase> cases = {NoiseCase::kNone, NoiseCase::kOnA, NoiseCase::kOnB,
                                  NoiseCase::kOnBoth};
  std::vector<int> stations = {3, 4, 5, 6, 8, 10, 15, 20, 30, 40, 50};
  std::vector<Method> methods = AllMethodsList();
  int trials = kDefaultStudyTrials;
  uint64_t seed = 1;
  // The paper's noise is uniform; Gaussian noise of the same deviation adds
  // the Cramer-Rao bound.
  NoiseDistribution distribution = NoiseDistribution::kUniform;
  // Standard deviations per axis (simulator.h); defaults are the paper's.
  double rotation_sigma_deg = SimulationOptions().rotation_sigma_deg;
  double translation_sigma = SimulationOptions().translation_sigma;  // mm
  SolverOptions solver;
  // Worker threads; 0 means std::thread::hardware_concurrency().
  int threads = 0;
  // Called after each finished task with (tasks done, tasks in all), from
  // the worker threads but never concurrently. May be empty.
  std::function<void(int, int)> progress;

  // Non-empty lists without repeats, cases 1-4, stations >= 1, trials >= 1,
  // threads >= 0, finite non-negative noise levels, valid solver options.
  bool IsValid(std::string* error) const;
};

// One calibration: one (case, stations, method, trial).
struct StudyRow {
  NoiseCase noise_case = NoiseCase::kNone;
  int stations = 0;
  Method method = Method::kKronecker;
  int trial = 0;
  uint64_t data_seed = 0;
  Status status = Status::kOk;
  std::string message;  // the solver's, empty when ok
  TruthError error;     // meaningless unless status is kOk
  double solve_seconds = 0.0;
};

// The Cramer-Rao bound of one (case, stations), over its trials (header).
struct StudyBound {
  NoiseCase noise_case = NoiseCase::kOnA;
  int stations = 0;
  int trials = 0;      // data sets with a bound
  int degenerate = 0;  // data sets whose information matrix is singular
  TruthError rms;      // paper_error: the mean bound; the other fields: RMS
  TruthError median;
};

struct StudyResult {
  StudyOptions options;
  // Ordered by case, stations, method, trial, each in the order of options.
  std::vector<StudyRow> rows;
  // Gaussian noise only; cases 2-4 in the order of options, then stations.
  std::vector<StudyBound> bounds;
  double wall_seconds = 0.0;
};

// Fails with kInvalidOptions when !options.IsValid().
StatusOr<StudyResult> RunStudy(const StudyOptions& options);

// The statistics of one (case, stations, method) over its ok trials.
struct StudySummary {
  NoiseCase noise_case = NoiseCase::kNone;
  int stations = 0;
  Method method = Method::kKronecker;
  int ok = 0;
  int failed = 0;
  TruthError median;  // per field
  TruthError rms;     // paper_error: the mean; the other fields: RMS
  double median_solve_seconds = 0.0;
};

// One entry per (case, stations, method), in the order of the rows.
std::vector<StudySummary> Summarize(const StudyResult& result);

// How much the medians move with the number of trials: the medians of each
// TruthError field over the first half of the trials against those over all
// of them, for every (case 2-4, stations, method) with at least one ok trial
// in the half (case 1 is rounding noise and has no meaningful relative
// change). Zero comparisons when trials < 2.
struct StudyStability {
  int compared = 0;             // (entry, field) pairs
  double median_change = 0.0;   // relative, |m_half - m_all| / m_all
  double max_change = 0.0;
  std::string max_where;        // "case 3, n = 4, zhuang, trans_err_z"
};
StudyStability MedianStability(const StudyResult& result);

// The output files. results.csv: one line per row, the columns of
// docs/formats.md (seed_error is the paper's metric of the row's data set)
// then data_seed and message; metrics of failed rows are empty. summary.csv: one line per
// StudySummary (what the plot script reads). bound.csv: one line per
// StudyBound (Gaussian noise only). summary.md: run parameters, the
// stability check, per case a table of medians (the paper's metric,
// rotation and translation errors of X and Z, solve time, ok and failed
// counts) and, with Gaussian noise, the bound and each method's ratios to it.
std::string StudyResultsCsv(const StudyResult& result);
std::string StudySummaryCsv(const std::vector<StudySummary>& summary);
std::string StudyBoundsCsv(const std::vector<StudyBound>& bounds);
std::string StudySummaryMarkdown(const StudyResult& result,
                                 const std::vector<StudySummary>& summary);

// Creates `dir` if needed and writes results.csv, summary.csv, summary.md
// and, with Gaussian noise, bound.csv.
Check WriteStudyFiles(const StudyResult& result, const std::string& dir);

// Runs `python script dir` (scripts/plot_study.py: reads summary.csv and
// bound.csv of dir, writes error_vs_stations.png and time_vs_stations.png)
// and checks that both images exist. The script's own output is captured,
// not passed on; on failure the message says why in one line (the python
// that cannot be run, the script's last line of output such as
// "ModuleNotFoundError: No module named 'matplotlib'", a missing image).
Check PlotStudy(const std::string& python, const std::string& script,
                const std::string& dir);

}  // namespace axzb

#endif  // AXZB_APP_STUDY_H_
