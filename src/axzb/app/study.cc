#include "axzb/app/study.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <Eigen/Eigenvalues>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/model/uncertainty.h"
#include "axzb/numerics/statistics.h"

extern char** environ;

namespace axzb {

std::vector<Method> AllMethodsList() {
  std::vector<Method> methods;
  for (const MethodInfo& info : AllMethods()) methods.push_back(info.method);
  return methods;
}

namespace {

template <typename T>
bool HasRepeats(const std::vector<T>& v) {
  return std::set<T>(v.begin(), v.end()).size() != v.size();
}

uint64_t DataSeed(uint64_t seed, int stations, int trial) {
  return DeriveSeed(DeriveSeed(seed, static_cast<uint64_t>(stations)), static_cast<uint64_t>(trial));
}

// The fields of TruthError by name, for loops over all five.
struct Field {
  const char* name;
  double TruthError::*member;
};
constexpr Field kFields[] = {
    {"seed_error", &TruthError::paper_error},   {"rot_err_x_deg", &TruthError::rot_err_x_deg},
    {"trans_err_x", &TruthError::trans_err_x},  {"rot_err_z_deg", &TruthError::rot_err_z_deg},
    {"trans_err_z", &TruthError::trans_err_z},
};

// Per-trial bound of one (case, stations, trial).
struct TrialBound {
  bool ok = false;
  TruthError mean_square;  // paper_error: ExpectedPaperError; others: tr of the blocks
  std::vector<TruthError> samples;  // errors drawn from N(0, C)
};

TrialBound BoundOfTrial(const SimulationOptions& noisy, const NoiseModel& noise) {
  SimulationOptions clean = noisy;
  clean.noise_case = NoiseCase::kNone;
  const Simulation truth = Simulate(clean);
  const StatusOr<Uncertainty> crb =
      CramerRaoBound(truth.problem.pairs, truth.X_true, truth.Z_true, noise);
  TrialBound b;
  if (!crb.ok()) return b;
  b.ok = true;
  const Uncertainty& u = crb.value;
  b.mean_square = {ExpectedPaperError(u), std::pow(u.x_rotation_deg(), 2),
                   std::pow(u.x_translation(), 2), std::pow(u.z_rotation_deg(), 2),
                   std::pow(u.z_translation(), 2)};

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> eig(u.covariance);
  const Eigen::Matrix<double, 12, 12> L =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  Rng rng(DeriveSeed(noisy.seed, 100 + static_cast<uint64_t>(noisy.noise_case)));
  b.samples.reserve(kBoundSamplesPerTrial);
  for (int k = 0; k < kBoundSamplesPerTrial; ++k) {
    Eigen::Matrix<double, 12, 1> z;
    for (int j = 0; j < 12; ++j) z(j) = rng.Gaussian();
    const Eigen::Matrix<double, 12, 1> e = L * z;
    TruthError s;
    s.rot_err_x_deg = kDegPerRad * e.segment<3>(0).norm();
    s.trans_err_x = e.segment<3>(3).norm();
    s.rot_err_z_deg = kDegPerRad * e.segment<3>(6).norm();
    s.trans_err_z = e.segment<3>(9).norm();
    s.paper_error = 2 * e.segment<3>(0).squaredNorm() + e.segment<3>(3).squaredNorm() +
                    2 * e.segment<3>(6).squaredNorm() + e.segment<3>(9).squaredNorm();
    b.samples.push_back(s);
  }
  return b;
}

// The StudyBound of one (case, stations) from its trials.
StudyBound AggregateBound(NoiseCase noise_case, int stations, const TrialBound* trials, int count) {
  StudyBound bound;
  bound.noise_case = noise_case;
  bound.stations = stations;
  std::vector<TruthError> samples;
  for (const TrialBound* b = trials; b != trials + count; ++b) {
    if (!b->ok) {
      ++bound.degenerate;
      continue;
    }
    ++bound.trials;
    for (const Field& f : kFields) bound.rms.*f.member += b->mean_square.*f.member;
    samples.insert(samples.end(), b->samples.begin(), b->samples.end());
  }
  if (bound.trials == 0) return bound;
  for (const Field& f : kFields) {
    const double mean = bound.rms.*f.member / bound.trials;
    bound.rms.*f.member = f.member == &TruthError::paper_error ? mean : std::sqrt(mean);
    std::vector<double> values;
    for (const TruthError& s : samples) values.push_back(s.*f.member);
    bound.median.*f.member = Median(values);
  }
  return bound;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Three significant digits for the tables; "-" for a missing value.
std::string Short(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string CsvQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' ? ' ' : c);
  }
  return out + "\"";
}

// The last non-blank line of `text`, trimmed.
std::string LastLine(const std::string& text) {
  const size_t end = text.find_last_not_of(" \n\r\t");
  if (end == std::string::npos) return "";
  const size_t newline = text.rfind('\n', end);
  const size_t begin = newline == std::string::npos ? 0 : newline + 1;
  return text.substr(begin, end - begin + 1);
}

int CaseNumber(NoiseCase c) { return static_cast<int>(c); }

const char* CaseTitle(NoiseCase c) {
  switch (c) {
    case NoiseCase::kNone: return "no noise";
    case NoiseCase::kOnA: return "noise on A";
    case NoiseCase::kOnB: return "noise on B";
    case NoiseCase::kOnBoth: return "noise on A and B";
  }
  return "";
}

}  // namespace

bool StudyOptions::IsValid(std::string* error) const {
  if (cases.empty() || stations.empty() || methods.empty()) {
    *error = "study: the lists of cases, stations and methods must not be empty";
    return false;
  }
  for (NoiseCase c : cases) {
    if (CaseNumber(c) < 1 || CaseNumber(c) > 4) {
      *error = "study: noise case " + std::to_string(CaseNumber(c)) + " is not 1, 2, 3 or 4";
      return false;
    }
  }
  for (int n : stations) {
    if (n < 1) {
      *error = "study: " + std::to_string(n) + " stations: the number of stations must be at least 1";
      return false;
    }
  }
  if (HasRepeats(cases) || HasRepeats(stations) || HasRepeats(methods)) {
    *error = "study: a case, station count or method is listed twice";
    return false;
  }
  if (trials < 1) {
    *error = "study: the number of trials must be at least 1";
    return false;
  }
  if (threads < 0) {
    *error = "study: the number of threads must be >= 0 (0: all cores)";
    return false;
  }
  if (!(std::isfinite(rotation_sigma_deg) && rotation_sigma_deg >= 0.0 &&
        std::isfinite(translation_sigma) && translation_sigma >= 0.0)) {
    *error = "study: noise levels must be finite and >= 0";
    return false;
  }
  return solver.IsValid(error);
}

StatusOr<StudyResult> RunStudy(const StudyOptions& options) {
  StudyResult out;
  std::string error;
  if (!options.IsValid(&error)) {
    return Check::Fail(Status::kInvalidOptions, error);
  }
  const auto start = std::chrono::steady_clock::now();
  StudyResult& result = out;
  result.options = options;
  result.options.progress = nullptr;  // may refer to the caller's state
  const int C = static_cast<int>(options.cases.size());
  const int S = static_cast<int>(options.stations.size());
  const int M = static_cast<int>(options.methods.size());
  const int T = options.trials;
  const bool gaussian = options.distribution == NoiseDistribution::kGaussian;
  result.rows.resize(static_cast<size_t>(C) * S * M * T);
  std::vector<TrialBound> trial_bounds(gaussian ? static_cast<size_t>(C) * S * T : 0);

  // Task k = (c, s, t): simulate once, solve with every method.
  const int num_tasks = C * S * T;
  auto run_task = [&](int k) {
    const int t = k % T, s = (k / T) % S, c = k / (T * S);
    SimulationOptions sim_options;
    sim_options.num_stations = options.stations[s];
    sim_options.noise_case = options.cases[c];
    sim_options.distribution = options.distribution;
    sim_options.rotation_sigma_deg = options.rotation_sigma_deg;
    sim_options.translation_sigma = options.translation_sigma;
    sim_options.seed = DataSeed(options.seed, options.stations[s], t);
    const Simulation sim = Simulate(sim_options);
    for (int m = 0; m < M; ++m) {
      CalibrateOptions calibrate;
      calibrate.method = options.methods[m];
      calibrate.solver = options.solver;
      calibrate.solver.mpso.num_threads = 1;  // the study's threads are the parallelism
      const CalibrationReport report = Calibrate(sim.problem, calibrate);
      StudyRow& row = result.rows[((static_cast<size_t>(c) * S + s) * M + m) * T + t];
      row.noise_case = options.cases[c];
      row.stations = options.stations[s];
      row.method = options.methods[m];
      row.trial = t;
      row.data_seed = sim_options.seed;
      row.status = report.result.status;
      row.solve_seconds = report.solve_seconds;
      if (report.result.ok()) {
        row.error = CompareToTruth(report.result.X, report.result.Z, sim.X_true, sim.Z_true);
      } else {
        row.message = report.result.message;
      }
    }
    if (gaussian && options.cases[c] != NoiseCase::kNone) {
      trial_bounds[k] = BoundOfTrial(sim_options, *sim.problem.noise);
    }
  };

  std::atomic<int> next{0};
  int done = 0;
  std::mutex progress_mutex;
  auto worker = [&] {
    for (int k = next++; k < num_tasks; k = next++) {
      run_task(k);
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(++done, num_tasks);
      }
    }
  };
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, num_tasks);
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();

  if (gaussian) {
    for (int c = 0; c < C; ++c) {
      if (options.cases[c] == NoiseCase::kNone) continue;
      for (int s = 0; s < S; ++s) {
        result.bounds.push_back(AggregateBound(options.cases[c], options.stations[s],
                                               &trial_bounds[(static_cast<size_t>(c) * S + s) * T], T));
      }
    }
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

// Summary of rows [begin, end) of one (case, stations, method).
StudySummary SummarizeRange(const std::vector<StudyRow>& rows, size_t begin, size_t end) {
  StudySummary s;
  s.noise_case = rows[begin].noise_case;
  s.stations = rows[begin].stations;
  s.method = rows[begin].method;
  std::vector<double> seconds;
  for (size_t i = begin; i < end; ++i) {
    if (rows[i].status == Status::kOk) {
      ++s.ok;
      seconds.push_back(rows[i].solve_seconds);
    } else {
      ++s.failed;
    }
  }
  s.median_solve_seconds = Median(seconds);
  for (const Field& f : kFields) {
    std::vector<double> values;
    double sum = 0.0, sum_sq = 0.0;
    for (size_t i = begin; i < end; ++i) {
      if (rows[i].status != Status::kOk) continue;
      const double v = rows[i].error.*f.member;
      values.push_back(v);
      sum += v;
      sum_sq += v * v;
    }
    s.median.*f.member = Median(values);
    s.rms.*f.member = values.empty()                        ? std::nan("")
                      : f.member == &TruthError::paper_error ? sum / values.size()
                                                             : std::sqrt(sum_sq / values.size());
  }
  return s;
}

}  // namespace

std::vector<StudySummary> Summarize(const StudyResult& result) {
  std::vector<StudySummary> summary;
  const size_t T = static_cast<size_t>(result.options.trials);
  for (size_t begin = 0; begin < result.rows.size(); begin += T) {
    summary.push_back(SummarizeRange(result.rows, begin, begin + T));
  }
  return summary;
}

StudyStability MedianStability(const StudyResult& result) {
  StudyStability st;
  const size_t T = static_cast<size_t>(result.options.trials);
  if (T < 2) return st;
  std::vector<double> changes;
  for (size_t begin = 0; begin < result.rows.size(); begin += T) {
    if (result.rows[begin].noise_case == NoiseCase::kNone) continue;
    const StudySummary all = SummarizeRange(result.rows, begin, begin + T);
    const StudySummary half = SummarizeRange(result.rows, begin, begin + T / 2);
    if (half.ok == 0) continue;
    for (const Field& f : kFields) {
      const double m_all = all.median.*f.member, m_half = half.median.*f.member;
      if (!(m_all > 0.0)) continue;
      const double change = std::abs(m_half - m_all) / m_all;
      changes.push_back(change);
      if (change >= st.max_change) {
        st.max_change = change;
        st.max_where = "case " + std::to_string(CaseNumber(all.noise_case)) + ", n = " +
                       std::to_string(all.stations) + ", " + MethodToString(all.method) + ", " +
                       f.name;
      }
    }
  }
  st.compared = static_cast<int>(changes.size());
  if (!changes.empty()) st.median_change = Median(changes);
  return st;
}

std::string StudyResultsCsv(const StudyResult& result) {
  std::string csv =
      "case,stations,method,trial,seed_error,rot_err_x_deg,trans_err_x,rot_err_z_deg,"
      "trans_err_z,solve_seconds,status,data_seed,message\n";
  for (const StudyRow& r : result.rows) {
    csv += std::to_string(CaseNumber(r.noise_case)) + "," + std::to_string(r.stations) + "," +
           MethodToString(r.method) + "," + std::to_string(r.trial) + ",";
    for (const Field& f : kFields) {
      if (r.status == Status::kOk) csv += Num(r.error.*f.member);
      csv += ",";
    }
    csv += Num(r.solve_seconds) + "," + StatusToString(r.status) + "," +
           std::to_string(r.data_seed) + "," + (r.message.empty() ? "" : CsvQuoted(r.message)) +
           "\n";
  }
  return csv;
}

std::string StudySummaryCsv(const std::vector<StudySummary>& summary) {
  std::string csv = "case,stations,method,ok,failed";
  for (const Field& f : kFields) csv += std::string(",median_") + f.name;
  csv += ",median_solve_seconds,mean_seed_error";
  for (const Field& f : kFields) {
    if (f.member != &TruthError::paper_error) csv += std::string(",rms_") + f.name;
  }
  csv += "\n";
  for (const StudySummary& s : summary) {
    csv += std::to_string(CaseNumber(s.noise_case)) + "," + std::to_string(s.stations) + "," +
           MethodToString(s.method) + "," + std::to_string(s.ok) + "," + std::to_string(s.failed);
    for (const Field& f : kFields) csv += "," + Num(s.median.*f.member);
    csv += "," + Num(s.median_solve_seconds);
    for (const Field& f : kFields) csv += "," + Num(s.rms.*f.member);
    csv += "\n";
  }
  return csv;
}

std::string StudyBoundsCsv(const std::vector<StudyBound>& bounds) {
  std::string csv = "case,stations,trials,degenerate";
  for (const Field& f : kFields) csv += std::string(",median_") + f.name;
  csv += ",mean_seed_error";
  for (const Field& f : kFields) {
    if (f.member != &TruthError::paper_error) csv += std::string(",rms_") + f.name;
  }
  csv += "\n";
  for (const StudyBound& b : bounds) {
    csv += std::to_string(CaseNumber(b.noise_case)) + "," + std::to_string(b.stations) + "," +
           std::to_string(b.trials) + "," + std::to_string(b.degenerate);
    for (const Field& f : kFields) csv += "," + Num(b.median.*f.member);
    for (const Field& f : kFields) csv += "," + Num(b.rms.*f.member);
    csv += "\n";
  }
  return csv;
}

namespace {

std::string TableRow(const std::vector<std::string>& cells) {
  std::string row = "|";
  for (const std::string& cell : cells) row += " " + cell + " |";
  return row + "\n";
}

std::string TableHeader(const std::vector<std::string>& cells) {
  return TableRow(cells) + TableRow(std::vector<std::string>(cells.size(), "---"));
}

std::vector<std::string> MetricCells(const TruthError& e) {
  return {Short(e.paper_error), Short(e.rot_err_x_deg), Short(e.trans_err_x),
          Short(e.rot_err_z_deg), Short(e.trans_err_z)};
}

}  // namespace

std::string StudySummaryMarkdown(const StudyResult& result,
                                 const std::vector<StudySummary>& summary) {
  const StudyOptions& o = result.options;
  const bool gaussian = o.distribution == NoiseDistribution::kGaussian;
  auto bound_of = [&](NoiseCase c, int n) -> const StudyBound* {
    for (const StudyBound& b : result.bounds) {
      if (b.noise_case == c && b.stations == n && b.trials > 0) return &b;
    }
    return nullptr;
  };
  auto summary_of = [&](NoiseCase c, int n, Method m) -> const StudySummary& {
    for (const StudySummary& s : summary) {
      if (s.noise_case == c && s.stations == n && s.method == m) return s;
    }
    std::abort();  // the summary of another result: a bug
  };

  std::string md = "# axzb study: the paper's experiment (docs/paper.md section 5)\n\n";
  std::string methods, stations, cases;
  for (Method m : o.methods) methods += std::string(methods.empty() ? "" : ", ") + MethodToString(m);
  for (int n : o.stations) stations += (stations.empty() ? "" : ", ") + std::to_string(n);
  for (NoiseCase c : o.cases) cases += (cases.empty() ? "" : ", ") + std::to_string(CaseNumber(c));
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "- PUMA 560, the paper's X and Z; %s noise, sigma %.4g deg and %.4g mm per axis%s\n",
                NoiseDistributionToString(o.distribution), o.rotation_sigma_deg, o.translation_sigma,
                gaussian ? "" : " (uniform on (-0.5, 0.5) deg and (-1, 1) mm with the defaults)");
  md += buf;
  md += "- cases: " + cases + " (1 none, 2 on A, 3 on B, 4 on A and B)\n";
  md += "- stations: " + stations + "\n";
  md += "- methods: " + methods + "\n";
  std::snprintf(buf, sizeof buf,
                "- %d trials per (case, stations, method), seed %llu; trial t at n stations uses the "
                "data seed DeriveSeed(DeriveSeed(seed, n), t) (column data_seed of results.csv) for "
                "every case and method\n",
                o.trials, static_cast<unsigned long long>(o.seed));
  md += buf;
  std::snprintf(buf, sizeof buf, "- wall time %.1f s for %zu calibrations\n\n", result.wall_seconds,
                result.rows.size());
  md += buf;

  const StudyStability st = MedianStability(result);
  if (st.compared > 0) {
    std::snprintf(buf, sizeof buf,
                  "Stability: the medians over the first %d trials differ from those over all %d by "
                  "%.1f%% (median over %d comparisons of cases 2-4), at most %.1f%% (%s). The "
                  "default number of trials was chosen this way (study.h).\n\n",
                  o.trials / 2, o.trials, 100 * st.median_change, st.compared, 100 * st.max_change,
                  st.max_where.c_str());
    md += buf;
  }
  md +=
      "Medians over the ok trials; `failed` counts the trials whose solve did not return a "
      "solution (status in results.csv), left out of the medians. `paper` is the paper's metric "
      "||X^-X||_F^2 + ||Z^-Z||_F^2 (mm^2, dominated by translation), rotation errors are "
      "geodesic angles in degrees, translation errors in mm, time is the solver call alone.\n";
  if (gaussian) {
    md +=
        "Rows and columns `cramer-rao` give the medians an efficient unbiased estimator would "
        "reach (errors drawn from the Cramer-Rao covariance of each trial's stations, study.h).\n";
  }

  md += "\n## Overview: median of the paper's metric\n";
  for (NoiseCase c : o.cases) {
    md += "\nCase " + std::to_string(CaseNumber(c)) + ": " + CaseTitle(c) + "\n\n";
    std::vector<std::string> header = {"n"};
    for (Method m : o.methods) header.push_back(MethodToString(m));
    if (gaussian && c != NoiseCase::kNone) header.push_back("cramer-rao");
    md += TableHeader(header);
    for (int n : o.stations) {
      std::vector<std::string> cells = {std::to_string(n)};
      for (Method m : o.methods) {
        const StudySummary& s = summary_of(c, n, m);
        cells.push_back(Short(s.median.paper_error) +
                        (s.failed > 0 ? " (" + std::to_string(s.failed) + " failed)" : ""));
      }
      if (gaussian && c != NoiseCase::kNone) {
        const StudyBound* b = bound_of(c, n);
        cells.push_back(b ? Short(b->median.paper_error) : "-");
      }
      md += TableRow(cells);
    }
  }

  for (NoiseCase c : o.cases) {
    md += "\n## Case " + std::to_string(CaseNumber(c)) + ": " + CaseTitle(c) + "\n\n";
    md += TableHeader({"n", "method", "ok", "failed", "paper", "rot X (deg)", "trans X (mm)",
                       "rot Z (deg)", "trans Z (mm)", "time (ms)"});
    for (int n : o.stations) {
      for (Method m : o.methods) {
        const StudySummary& s = summary_of(c, n, m);
        std::vector<std::string> cells = {std::to_string(n), MethodToString(m),
                                          std::to_string(s.ok), std::to_string(s.failed)};
        for (const std::string& v : MetricCells(s.median)) cells.push_back(v);
        cells.push_back(Short(1e3 * s.median_solve_seconds));
        md += TableRow(cells);
      }
      if (const StudyBound* b = gaussian ? bound_of(c, n) : nullptr) {
        std::vector<std::string> cells = {std::to_string(n), "**cramer-rao**",
                                          std::to_string(b->trials), std::to_string(b->degenerate)};
        for (const std::string& v : MetricCells(b->median)) cells.push_back(v);
        cells.push_back("");
        md += TableRow(cells);
      }
    }
    if (!gaussian || c == NoiseCase::kNone) continue;
    md += "\nRatios to the Cramer-Rao bound: the mean of the paper's metric over the bound's mean "
          "(`bound`), and the RMS errors over the RMS bounds.\n\n";
    md += TableHeader({"n", "method", "bound", "paper", "rot X", "trans X", "rot Z", "trans Z"});
    for (int n : o.stations) {
      const StudyBound* b = bound_of(c, n);
      if (!b) continue;
      for (Method m : o.methods) {
        const StudySummary& s = summary_of(c, n, m);
        std::vector<std::string> cells = {std::to_string(n), MethodToString(m),
                                          Short(b->rms.paper_error)};
        for (const Field& f : kFields) cells.push_back(Short(s.rms.*f.member / b->rms.*f.member));
        md += TableRow(cells);
      }
    }
  }
  return md;
}

Check WriteStudyFiles(const StudyResult& result, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Check::Fail(Status::kInvalidInput, "cannot create directory " + dir + ": " + ec.message());
  const std::vector<StudySummary> summary = Summarize(result);
  std::vector<std::pair<std::string, std::string>> files = {
      {"results.csv", StudyResultsCsv(result)},
      {"summary.csv", StudySummaryCsv(summary)},
      {"summary.md", StudySummaryMarkdown(result, summary)},
  };
  const std::string bound_path = (std::filesystem::path(dir) / "bound.csv").string();
  if (result.options.distribution == NoiseDistribution::kGaussian) {
    files.push_back({"bound.csv", StudyBoundsCsv(result.bounds)});
  } else {
    std::filesystem::remove(bound_path, ec);  // a stale bound of an earlier run must not be plotted
  }
  for (const auto& [name, text] : files) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    std::ofstream out(path, std::ios::binary);
    out << text;
    out.close();
    if (!out) return Check::Fail(Status::kInvalidInput, "cannot write " + path);
  }
  return Check::Ok();
}

Check PlotStudy(const std::string& python, const std::string& script, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    return Check::Fail(Status::kInvalidInput, "plot script " + script + " not found");
  }
  const std::vector<std::string> images = {"error_vs_stations.png", "time_vs_stations.png"};
  for (const std::string& image : images) fs::remove(fs::path(dir) / image, ec);

  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return Check::Fail(Status::kInvalidInput, "cannot create a pipe for " + python);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<std::string> args = {python, script, dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) {
    close(pipe_fds[0]);
    return Check::Fail(Status::kInvalidInput, "cannot run " + python + ": " + std::strerror(spawned));
  }
  std::string output;
  char buf[4096];
  for (ssize_t got; (got = read(pipe_fds[0], buf, sizeof buf)) != 0;) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    output.append(buf, static_cast<size_t>(got));
  }
  close(pipe_fds[0]);
  int wait_status = 0;
  while (waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    const std::string how = WIFEXITED(wait_status)
                                ? "exit status " + std::to_string(WEXITSTATUS(wait_status))
                                : "killed by a signal";
    const std::string last = LastLine(output);
    return Check::Fail(Status::kInvalidInput, python + " " + script + " failed (" + how + ")" +
                                                  (last.empty() ? "" : ": " + last));
  }
  for (const std::string& image : images) {
    if (!fs::is_regular_file(fs::path(dir) / image, ec)) {
      return Check::Fail(Status::kInvalidInput, script + " did not write " + image);
    }
  }
  return Check::Ok();
}

}  // namespace axzb
