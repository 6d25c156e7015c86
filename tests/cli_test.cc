// The command line end to end, through the built binary: what docs/formats.md
// promises outside tools.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "axzb/app/pose_json.h"
#include "axzb/candidates/candidates.h"
#include "axzb/core/so3.h"
#include "axzb/simulation/simulator.h"

namespace {

using nlohmann::json;

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

std::string TmpDir() {
  static const std::string dir = [] {
    std::filesystem::create_directories(AXZB_TEST_TMPDIR);
    return std::string(AXZB_TEST_TMPDIR);
  }();
  return dir;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `axzb <args>` through the shell, capturing both streams.
CliRun Axzb(const std::string& args, const std::string& tag) {
  const std::string out = TmpDir() + "/" + tag + ".out", err = TmpDir() + "/" + tag + ".err";
  const std::string cmd = std::string(AXZB_CLI_PATH) + " " + args + " >" + out + " 2>" + err;
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = TmpDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

double MaxAbsDiff(const json& a, const json& b) {
  double d = 0;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(a[r][c].get<double>() - b[r][c].get<double>()));
  return d;
}

bool OneLine(const std::string& s) {
  return !s.empty() && s.find('\n') == s.size() - 1;
}

TEST(Cli, SimulateThenCalibrateRecoversTheTruth) {
  const CliRun sim = Axzb("simulate --case 1 --stations 12 --seed 3", "sim1");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string input = WriteFile("sim1.json", sim.out);
  for (const char* method : {"kronecker", "kronecker-paper"}) {
    const CliRun cal = Axzb("calibrate " + input + " --method " + method, std::string("cal1_") + method);
    ASSERT_EQ(cal.status, 0) << cal.err;
    const json out = json::parse(cal.out), truth = json::parse(sim.out)["truth"];
    EXPECT_EQ(out["method"], method);
    EXPECT_LT(MaxAbsDiff(out["X"], truth["X"]), 1e-9);
    EXPECT_LT(MaxAbsDiff(out["Z"], truth["Z"]), 1e-9);
  }
}

TEST(Cli, NoisyCalibrationIsCloseAndWritesOutputFile) {
  const CliRun sim = Axzb("simulate --case 4 --stations 20 --seed 5 --output " + TmpDir() + "/sim4.json", "sim4");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string out_path = TmpDir() + "/cal4.json";
  const CliRun cal = Axzb("calibrate " + TmpDir() + "/sim4.json --output " + out_path, "cal4");
  ASSERT_EQ(cal.status, 0) << cal.err;
  EXPECT_TRUE(cal.out.empty());
  const json out = json::parse(Slurp(out_path));
  const json truth = json::parse(Slurp(TmpDir() + "/sim4.json"))["truth"];
  EXPECT_LT(MaxAbsDiff(out["Z"], truth["Z"]), 3.0);  // mm
  EXPECT_EQ(out["residuals"]["pairs"].size(), 20u);
  EXPECT_EQ(out["X"][3], json({0, 0, 0, 1}));
}

TEST(Cli, ReadsStandardInput) {
  const CliRun cal = Axzb("simulate --case 2 --stations 8 | " + std::string(AXZB_CLI_PATH) + " calibrate -", "stdin");
  ASSERT_EQ(cal.status, 0) << cal.err;
  EXPECT_TRUE(json::parse(cal.out).contains("Z"));
}

TEST(Cli, SameSeedSameFile) {
  const CliRun a = Axzb("simulate --seed 9 --stations 5", "seed_a");
  const CliRun b = Axzb("simulate --seed 9 --stations 5", "seed_b");
  const CliRun c = Axzb("simulate --seed 10 --stations 5", "seed_c");
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
}

TEST(Cli, UnitsInMetres) {
  const CliRun mm = Axzb("simulate --seed 2 --stations 10", "units_mm");
  const CliRun m = Axzb("simulate --seed 2 --stations 10 --units m", "units_m");
  const std::string pmm = WriteFile("units_mm.json", mm.out), pm = WriteFile("units_m.json", m.out);
  const json xmm = json::parse(Axzb("calibrate " + pmm, "c_mm").out);
  const json xm = json::parse(Axzb("calibrate " + pm, "c_m").out);
  EXPECT_NEAR(xmm["Z"][2][3].get<double>(), 1000.0 * xm["Z"][2][3].get<double>(), 1e-9);
  EXPECT_NEAR(xmm["X"][0][1].get<double>(), xm["X"][0][1].get<double>(), 1e-12);
}

TEST(Cli, RepeatReportsSolveSeconds) {
  const std::string input = WriteFile("rep.json", Axzb("simulate --stations 10", "rep_sim").out);
  const CliRun cal = Axzb("calibrate " + input + " --repeat 7", "rep");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json repeated = json::parse(cal.out);
  EXPECT_GT(repeated["solve_seconds"].get<double>(), 0.0);  // measured
  const json once = json::parse(Axzb("calibrate " + input, "rep_once").out);
  EXPECT_EQ(repeated["X"], once["X"]);  // the repeats change nothing else
  EXPECT_EQ(repeated["Z"], once["Z"]);
}

struct BadCase {
  const char* name;
  std::string input;  // file content
  const char* expected;  // substring of the error
};

TEST(Cli, EveryBadInputGetsAOneLineErrorAndNonZeroExit) {
  const json good = json::parse(Axzb("simulate --stations 6 --seed 4", "bad_src").out);
  auto with = [&](auto edit) {
    json doc = good;
    edit(doc);
    return doc.dump();
  };
  const BadCase cases[] = {
      {"malformed", "{\"pairs\": [", "malformed JSON"},
      {"not_object", "42", "top level"},
      {"no_pairs", "{}", "missing \"pairs\""},
      {"shape", with([](json& d) { d["pairs"][1]["A"][0].erase(0); }), "pairs[1].A"},
      {"not_number", with([](json& d) { d["pairs"][2]["B"][0][0] = nullptr; }), "pairs[2].B[0][0]"},
      {"bottom_row", with([](json& d) { d["pairs"][3]["A"][3][3] = 2; }), "pairs[3].A: bottom row"},
      {"not_rotation", with([](json& d) { d["pairs"][4]["B"][1][1] = 5; }), "pairs[4].B: rotation block"},
      {"too_few", with([](json& d) { while (d["pairs"].size() > 2) d["pairs"].erase(d["pairs"].size() - 1); }), "at least 3 pairs"},
      {"degenerate", with([](json& d) {
         for (auto& p : d["pairs"]) p = d["pairs"][0];
       }), "degenerate"},
      {"bad_noise", with([](json& d) { d["noise"]["A"]["translation"] = -2; }), "noise.A.translation"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteFile(std::string("bad_") + c.name + ".json", c.input);
    const CliRun r = Axzb("calibrate " + path, std::string("bad_") + c.name);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(OneLine(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
}

TEST(Cli, UnreadableFileAndUnknownMethod) {
  CliRun r = Axzb("calibrate /nonexistent/x.json", "unreadable");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("cannot read"), std::string::npos);
  const std::string input = WriteFile("m.json", Axzb("simulate --stations 5", "m_sim").out);
  r = Axzb("calibrate " + input + " --method quantum", "unknown_method");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("unknown method 'quantum'"), std::string::npos);
  EXPECT_NE(r.err.find("kronecker-paper"), std::string::npos);
}

TEST(Cli, UsageErrorsAreOneLine) {
  CliRun r = Axzb("calibrate", "no_input");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  r = Axzb("frobnicate", "no_sub");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  r = Axzb("simulate --case 9", "bad_case");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  r = Axzb("simulate --stations 0", "bad_stations");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
}

TEST(Cli, HelpExplainsTheConvention) {
  const CliRun r = Axzb("--help", "help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("world_from_camera"), std::string::npos);
  EXPECT_NE(r.out.find("calibrate"), std::string::npos);
  const CliRun c = Axzb("calibrate --help", "help_cal");
  EXPECT_EQ(c.status, 0);
  EXPECT_NE(c.out.find("--invert-A"), std::string::npos);
}

TEST(Cli, DemoPrintsErrorsAgainstTheTruth) {
  const CliRun r = Axzb("demo", "demo");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Error against the truth"), std::string::npos);
}

}  // namespace

// axzb study (docs/formats.md): the four files, their columns, one row per
// (case, stations, method, trial).
TEST(Cli, StudyWritesResultsSummaryAndPlots) {
  const std::string dir = TmpDir() + "/study";
  std::filesystem::remove_all(dir);
  const CliRun r = Axzb("study --trials 2 --stations 5,10 --methods kronecker --out " + dir, "study");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = Slurp(dir + "/results.csv");
  EXPECT_EQ(csv.rfind("case,stations,method,trial,seed_error,rot_err_x_deg,trans_err_x,"
                      "rot_err_z_deg,trans_err_z,solve_seconds,status", 0), 0u) << csv.substr(0, 200);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 4 * 2 * 1 * 2);
  EXPECT_NE(csv.find("\n4,10,kronecker,1,"), std::string::npos);
  EXPECT_NE(Slurp(dir + "/summary.md").find("| 10 | kronecker | 2 | 0 |"), std::string::npos);
  for (const char* png : {"/error_vs_stations.png", "/time_vs_stations.png"}) {
    EXPECT_EQ(Slurp(dir + png).substr(1, 3), "PNG") << png;
  }
}

TEST(Cli, StudyBadOptionsGetAOneLineError) {
  const char* bad[][2] = {
      {"--methods kronecker,quantum", "unknown method 'quantum' (known: kronecker, "},
      {"--trials 0", "trials"},
      {"--stations 5,x", "--stations"},
      {"--stations 0", "at least 1"},
      {"--cases 2,5", "case 5"},
      {"--noise cauchy", "unknown noise distribution 'cauchy'"},
      {"--threads -2", "threads"},
  };
  for (const auto& b : bad) {
    SCOPED_TRACE(b[0]);
    const CliRun r = Axzb(std::string("study --out ") + TmpDir() + "/study_bad " + b[0], "study_bad");
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(OneLine(r.err)) << r.err;
    EXPECT_NE(r.err.find(b[1]), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(TmpDir() + "/study_bad/results.csv"));
  }
}

TEST(Cli, StudyWithoutPlotsSaysWhyInOneLine) {
  const std::string dir = TmpDir() + "/study_noplot";
  std::filesystem::remove_all(dir);
  setenv("AXZB_PYTHON", "/nonexistent/python3", 1);
  const CliRun r = Axzb("study --trials 1 --stations 6 --methods kronecker --out " + dir, "study_noplot");
  unsetenv("AXZB_PYTHON");
  EXPECT_EQ(r.status, 3);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("plots not written"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/python3"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/results.csv"));
  EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/summary.md"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/error_vs_stations.png"));

  const CliRun skip = Axzb("study --trials 1 --stations 6 --methods kronecker --no-plots --out " + dir,
                           "study_skip");
  EXPECT_EQ(skip.status, 0) << skip.err;
  EXPECT_TRUE(skip.err.empty()) << skip.err;
}

namespace {

TEST(Cli, DefaultMethodIsMlWithUncertainty) {
  const CliRun sim = Axzb("simulate --case 4 --stations 15 --seed 8", "ml_sim");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string input = WriteFile("ml_sim.json", sim.out);
  const CliRun cal = Axzb("calibrate " + input, "ml_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  EXPECT_EQ(out["method"], "ml");
  ASSERT_TRUE(out.contains("uncertainty"));
  const json& u = out["uncertainty"];
  for (const char* t : {"X", "Z"}) {
    EXPECT_GT(u[t]["rotation_deg"].get<double>(), 0.0);
    EXPECT_GT(u[t]["translation"].get<double>(), 0.0);
  }
  ASSERT_EQ(u["covariance"].size(), 12u);
  ASSERT_EQ(u["covariance"][0].size(), 12u);
  // rotation_deg is sqrt(trace) of the w_X block, in degrees.
  double trace = 0.0;
  for (int k = 0; k < 3; ++k) trace += u["covariance"][k][k].get<double>();
  EXPECT_NEAR(u["X"]["rotation_deg"].get<double>(), std::sqrt(trace) * 180.0 / M_PI, 1e-9);
}

TEST(Cli, MlWithoutNoiseModelWarnsOnStderr) {
  json doc = json::parse(Axzb("simulate --case 2 --stations 12 --seed 8", "nomodel_sim").out);
  doc.erase("noise");
  const std::string input = WriteFile("nomodel.json", doc.dump());
  const CliRun cal = Axzb("calibrate " + input, "nomodel_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  EXPECT_NE(cal.err.find("warning: no noise model given"), std::string::npos) << cal.err;
  EXPECT_EQ(json::parse(cal.out)["warnings"].size(), 1u);
}

}  // namespace

namespace {

TEST(Cli, RobustFlagsTheOutliersAndPlainWarnsAboutThem) {
  const CliRun sim = Axzb("simulate --case 4 --stations 20 --seed 4 --outliers 0.2", "rob_sim");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json truth = json::parse(sim.out)["truth"];
  ASSERT_EQ(truth["outliers"].size(), 20u);
  const std::string input = WriteFile("rob_sim.json", sim.out);

  const CliRun robust = Axzb("calibrate " + input + " --robust", "rob_cal");
  ASSERT_EQ(robust.status, 0) << robust.err;
  const json out = json::parse(robust.out);
  ASSERT_EQ(out["inliers"].size(), 20u);
  int outliers = 0;
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(out["inliers"][i].get<bool>(), !truth["outliers"][i].get<bool>()) << "pair " << i;
    outliers += truth["outliers"][i].get<bool>();
  }
  EXPECT_EQ(outliers, 4);
  EXPECT_NE(robust.err.find("4 of 20 pairs judged outliers"), std::string::npos) << robust.err;
  EXPECT_LT(MaxAbsDiff(out["Z"], truth["Z"]), 3.0);  // mm

  // Without --robust the outliers pull the fit, and the diagnostics say so.
  const CliRun plain = Axzb("calibrate " + input, "rob_plain");
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_FALSE(json::parse(plain.out).contains("inliers"));
  EXPECT_NE(plain.err.find("residual"), std::string::npos) << plain.err;
}

TEST(Cli, DiagnosticsAreInTheOutput) {
  const std::string input = WriteFile("diag.json", Axzb("simulate --stations 12 --seed 6", "diag_sim").out);
  const CliRun cal = Axzb("calibrate " + input + " --method kronecker", "diag_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json d = json::parse(cal.out)["diagnostics"];
  EXPECT_EQ(d["num_pairs"], 12);
  EXPECT_GT(d["max_relative_rotation_deg"].get<double>(), 5.0);
  EXPECT_GT(d["axis_spread_deg"].get<double>(), 0.0);
  EXPECT_EQ(d["whitened_residuals"].size(), 12u);
  EXPECT_TRUE(cal.err.empty()) << cal.err;
}

// The same input gives the same output, bit for bit (solve_seconds aside),
// for the default method, the robust path and the seeded swarm.
TEST(Cli, CalibrateIsDeterministic) {
  const std::string input =
      WriteFile("det.json", Axzb("simulate --stations 15 --seed 2 --outliers 0.2", "det_sim").out);
  for (const char* options : {"", "--robust", "--method mpso"}) {
    SCOPED_TRACE(options);
    const CliRun a = Axzb("calibrate " + input + " " + options, "det_a");
    const CliRun b = Axzb("calibrate " + input + " " + options, "det_b");
    ASSERT_EQ(a.status, 0) << a.err;
    json ja = json::parse(a.out), jb = json::parse(b.out);
    ja.erase("solve_seconds");
    jb.erase("solve_seconds");
    EXPECT_EQ(ja.dump(), jb.dump());
    EXPECT_EQ(a.err, b.err);
  }
}

TEST(Cli, SimulateRejectsABadOutlierFraction) {
  const CliRun r = Axzb("simulate --outliers 1.5", "bad_outliers");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  EXPECT_NE(r.err.find("--outliers"), std::string::npos) << r.err;
}

}  // namespace

// calibrate-images on a rendered data set (simulate-images): the JSON of
// docs/formats.md, X and Z near the truth, the report's pictures.
TEST(Cli, CalibrateImagesEndToEnd) {
  const std::string dir = TmpDir() + "/images_eih";
  std::filesystem::remove_all(dir);
  const CliRun sim = Axzb("simulate-images " + dir + " --stations 8 --seed 3", "simimg");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json manifest = json::parse(Slurp(dir + "/manifest.json"));
  ASSERT_EQ(manifest["stations"].size(), 8u);
  const CliRun cal = Axzb("calibrate-images " + dir + "/manifest.json --holdout 2 --report " + dir +
                              "/report",
                          "calimg");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  EXPECT_EQ(out["setup"], "eye-in-hand");
  EXPECT_LT(MaxAbsDiff(out["X"], manifest["truth"]["X"]), 0.1);  // rotation entries and mm
  EXPECT_LT(MaxAbsDiff(out["Z"], manifest["truth"]["Z"]), 1.0);
  EXPECT_EQ(out["camera"]["image_size"], json::array({640, 480}));
  EXPECT_LT(out["reprojection_rms_px"].get<double>(), 0.5);
  ASSERT_EQ(out["stations"].size(), 8u);
  for (const json& s : out["stations"]) {
    EXPECT_TRUE(s["detected"].get<bool>() && s["used"].get<bool>()) << s.dump();
    EXPECT_TRUE(s["image"].is_string());
    EXPECT_TRUE(s["reprojection_rms_px"].is_number());
  }
  EXPECT_TRUE(out["uncertainty"]["covariance"].is_array());
  EXPECT_TRUE(out["holdout"]["rms_px"].is_number());
  for (const char* f : {"summary.md", "errors.png", "residuals.png", "images/000_000.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/report/" + f)) << f;
  }
}

// Without a camera in the manifest the data choose what to refine
// (--intrinsics auto), the output and the report say what and why; the
// explicit choices override; stations that do not determine X and Z are a
// one-line error naming the undetermined part.
TEST(Cli, CalibrateImagesChoosesWhatToRefineAndRefusesUndeterminedSets) {
  const std::string dir = TmpDir() + "/images_auto";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(Axzb("simulate-images " + dir + " --stations 8 --seed 4 --no-camera", "simauto").status, 0);
  const std::string manifest = dir + "/manifest.json";
  const CliRun cal = Axzb("calibrate-images " + manifest + " --report " + dir + "/report", "calauto");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  EXPECT_EQ(out["intrinsics"]["chosen_by"], "cross-validation");
  ASSERT_EQ(out["intrinsics"]["candidates"].size(), 3u);
  for (const json& c : out["intrinsics"]["candidates"]) EXPECT_TRUE(c["holdout_rms_px"].is_number()) << c.dump();
  EXPECT_TRUE(out["starts"].is_array());
  EXPECT_TRUE(out["pnp_median_rms_px"].is_number());
  const std::string summary = Slurp(dir + "/report/summary.md");
  EXPECT_NE(summary.find("chosen by the data"), std::string::npos);
  EXPECT_NE(summary.find("PnP fits each image alone"), std::string::npos);
  EXPECT_NE(summary.find(" deg and "), std::string::npos);

  const CliRun held = Axzb("calibrate-images " + manifest + " --intrinsics hold", "calhold");
  ASSERT_EQ(held.status, 0) << held.err;
  EXPECT_EQ(json::parse(held.out)["intrinsics"]["refinement"], "hold");
  EXPECT_EQ(json::parse(held.out)["intrinsics"]["chosen_by"], "option");
  const CliRun bad = Axzb("calibrate-images " + manifest + " --intrinsics magic", "calmagic");
  EXPECT_NE(bad.status, 0);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("unknown intrinsics choice 'magic'"), std::string::npos) << bad.err;
  const CliRun both = Axzb("calibrate-images " + manifest + " --intrinsics hold --fix-camera", "calboth");
  EXPECT_NE(both.status, 0);
  EXPECT_NE(both.err.find("--intrinsics hold and --fix-camera"), std::string::npos) << both.err;

  // The robot only translated between the stations: one flange orientation.
  json m = json::parse(Slurp(manifest));
  for (json& station : m["stations"]) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) station["robot"][r][c] = m["stations"][0]["robot"][r][c];
    }
  }
  WriteFile("images_auto/translations.json", m.dump());
  const CliRun refused = Axzb("calibrate-images " + dir + "/translations.json", "caltrans");
  EXPECT_NE(refused.status, 0);
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_NE(refused.err.find("the translation of X"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("is not determined"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("1 distinct flange orientation"), std::string::npos) << refused.err;
}

// Bad input per docs/formats.md: a one-line error naming the file or station
// and a non-zero exit; a target not found in one image is no error.
TEST(Cli, CalibrateImagesBadInputNamesTheFileOrStation) {
  const std::string dir = TmpDir() + "/images_bad";
  std::filesystem::remove_all(dir);
  ASSERT_EQ(Axzb("simulate-images " + dir + " --stations 4 --seed 5", "simbad").status, 0);
  const std::string manifest = dir + "/manifest.json";
  const std::string original = Slurp(manifest);
  const auto expect_error = [&](const std::string& args, const std::string& tag, const std::string& needle) {
    const CliRun r = Axzb(args, tag);
    EXPECT_NE(r.status, 0) << tag;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << tag << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << tag << ": " << r.err;
  };
  expect_error("calibrate-images " + dir + "/none.json", "no_manifest", "none.json");
  WriteFile("images_bad/broken.json", "{\"setup\": ");
  expect_error("calibrate-images " + dir + "/broken.json", "broken_manifest", "broken.json");
  json m = json::parse(original);
  m["target"]["type"] = "hexagons";
  WriteFile("images_bad/unknown.json", m.dump());
  expect_error("calibrate-images " + dir + "/unknown.json", "unknown_target", "hexagons");
  m = json::parse(original);
  m["stations"][1]["image"] = "images/missing.png";
  WriteFile("images_bad/missing.json", m.dump());
  expect_error("calibrate-images " + dir + "/missing.json", "missing_image", "missing.png");
  WriteFile("images_bad/images/garbage.png", "not a png");
  m["stations"][1]["image"] = "images/garbage.png";
  WriteFile("images_bad/garbage.json", m.dump());
  expect_error("calibrate-images " + dir + "/garbage.json", "unreadable_image", "garbage.png");
  const cv::Mat small(100, 100, CV_8UC1, cv::Scalar(128));
  cv::imwrite(dir + "/images/small.png", small);
  m["stations"][1]["image"] = "images/small.png";
  WriteFile("images_bad/sizes.json", m.dump());
  expect_error("calibrate-images " + dir + "/sizes.json", "different_sizes", "stations[1]");
  // Two blank images of four: found in only 2, an error; one blank: skipped.
  cv::imwrite(dir + "/images/blank.png", cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  m = json::parse(original);
  m["stations"][0]["image"] = "images/blank.png";
  WriteFile("images_bad/one_blank.json", m.dump());
  const CliRun one = Axzb("calibrate-images " + dir + "/one_blank.json", "one_blank");
  if (one.status == 0) {
    EXPECT_FALSE(json::parse(one.out)["stations"][0]["detected"].get<bool>());
  } else {
    EXPECT_NE(one.err.find("found in only"), std::string::npos) << one.err;  // 3 needed of 3 left
  }
  m["stations"][1]["image"] = "images/blank.png";
  WriteFile("images_bad/two_blank.json", m.dump());
  expect_error("calibrate-images " + dir + "/two_blank.json", "two_blank", "found in only");
}

namespace {

// ---------------------------------------------------------------- plan ---

json Matrix(const axzb::Rigid3& t) {
  json rows = json::array();
  const Eigen::Matrix4d m = t.ToMatrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

json PlanInput(int candidates) {
  const json sim = json::parse(Axzb("simulate --stations " + std::to_string(candidates) + " --seed 8",
                                    "plan_sim" + std::to_string(candidates)).out);
  json in;
  in["X"] = sim["truth"]["X"];
  in["Z"] = sim["truth"]["Z"];
  in["noise"] = sim["noise"];
  in["candidates"] = json::array();
  for (const json& p : sim["pairs"]) in["candidates"].push_back(p["B"]);
  return in;
}

TEST(Cli, PlanChoosesStationsWithExpectedErrors) {
  const json in = PlanInput(300);
  const std::string path = WriteFile("plan_in.json", in.dump());
  const std::string out_path = TmpDir() + "/plan_out.json";
  const CliRun r = Axzb("plan " + path + " --count 6 --output " + out_path, "plan");
  ASSERT_EQ(r.status, 0) << r.err;
  const json out = json::parse(Slurp(out_path));
  ASSERT_EQ(out["stations"].size(), 6u);
  double last = 1e300;
  for (const json& s : out["stations"]) {
    const int i = s["index"].get<int>();
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 300);
    EXPECT_LT(MaxAbsDiff(s["robot"], in["candidates"][i]), 1e-9);
    if (s["expected"].is_null()) continue;
    const double t = s["expected"]["X"]["translation"].get<double>();
    EXPECT_LE(t, last * (1 + 1e-9));
    last = t;
    EXPECT_GT(s["expected"]["Z"]["rotation_deg"].get<double>(), 0.0);
  }
  EXPECT_LT(last, 1e300);  // determined by the last station
  // D-optimal, the path order and a built-in robot's samples.
  CliRun d = Axzb("plan " + path + " --count 6 --criterion d --order-path", "plan_d");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_EQ(json::parse(d.out)["criterion"], "d");
  d = Axzb("plan " + path + " --count 5 --robot ur5 --samples 400 --seed 3", "plan_ur5");
  ASSERT_EQ(d.status, 0) << d.err;
  const json ur5 = json::parse(d.out);
  EXPECT_EQ(ur5["candidates"]["total"], 400);
  EXPECT_EQ(ur5["stations"][0]["joints_deg"].size(), 6u);
  // With pairs already measured the first station is already determined.
  json with_pairs = in;
  const json sim = json::parse(Axzb("simulate --stations 5 --seed 9", "plan_pairs").out);
  with_pairs["pairs"] = sim["pairs"];
  d = Axzb("plan " + WriteFile("plan_pairs.json", with_pairs.dump()) + " --count 2", "plan_p");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_FALSE(json::parse(d.out)["stations"][0]["expected"].is_null());
}

TEST(Cli, PlanKeepsOnlyCandidatesThatSeeTheTarget) {
  json in = PlanInput(10);
  const axzb::Rigid3 X = axzb::PaperX(), Z = axzb::PaperZ();
  in["X"] = Matrix(X);
  in["Z"] = Matrix(Z);
  in["setup"] = "eye-in-hand";
  in["target"] = {{"type", "chessboard"}, {"cols", 9}, {"rows", 6}, {"square", 25.0}};
  in["camera"] = {{"K", {{1400, 0, 640}, {0, 1400, 512}, {0, 0, 1}}},
                  {"dist", json::array()},
                  {"image_size", {1280, 1024}}};
  axzb::Target target;
  target.cols = 9;
  target.rows = 6;
  target.square = 25.0;
  const std::vector<axzb::Rigid3> views =
      axzb::FlangePosesForViews(axzb::CameraSetup::kEyeInHand, target, X, Z, 40, 5);
  in["candidates"] = json::array();
  for (const axzb::Rigid3& B : views) in["candidates"].push_back(Matrix(B));
  // Ten poses from which the camera looks away from the target.
  const axzb::Rigid3 away(axzb::ExpSO3(Eigen::Vector3d(0.0, 2.5, 0.0)), Eigen::Vector3d::Zero());
  for (int i = 0; i < 10; ++i) in["candidates"].push_back(Matrix(views[i] * away));
  const CliRun r = Axzb("plan " + WriteFile("plan_view.json", in.dump()) + " --count 8", "plan_view");
  ASSERT_EQ(r.status, 0) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["candidates"]["total"], 50);
  EXPECT_EQ(out["candidates"]["usable"], 40);
  for (const json& s : out["stations"]) EXPECT_LT(s["index"].get<int>(), 40);
}

TEST(Cli, PlanBadInputGetsAOneLineErrorNamingTheKey) {
  const json good = PlanInput(20);
  auto with = [&](auto edit) {
    json doc = good;
    edit(doc);
    return doc.dump();
  };
  const BadCase cases[] = {
      {"malformed", "{\"X\": [", "malformed JSON"},
      {"no_x", with([](json& d) { d.erase("X"); }), "X: missing"},
      {"bad_z", with([](json& d) { d["Z"][1][1] = 7.0; }), "Z"},
      {"no_noise", with([](json& d) { d.erase("noise"); }), "noise: missing"},
      {"zero_noise", with([](json& d) {
         d["noise"] = {{"A", {{"rotation_deg", 0}, {"translation", 0}}}};
       }), "noise"},
      {"bad_candidate", with([](json& d) { d["candidates"][3][3][3] = 2; }), "candidates[3]"},
      {"no_candidates", with([](json& d) { d.erase("candidates"); }), "candidates: missing"},
      {"few_candidates", with([](json& d) { d["count"] = 30; }), "fewer than the 30"},
      {"bad_robot", with([](json& d) { d["robot"] = "r2d2"; }), "r2d2"},
      {"bad_pairs", with([](json& d) { d["pairs"] = {{{"A", d["X"]}}}; }), "pairs[0]"},
      {"setup_without_camera", with([](json& d) { d["setup"] = "eye-in-hand"; }), "camera: missing"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = WriteFile(std::string("plan_bad_") + c.name + ".json", c.input);
    const CliRun r = Axzb("plan " + path, std::string("plan_bad_") + c.name);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(OneLine(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  }
  const std::string path = WriteFile("plan_ok.json", good.dump());
  CliRun r = Axzb("plan " + path + " --criterion e", "plan_bad_criterion");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
  r = Axzb("plan /nonexistent/plan.json", "plan_unreadable");
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(OneLine(r.err)) << r.err;
}

// --------------------------------------------------------------- check ---

std::string ChangedData(const axzb::Rigid3& X, const axzb::Rigid3& Z, uint64_t seed) {
  axzb::SimulationOptions o;
  o.seed = seed;
  o.num_stations = 10;
  o.X = X;
  o.Z = Z;
  return axzb::SimulationToJson(axzb::Simulate(o), o);
}

TEST(Cli, CheckSaysConsistentOrNoLongerHolds) {
  const CliRun sim = Axzb("simulate --stations 20 --seed 21", "check_sim");
  ASSERT_EQ(sim.status, 0);
  const CliRun cal = Axzb("calibrate " + WriteFile("check_cal_in.json", sim.out), "check_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const std::string calibration = WriteFile("check_cal.json", cal.out);
  const axzb::Rigid3 X = axzb::PaperX(), Z = axzb::PaperZ();
  CliRun r = Axzb("check " + calibration + " " + WriteFile("check_same.json", ChangedData(X, Z, 22)),
                  "check_same");
  EXPECT_EQ(r.status, 0) << r.err;
  json out = json::parse(r.out);
  EXPECT_TRUE(out["consistent"].get<bool>());
  EXPECT_EQ(out["stations"].size(), 10u);
  EXPECT_EQ(out["verdict"].get<std::string>().rfind("consistent", 0), 0u);
  // The camera mount moved by 2 deg.
  const axzb::Rigid3 moved(X.rotation * axzb::ExpSO3(Eigen::Vector3d(0.0, 2.0 * axzb::kRadPerDeg, 0.0)),
                           X.translation);
  const std::string out_path = TmpDir() + "/check_moved_out.json";
  r = Axzb("check " + calibration + " " + WriteFile("check_moved.json", ChangedData(moved, Z, 23)) +
               " --output " + out_path,
           "check_moved");
  EXPECT_EQ(r.status, 3) << r.err;
  out = json::parse(Slurp(out_path));
  EXPECT_FALSE(out["consistent"].get<bool>());
  EXPECT_TRUE(out["X"]["changed"].get<bool>());
  EXPECT_NEAR(out["X"]["rotation_deg"].get<double>(), 2.0, 0.5);
  EXPECT_NE(out["verdict"].get<std::string>().find("X (the hand-eye"), std::string::npos);
  EXPECT_NE(r.err.find("no longer holds"), std::string::npos) << r.err;
  // Z moved by 5 mm.
  const axzb::Rigid3 shifted(Z.rotation, Z.translation + Eigen::Vector3d(3.0, 4.0, 0.0));
  r = Axzb("check " + calibration + " " + WriteFile("check_shifted.json", ChangedData(X, shifted, 24)),
           "check_shifted");
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_TRUE(json::parse(r.out)["Z"]["changed"].get<bool>());
}

TEST(Cli, CheckBadInputIsAnErrorNamingTheFile) {
  const CliRun sim = Axzb("simulate --stations 12 --seed 31", "checkbad_sim");
  const CliRun cal = Axzb("calibrate " + WriteFile("checkbad_in.json", sim.out), "checkbad_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const std::string calibration = WriteFile("checkbad_cal.json", cal.out);
  const std::string data = WriteFile("checkbad_data.json", sim.out);
  const auto expect_error = [&](const std::string& args, const std::string& tag, const std::string& needle) {
    const CliRun r = Axzb(args, tag);
    EXPECT_NE(r.status, 0) << tag;
    EXPECT_NE(r.status, 3) << tag;
    EXPECT_TRUE(OneLine(r.err)) << tag << ": " << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << tag << ": " << r.err;
  };
  expect_error("check /nonexistent/cal.json " + data, "checkbad_nocal", "cal.json");
  expect_error("check " + calibration + " /nonexistent/d.json", "checkbad_nodata", "d.json");
  const std::string broken = WriteFile("checkbad_broken.json", "{\"X\": ");
  expect_error("check " + broken + " " + data, "checkbad_broken", "checkbad_broken.json");
  json c = json::parse(cal.out);
  c.erase("Z");
  expect_error("check " + WriteFile("checkbad_noz.json", c.dump()) + " " + data, "checkbad_noz",
               "Z: missing");
  c = json::parse(cal.out);
  c["uncertainty"]["covariance"][2][5] = "x";
  expect_error("check " + WriteFile("checkbad_cov.json", c.dump()) + " " + data, "checkbad_cov",
               "uncertainty.covariance[2][5]");
  json d = json::parse(sim.out);
  d["pairs"][4]["B"][1][1] = 5;
  expect_error("check " + calibration + " " + WriteFile("checkbad_pair.json", d.dump()), "checkbad_pair",
               "pairs[4].B");
  // No noise model anywhere.
  c = json::parse(cal.out);
  c["diagnostics"].erase("noise");
  d = json::parse(sim.out);
  d.erase("noise");
  expect_error("check " + WriteFile("checkbad_nonoise.json", c.dump()) + " " +
                   WriteFile("checkbad_nonoise_data.json", d.dump()),
               "checkbad_nonoise", "noise: missing");
}

}  // namespace

namespace {

TEST(Cli, UpdateAddsStationsLikeABatchCalibration) {
  const json sim = json::parse(Axzb("simulate --stations 30 --seed 41", "update_sim").out);
  json first = sim, later = sim, all = sim;
  first["pairs"] = json::array();
  later["pairs"] = json::array();
  for (size_t i = 0; i < sim["pairs"].size(); ++i) (i < 20 ? first : later)["pairs"].push_back(sim["pairs"][i]);
  const CliRun cal = Axzb("calibrate " + WriteFile("update_first.json", first.dump()), "update_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const std::string calibration = WriteFile("update_cal.json", cal.out);
  const CliRun up = Axzb("update " + calibration + " " + WriteFile("update_later.json", later.dump()),
                         "update");
  ASSERT_EQ(up.status, 0) << up.err;
  const json updated = json::parse(up.out);
  const CliRun batch = Axzb("calibrate " + WriteFile("update_all.json", all.dump()), "update_batch");
  ASSERT_EQ(batch.status, 0) << batch.err;
  const json b = json::parse(batch.out);
  EXPECT_EQ(updated["stations_added"], 10);
  // The update agrees with the batch ml solve far within its uncertainty.
  const double sigma_t = b["uncertainty"]["X"]["translation"].get<double>();
  for (const char* key : {"X", "Z"}) EXPECT_LT(MaxAbsDiff(updated[key], b[key]), 0.2 * sigma_t) << key;
  EXPECT_LT(updated["uncertainty"]["X"]["translation"].get<double>(),
            json::parse(cal.out)["uncertainty"]["X"]["translation"].get<double>());
  // Its output is a calibration again: check and update read it.
  const std::string updated_path = WriteFile("update_out.json", up.out);
  const CliRun check = Axzb("check " + updated_path + " " + WriteFile("update_new.json", Axzb("simulate --stations 10 --seed 42", "update_sim2").out), "update_check");
  EXPECT_EQ(check.status, 0) << check.err;
  // Errors: no covariance, bad pairs.
  json c = json::parse(cal.out);
  c.erase("uncertainty");
  const CliRun bad = Axzb("update " + WriteFile("update_nocov.json", c.dump()) + " " + WriteFile("update_later2.json", later.dump()), "update_bad");
  EXPECT_NE(bad.status, 0);
  EXPECT_TRUE(OneLine(bad.err)) << bad.err;
  EXPECT_NE(bad.err.find("uncertainty.covariance: missing"), std::string::npos) << bad.err;
}

}  // namespace

// --certify adds docs/formats.md's "certificate": the shape, a bound below the
// objective, a proper X and Z, certified only within the relative gap.
TEST(Cli, CertifyAddsTheCertificate) {
  const CliRun sim = Axzb("simulate --case 4 --stations 5 --seed 3 --noise gaussian --rotation-sigma-deg 10",
                          "certify_sim");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string input = WriteFile("certify_sim.json", sim.out);
  EXPECT_FALSE(json::parse(Axzb("calibrate " + input, "certify_plain").out).contains("certificate"));
  for (const char* method : {"ml", "kronecker", "shah"}) {
    const CliRun cal = Axzb("calibrate " + input + " --certify --method " + method, std::string("certify_") + method);
    ASSERT_EQ(cal.status, 0) << cal.err;
    const json out = json::parse(cal.out);
    ASSERT_TRUE(out.contains("certificate")) << method;
    const json& c = out["certificate"];
    ASSERT_TRUE(c["certified"].is_boolean());
    ASSERT_TRUE(c["objective"].is_number() && c["lower_bound"].is_number() && c["seconds"].is_number());
    const double objective = c["objective"], bound = c["lower_bound"];
    EXPECT_LE(bound, objective + 1e-6 * std::max(1.0, std::abs(objective)));
    EXPECT_GE(c["seconds"].get<double>(), 0.0);
    EXPECT_TRUE(c["certified"].get<bool>()) << method << ": " << c.dump();  // tight on this instance
    for (const char* t : {"X", "Z"}) {
      ASSERT_EQ(c[t].size(), 4u);
      Eigen::Matrix4d m;
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) m(r, k) = c[t][r][k].get<double>();
      const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
      EXPECT_EQ(m.row(3), Eigen::RowVector4d(0, 0, 0, 1));
    }
  }
  // Every method certifies the same global minimum of C.
  const json a = json::parse(Slurp(TmpDir() + "/certify_ml.out"))["certificate"];
  const json b = json::parse(Slurp(TmpDir() + "/certify_shah.out"))["certificate"];
  EXPECT_NEAR(a["objective"].get<double>(), b["objective"].get<double>(),
              1e-6 * std::max(1.0, a["objective"].get<double>()));
}

// Bad input, and a method without a solution, still fail in one line.
TEST(Cli, CertifyWithBadInputOrNoSolutionFailsInOneLine) {
  const json good = json::parse(Axzb("simulate --stations 6 --seed 4", "certify_bad_src").out);
  json degenerate = good;
  for (auto& p : degenerate["pairs"]) p = degenerate["pairs"][0];
  json too_few = good;
  while (too_few["pairs"].size() > 2) too_few["pairs"].erase(too_few["pairs"].size() - 1);
  json not_rotation = good;
  not_rotation["pairs"][4]["B"][1][1] = 5;
  const std::pair<json, const char*> cases[] = {
      {degenerate, "degenerate"}, {too_few, "at least 3 pairs"}, {not_rotation, "pairs[4].B"}};
  int k = 0;
  for (const auto& [doc, expected] : cases) {
    for (const char* method : {"ml", "kronecker", "mpso"}) {
      const std::string tag = "certify_bad_" + std::to_string(k++);
      const CliRun r = Axzb("calibrate " + WriteFile(tag + ".json", doc.dump()) + " --certify --method " + method, tag);
      EXPECT_NE(r.status, 0) << method;
      EXPECT_TRUE(r.out.empty()) << r.out;
      EXPECT_TRUE(OneLine(r.err)) << r.err;
      EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    }
  }
}

// ------------------------------------------ several cameras and targets ---

namespace {

// Writes the labelled pairs of `doc` (a simulated eye-to-hand cell: x labels
// tag_T, z labels cam_C) as a folder of tag_T_cam_C_{A,B}.csv files, rows
// w,x,y,z,px,py,pz.
std::string WriteCsvFolder(const std::string& name, const json& doc) {
  const std::string dir = TmpDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto row = [](const json& m) {
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = m[r][c].get<double>();
    const Eigen::Quaterniond q(R);
    char line[256];
    std::snprintf(line, sizeof(line), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", q.w(), q.x(), q.y(), q.z(),
                  m[0][3].get<double>(), m[1][3].get<double>(), m[2][3].get<double>());
    return std::string(line);
  };
  std::map<std::string, std::pair<std::string, std::string>> files;
  for (const json& p : doc["pairs"]) {
    auto& f = files[p["x"].get<std::string>() + "_" + p["z"].get<std::string>()];
    f.first += row(p["A"]);
    f.second += row(p["B"]);
  }
  for (const auto& [stem, text] : files) {
    std::ofstream(dir + "/" + stem + "_A.csv") << "w,x,y,z,px,py,pz\n" << text.first;
    std::ofstream(dir + "/" + stem + "_B.csv") << "w,x,y,z,px,py,pz\n" << text.second;
  }
  return dir;
}

// The labels of an object's keys, sorted.
std::vector<std::string> Keys(const json& object) {
  std::vector<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.push_back(key);
  return keys;
}

TEST(Cli, SimulateACellThenCalibrateKeysEveryUnknownByLabel) {
  for (const char* setup : {"eye-to-hand", "eye-in-hand"}) {
    const std::string tag = std::string("cell_exact_") + setup;
    const CliRun sim =
        Axzb(std::string("simulate --cameras 3 --targets 4 --stations 20 --case 1 --seed 4 --setup ") + setup, tag);
    ASSERT_EQ(sim.status, 0) << sim.err;
    const json doc = json::parse(sim.out);
    for (const json& p : doc["pairs"]) {
      ASSERT_TRUE(p["x"].is_string());
      ASSERT_TRUE(p["z"].is_string());
    }
    const bool to_hand = std::string(setup) == "eye-to-hand";
    const std::vector<std::string> tags = {"tag_0", "tag_1", "tag_2", "tag_3"}, cams = {"cam_0", "cam_1", "cam_2"};
    EXPECT_EQ(Keys(doc["truth"]["X"]), to_hand ? tags : cams);
    EXPECT_EQ(Keys(doc["truth"]["Z"]), to_hand ? cams : tags);

    const CliRun cal = Axzb("calibrate " + WriteFile(tag + ".json", sim.out), tag + "_cal");
    ASSERT_EQ(cal.status, 0) << cal.err;
    const json out = json::parse(cal.out);
    EXPECT_EQ(out["method"], "ml");
    for (const char* side : {"X", "Z"}) {
      ASSERT_TRUE(out[side].is_object()) << out[side];
      EXPECT_EQ(Keys(out[side]), Keys(doc["truth"][side]));
      EXPECT_EQ(Keys(out["uncertainty"][side]), Keys(doc["truth"][side]));
      for (const auto& [label, truth] : doc["truth"][side].items()) {
        EXPECT_LT(MaxAbsDiff(out[side][label], truth), 1e-6) << side << " " << label;
        EXPECT_EQ(out[side][label][3], json({0, 0, 0, 1}));
      }
    }
    EXPECT_EQ(out["uncertainty"]["covariance"].size(), 6u * 7u);
    EXPECT_EQ(out["graph"]["components"].size(), 1u);
  }
}

TEST(Cli, ACellsErrorsAreWithinItsPerLabelUncertainty) {
  const CliRun sim = Axzb("simulate --cameras 3 --targets 4 --stations 20 --case 4 --noise gaussian --seed 6", "cell4");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json doc = json::parse(sim.out);
  const CliRun cal = Axzb("calibrate " + WriteFile("cell4.json", sim.out), "cell4_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  for (const char* side : {"X", "Z"}) {
    for (const auto& [label, truth] : doc["truth"][side].items()) {
      const json& got = out[side][label];
      const double error = std::hypot(std::hypot(got[0][3].get<double>() - truth[0][3].get<double>(),
                                                 got[1][3].get<double>() - truth[1][3].get<double>()),
                                      got[2][3].get<double>() - truth[2][3].get<double>());
      const double expected = out["uncertainty"][side][label]["translation"].get<double>();
      EXPECT_GT(expected, 0.0);
      EXPECT_LT(error, 4.0 * expected) << side << " " << label;  // mm
    }
  }
}

TEST(Cli, ANonRigidCellIsPooledUnlessRigidCellIsAsked) {
  const CliRun sim = Axzb("simulate --cameras 4 --targets 4 --stations 40 --noise gaussian --seed 3 "
                          "--nonrigid-deg 0.3 --nonrigid-translation 3",
                          "cell_nonrigid");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string input = WriteFile("cell_nonrigid.json", sim.out);
  const CliRun pooled = Axzb("calibrate " + input, "cell_nonrigid_pooled");
  ASSERT_EQ(pooled.status, 0) << pooled.err;
  const json out = json::parse(pooled.out);
  EXPECT_EQ(out["pooling"]["rigid_cell"], false);
  // The simulated deviations: 0.3 deg and 3 mm per axis.
  EXPECT_GT(out["pooling"]["rotation_deg"].get<double>(), 0.15);
  EXPECT_LT(out["pooling"]["rotation_deg"].get<double>(), 0.6);
  EXPECT_GT(out["pooling"]["translation"].get<double>(), 1.5);
  EXPECT_LT(out["pooling"]["translation"].get<double>(), 6.0);
  EXPECT_EQ(out["pooling"]["pairs"].size(), out["graph"]["edges"].size());
  const CliRun strict = Axzb("calibrate --rigid-cell " + input, "cell_nonrigid_strict");
  ASSERT_EQ(strict.status, 0) << strict.err;
  const json out_strict = json::parse(strict.out);
  EXPECT_EQ(out_strict["pooling"]["rigid_cell"], true);
  EXPECT_EQ(out_strict["pooling"]["rotation_deg"], 0.0);
  EXPECT_FALSE(out_strict["pooling"].contains("pairs"));
  // The strict model cannot fit each pair's own deviation.
  EXPECT_LT(out["residuals"]["rms_rotation_deg"].get<double>(),
            0.9 * out_strict["residuals"]["rms_rotation_deg"].get<double>());
}

TEST(Cli, UnlabelledInputGivesOneXAndOneZAsBefore) {
  const CliRun sim = Axzb("simulate --case 4 --stations 12 --seed 2", "unlabelled");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const CliRun cal = Axzb("calibrate " + WriteFile("unlabelled.json", sim.out), "unlabelled_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  EXPECT_TRUE(out["X"].is_array());
  EXPECT_TRUE(out["Z"].is_array());
  EXPECT_TRUE(out["uncertainty"]["X"].contains("rotation_deg"));
  EXPECT_EQ(out["uncertainty"]["covariance"].size(), 12u);
  EXPECT_FALSE(out.contains("graph"));
}

TEST(Cli, LabelledInputRefusesWhatItDoesNotSolveInOneLine) {
  const CliRun sim = Axzb("simulate --cameras 2 --targets 2 --stations 12", "cell_refuse");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const std::string input = WriteFile("cell_refuse.json", sim.out);
  const std::pair<const char*, const char*> cases[] = {
      {"--method shah", "method 'shah' solves one camera-target pair; with labelled unknowns use --method ml"},
      {"--method kronecker", "method 'kronecker'"},
      {"--robust", "--robust is not available with labelled unknowns"},
      {"--certify", "--certify is not available with labelled unknowns"},
      {"--repeat 3", "--repeat 3 is not available with labelled unknowns"},
      {"--noise-model '{\"per_label\": {\"cam_7\": {\"A\": {\"rotation_deg\": 1, \"translation\": 1}}}}'",
       "cam_7"}};
  int k = 0;
  for (const auto& [flags, expected] : cases) {
    const std::string tag = "cell_refuse_" + std::to_string(k++);
    const CliRun r = Axzb("calibrate " + input + " " + flags, tag);
    EXPECT_NE(r.status, 0) << flags;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(OneLine(r.err)) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

TEST(Cli, CalibratesACsvFolderOfTagCamFiles) {
  const CliRun sim = Axzb("simulate --cameras 2 --targets 3 --stations 15 --case 1 --seed 8", "csv_cell");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json doc = json::parse(sim.out);
  const std::string dir = WriteCsvFolder("csv_cell", doc);
  const CliRun cal = Axzb("calibrate " + dir, "csv_cell_cal");
  ASSERT_EQ(cal.status, 0) << cal.err;
  const json out = json::parse(cal.out);
  for (const char* side : {"X", "Z"}) {
    EXPECT_EQ(Keys(out[side]), Keys(doc["truth"][side]));
    for (const auto& [label, truth] : doc["truth"][side].items()) {
      EXPECT_LT(MaxAbsDiff(out[side][label], truth), 1e-6) << side << " " << label;
    }
  }
  // The folder carries no noise model: ml estimates one and says so; one given apart is used.
  EXPECT_NE(cal.err.find("no noise model"), std::string::npos) << cal.err;
  const CliRun noisy = Axzb("calibrate " + dir +
                                " --noise-model '{\"A\": {\"rotation_deg\": 0.1, \"translation\": 0.5}, "
                                "\"B\": {\"rotation_deg\": 0.01, \"translation\": 0.1}}'",
                            "csv_cell_noise");
  ASSERT_EQ(noisy.status, 0) << noisy.err;
  EXPECT_EQ(noisy.err.find("no noise model"), std::string::npos) << noisy.err;
}

TEST(Cli, BadCsvFoldersGetAOneLineErrorNamingTheFileAndRow) {
  const CliRun sim = Axzb("simulate --cameras 2 --targets 2 --stations 12 --case 1", "csv_bad");
  ASSERT_EQ(sim.status, 0) << sim.err;
  const json doc = json::parse(sim.out);
  struct Case {
    const char* name;
    std::function<void(const std::string& dir)> spoil;
    std::string expected;
  };
  const auto append = [](const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::app) << text;
  };
  const std::vector<Case> cases = {
      {"columns", [&](const std::string& d) { append(d + "/tag_0_cam_0_A.csv", "1,0,0,0,1,2\n"); },
       "tag_0_cam_0_A.csv: line "},
      {"quaternion",
       [&](const std::string& d) {
         append(d + "/tag_1_cam_1_B.csv", "1.2,0,0,0,1,2,3\n");
         append(d + "/tag_1_cam_1_A.csv", "1,0,0,0,1,2,3\n");
       },
       "tag_1_cam_1_B.csv: line "},
      {"lengths", [&](const std::string& d) { append(d + "/tag_0_cam_0_B.csv", "1,0,0,0,1,2,3\n"); },
       "tag_0_cam_0_B.csv: row "},
      {"partner", [&](const std::string& d) { std::filesystem::remove(d + "/tag_1_cam_1_A.csv"); },
       "tag_1_cam_1_B.csv: no partner 'tag_1_cam_1_A.csv'"}};
  const std::map<std::string, std::string> detail = {{"columns", "6 values, expected 7"},
                                                     {"quaternion", "not a unit quaternion"},
                                                     {"lengths", "has no partner"},
                                                     {"partner", "in the folder"}};
  for (const Case& c : cases) {
    const std::string dir = WriteCsvFolder(std::string("csv_bad_") + c.name, doc);
    c.spoil(dir);
    const CliRun r = Axzb("calibrate " + dir, std::string("csv_bad_") + c.name);
    EXPECT_NE(r.status, 0) << c.name;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_TRUE(OneLine(r.err)) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(detail.at(c.name)), std::string::npos) << r.err;
    if (std::string(c.name) != "partner") {
      EXPECT_NE(r.err.find("row "), std::string::npos) << r.err;
    }
  }
}

}  // namespace
