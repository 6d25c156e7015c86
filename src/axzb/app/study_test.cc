#include "axzb/app/study.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace axzb {
namespace {

StudyOptions Small(std::vector<int> stations, int trials) {
  StudyOptions o;
  o.cases = {NoiseCase::kNone, NoiseCase::kOnA, NoiseCase::kOnBoth};
  o.stations = std::move(stations);
  o.methods = {Method::kKronecker, Method::kKroneckerPaper};
  o.trials = trials;
  o.seed = 11;
  return o;
}

StudyResult RunOk(const StudyOptions& o) {
  StatusOr<StudyResult> r = RunStudy(o);
  EXPECT_TRUE(r.ok()) << r.check.message;
  return r.value;
}

int CountLines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(Study, OneRowPerCaseStationsMethodTrialInOrder) {
  StudyOptions o = Small({4, 7}, 3);
  o.methods = AllMethodsList();
  const StudyResult r = RunOk(o);
  const size_t M = AllMethods().size();
  ASSERT_EQ(r.rows.size(), 3u * 2u * M * 3u);
  size_t i = 0;
  for (NoiseCase c : o.cases)
    for (int n : o.stations)
      for (Method m : o.methods)
        for (int t = 0; t < o.trials; ++t, ++i) {
          EXPECT_EQ(r.rows[i].noise_case, c);
          EXPECT_EQ(r.rows[i].stations, n);
          EXPECT_EQ(r.rows[i].method, m);
          EXPECT_EQ(r.rows[i].trial, t);
        }
  EXPECT_EQ(Summarize(r).size(), 3u * 2u * M);
  const std::string csv = StudyResultsCsv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "case,stations,method,trial,seed_error,rot_err_x_deg,trans_err_x,rot_err_z_deg,"
            "trans_err_z,solve_seconds,status,data_seed,message");
  EXPECT_EQ(CountLines(csv), static_cast<int>(r.rows.size()) + 1);
}

TEST(Study, AllMethodsAndCasesOfOneTrialShareTheData) {
  const StudyResult r = RunOk(Small({5, 8}, 3));
  for (const StudyRow& a : r.rows) {
    for (const StudyRow& b : r.rows) {
      const bool same_trial = a.stations == b.stations && a.trial == b.trial;
      EXPECT_EQ(same_trial, a.data_seed == b.data_seed);
    }
  }
  // Case 1 on the shared stations: exact recovery, so the noise-free data
  // are the true poses of the noisy cases' stations.
  for (const StudyRow& row : r.rows) {
    ASSERT_EQ(row.status, Status::kOk) << row.message;
    if (row.noise_case == NoiseCase::kNone && row.method == Method::kKronecker) {
      EXPECT_LT(row.error.paper_error, 1e-16);
    }
    if (row.noise_case == NoiseCase::kOnBoth) {
      EXPECT_GT(row.error.paper_error, 1e-6);
    }
  }
}

TEST(Study, ResultsDoNotDependOnTheThreadCount) {
  StudyOptions o = Small({3, 6, 12}, 4);
  o.methods = AllMethodsList();  // stochastic and threaded solvers too
  o.distribution = NoiseDistribution::kGaussian;
  o.threads = 1;
  const StudyResult one = RunOk(o);
  o.threads = 3;
  int calls = 0, last_done = 0;
  o.progress = [&](int done, int total) {
    ++calls;
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
    EXPECT_EQ(total, 3 * 3 * 4);
  };
  const StudyResult three = RunOk(o);
  EXPECT_EQ(calls, 3 * 3 * 4);
  ASSERT_EQ(one.rows.size(), three.rows.size());
  for (size_t i = 0; i < one.rows.size(); ++i) {
    const StudyRow &a = one.rows[i], &b = three.rows[i];
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.data_seed, b.data_seed);
    EXPECT_EQ(a.error.paper_error, b.error.paper_error);
    EXPECT_EQ(a.error.rot_err_x_deg, b.error.rot_err_x_deg);
    EXPECT_EQ(a.error.trans_err_z, b.error.trans_err_z);
  }
  ASSERT_EQ(one.bounds.size(), three.bounds.size());
  for (size_t i = 0; i < one.bounds.size(); ++i) {
    EXPECT_EQ(one.bounds[i].rms.paper_error, three.bounds[i].rms.paper_error);
    EXPECT_EQ(one.bounds[i].median.trans_err_x, three.bounds[i].median.trans_err_x);
  }
  // Everything written but the timings is the same.
  auto without_time = [](const std::vector<StudySummary>& s) {
    std::vector<StudySummary> copy = s;
    for (StudySummary& e : copy) e.median_solve_seconds = 0;
    return StudySummaryCsv(copy);
  };
  EXPECT_EQ(without_time(Summarize(one)), without_time(Summarize(three)));
  EXPECT_EQ(StudyBoundsCsv(one.bounds), StudyBoundsCsv(three.bounds));
}

TEST(Study, FailedSolvesAreRecordedCountedAndLeftOutOfMedians) {
  const StudyResult r = RunOk(Small({2, 6}, 3));  // 2 stations: too few pairs
  int failed = 0;
  for (const StudyRow& row : r.rows) {
    if (row.stations == 2) {
      EXPECT_EQ(row.status, Status::kTooFewPairs);
      EXPECT_FALSE(row.message.empty());
      ++failed;
    } else {
      EXPECT_EQ(row.status, Status::kOk) << row.message;
    }
  }
  EXPECT_EQ(failed, 3 * 2 * 3);
  for (const StudySummary& s : Summarize(r)) {
    EXPECT_EQ(s.ok + s.failed, 3);
    if (s.stations == 2) {
      EXPECT_EQ(s.failed, 3);
      EXPECT_TRUE(std::isnan(s.median.paper_error));
    } else {
      EXPECT_EQ(s.failed, 0);
      EXPECT_TRUE(std::isfinite(s.median.paper_error));
    }
  }
  const std::string csv = StudyResultsCsv(r);
  EXPECT_NE(csv.find("1,2,kronecker,0,,,,,,"), std::string::npos) << csv.substr(0, 400);
  EXPECT_NE(csv.find(",too_few_pairs,"), std::string::npos);
  const std::string md = StudySummaryMarkdown(r, Summarize(r));
  EXPECT_NE(md.find("| 2 | kronecker | 0 | 3 | - |"), std::string::npos) << md;
}

TEST(Study, MediansAreOverTheOkTrials) {
  const StudyResult r = RunOk(Small({6}, 5));
  const std::vector<StudySummary> summary = Summarize(r);
  ASSERT_EQ(summary.size(), r.rows.size() / 5);
  for (size_t k = 0; k < summary.size(); ++k) {
    std::vector<double> v;
    for (size_t i = 5 * k; i < 5 * k + 5; ++i) v.push_back(r.rows[i].error.trans_err_x);
    std::sort(v.begin(), v.end());
    EXPECT_EQ(summary[k].median.trans_err_x, v[2]);
    EXPECT_EQ(summary[k].ok, 5);
  }
}

TEST(Study, BoundOnlyWithGaussianNoiseAndNotForTheNoiseFreeCase) {
  StudyOptions o = Small({5, 9}, 2);
  EXPECT_TRUE(RunOk(o).bounds.empty());
  EXPECT_EQ(StudySummaryMarkdown(RunOk(o), Summarize(RunOk(o))).find("cramer-rao"), std::string::npos);
  o.distribution = NoiseDistribution::kGaussian;
  const StudyResult g = RunOk(o);
  ASSERT_EQ(g.bounds.size(), 2u * 2u);  // cases 2 and 4, two station counts
  EXPECT_EQ(g.bounds[0].noise_case, NoiseCase::kOnA);
  EXPECT_EQ(g.bounds[3].noise_case, NoiseCase::kOnBoth);
  for (const StudyBound& b : g.bounds) {
    EXPECT_EQ(b.trials, 2);
    EXPECT_GT(b.rms.paper_error, 0.0);
    EXPECT_GT(b.rms.rot_err_x_deg, 0.0);
    EXPECT_GT(b.median.rot_err_z_deg, 0.0);
    EXPECT_GT(b.rms.trans_err_z, 0.0);
  }
  EXPECT_EQ(CountLines(StudyBoundsCsv(g.bounds)), 5);
  EXPECT_NE(StudySummaryMarkdown(g, Summarize(g)).find("cramer-rao"), std::string::npos);
}

// docs/paper.md section 6: case 2, Gaussian noise of the paper's variance, the
// mean bound on the paper's metric is ~0.29, 0.13, 0.06 at n = 10, 20, 40.
// (Its ~1.33 at n = 5 is not reproduced: 4000 trials give 0.96 here; the
// mean at n = 5 is the one most sensitive to how stations are sampled.)
TEST(Study, BoundMatchesTheReferencePoints) {
  StudyOptions o;
  o.cases = {NoiseCase::kOnA};
  o.stations = {10, 20, 40};
  o.methods = {Method::kKronecker};
  o.trials = 60;
  o.distribution = NoiseDistribution::kGaussian;
  const StudyResult r = RunOk(o);
  ASSERT_EQ(r.bounds.size(), 3u);
  const double expected[] = {0.29, 0.13, 0.06};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(o.stations[k]);
    EXPECT_NEAR(r.bounds[k].rms.paper_error, expected[k], 0.15 * expected[k]);
    // A skewed, chi-square-like metric: the median is below the mean.
    EXPECT_LT(r.bounds[k].median.paper_error, r.bounds[k].rms.paper_error);
    EXPECT_GT(r.bounds[k].median.paper_error, 0.5 * r.bounds[k].rms.paper_error);
  }
}

TEST(Study, StabilityComparesHalfOfTheTrialsWithAll) {
  const StudyResult r = RunOk(Small({6, 10}, 6));
  const StudyStability st = MedianStability(r);
  EXPECT_EQ(st.compared, 2 * 2 * 2 * 5);  // cases 2, 4 x stations x methods x fields
  EXPECT_GE(st.max_change, st.median_change);
  EXPECT_GT(st.max_change, 0.0);
  EXPECT_FALSE(st.max_where.empty());
  EXPECT_EQ(MedianStability(RunOk(Small({6}, 1))).compared, 0);
}

TEST(Study, InvalidOptionsAreRejectedWithAMessage) {
  auto rejects = [](StudyOptions o, const std::string& what) {
    const StatusOr<StudyResult> r = RunStudy(o);
    EXPECT_EQ(r.check.status, Status::kInvalidOptions);
    EXPECT_NE(r.check.message.find(what), std::string::npos) << r.check.message;
  };
  StudyOptions o = Small({5}, 1);
  o.trials = 0;
  rejects(o, "trials");
  o = Small({5, 0}, 1);
  rejects(o, "at least 1");
  o = Small({5, 5}, 1);
  rejects(o, "twice");
  o = Small({5}, 1);
  o.methods.clear();
  rejects(o, "empty");
  o = Small({5}, 1);
  o.cases = {static_cast<NoiseCase>(7)};
  rejects(o, "case 7");
  o = Small({5}, 1);
  o.threads = -1;
  rejects(o, "threads");
  o = Small({5}, 1);
  o.translation_sigma = -1;
  rejects(o, "noise");
}

TEST(Study, WritesItsFilesAndPlotFailuresSayWhy) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("axzb_study_test_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  StudyOptions o = Small({5}, 2);
  o.distribution = NoiseDistribution::kGaussian;
  ASSERT_TRUE(WriteStudyFiles(RunOk(o), (dir / "g").string()).ok());
  for (const char* f : {"results.csv", "summary.csv", "summary.md", "bound.csv"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "g" / f)) << f;
  }
  // A uniform run into the same directory removes the stale bound.
  o.distribution = NoiseDistribution::kUniform;
  ASSERT_TRUE(WriteStudyFiles(RunOk(o), (dir / "g").string()).ok());
  EXPECT_FALSE(std::filesystem::exists(dir / "g" / "bound.csv"));

  const std::string script = (dir / "plot.py").string();
  std::ofstream(script) << "import sys\nprint('working')\nsys.exit('no matplotlib here')\n";
  Check c = PlotStudy("/nonexistent/python3", script, (dir / "g").string());
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.message.find("cannot run /nonexistent/python3"), std::string::npos) << c.message;
  c = PlotStudy("/bin/false", script, (dir / "g").string());
  EXPECT_NE(c.message.find("exit status 1"), std::string::npos) << c.message;
  c = PlotStudy("/usr/bin/python3", script, (dir / "g").string());
  EXPECT_NE(c.message.find(": no matplotlib here"), std::string::npos) << c.message;
  EXPECT_EQ(c.message.find('\n'), std::string::npos);
  c = PlotStudy("/usr/bin/python3", (dir / "missing.py").string(), (dir / "g").string());
  EXPECT_NE(c.message.find("not found"), std::string::npos) << c.message;
  std::ofstream(script) << "print('drew nothing')\n";
  c = PlotStudy("/usr/bin/python3", script, (dir / "g").string());
  EXPECT_NE(c.message.find("did not write error_vs_stations.png"), std::string::npos) << c.message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace axzb
