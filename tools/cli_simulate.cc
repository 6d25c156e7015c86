// axzb simulate [...] and axzb demo [...]: the paper's PUMA 560 experiment;
// axzb simulate --cameras K --targets T: a cell of several cameras and
// targets (simulation/cell.h).
#include <cstdio>
#include <memory>

#include "axzb/app/pose_json.h"
#include "axzb/app/text_files.h"
#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/robust.h"
#include "axzb/calibration/solve.h"
#include "axzb/model/metrics.h"
#include "axzb/simulation/cell.h"
#include "axzb/simulation/outliers.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct SimulateArgs {
  SimulationArgs sim;
  std::string units = "mm";
  std::string output = "-";
  double outliers = 0.0;  // fraction of pairs replaced by gross outliers
  uint64_t outlier_seed = 1;
};

int RunSimulateCell(const SimulateArgs& args, double unit_scale_from_mm) {
  if (args.outliers > 0.0) return Fail("--outliers: not available for a cell (--cameras, --targets)");
  const StatusOr<CellOptions> options = ToCellOptions(args.sim);
  if (!options.ok()) return Fail(options.check.message);
  const CellSimulation sim = SimulateCell(options.value);
  constexpr double kMmPerMetre = 1000.0;
  const Check written = WriteTextFile(
      args.output, CellSimulationToJson(sim, options.value, kMmPerMetre * unit_scale_from_mm, args.units));
  return written.ok() ? 0 : Fail(written.message);
}

int RunSimulate(const SimulateArgs& args) {
  double unit_scale = 1.0;
  if (args.units == "m") {
    unit_scale = 1e-3;
  } else if (args.units != "mm") {
    return Fail("unknown unit '" + args.units + "' (known: mm, m)");
  }
  if (IsCellSimulation(args.sim)) return RunSimulateCell(args, unit_scale);
  const StatusOr<SimulationOptions> options = ToSimulationOptions(args.sim);
  if (!options.ok()) return Fail(options.check.message);
  OutlierOptions outliers;
  outliers.fraction = args.outliers;
  outliers.seed = args.outlier_seed;
  const StatusOr<SimulationWithOutliers> sim = SimulateWithOutliers(options.value, outliers);
  if (!sim.ok()) return Fail(sim.check.message);
  const Check written =
      WriteTextFile(args.output, SimulationToJson(sim.value.simulation, options.value, unit_scale,
                                                  args.units, sim.value.is_outlier));
  return written.ok() ? 0 : Fail(written.message);
}

struct DemoArgs {
  SimulationArgs sim;
  std::string method = MethodToString(CalibrateOptions().method);
};

void PrintTransform(const char* name, const Rigid3& t) {
  const Eigen::Matrix4d m = t.ToMatrix();
  for (int r = 0; r < 4; ++r) {
    std::printf("  %s %10.6f %10.6f %10.6f %12.4f\n", r == 0 ? name : "  ", m(r, 0), m(r, 1),
                m(r, 2), m(r, 3));
  }
}

int RunDemo(const DemoArgs& args) {
  const std::optional<Method> method = StringToMethod(args.method);
  if (!method) return Fail("unknown method '" + args.method + "' (known: " + MethodNames() + ")");
  const StatusOr<SimulationOptions> named = ToSimulationOptions(args.sim);
  if (!named.ok()) return Fail(named.check.message);
  const SimulationOptions& sim_options = named.value;
  const Simulation sim = Simulate(sim_options);
  CalibrateOptions options;
  options.method = *method;
  const CalibrationReport report = Calibrate(sim.problem, options);
  if (!report.result.ok()) return Fail(report.result.message);

  std::printf("Simulated %s, noise case %d (%s, sigma %.3g deg, %.3g mm), %d stations, seed %llu\n",
              sim_options.robot.name.c_str(), args.sim.noise_case, args.sim.distribution.c_str(),
              sim_options.rotation_sigma_deg, sim_options.translation_sigma, args.sim.stations,
              static_cast<unsigned long long>(args.sim.seed));
  std::printf("Method %s, solved in %.1f us\n\n", args.method.c_str(), 1e6 * report.solve_seconds);
  PrintTransform("X =", report.result.X);
  std::printf("  (camera_from_flange; truth:)\n");
  PrintTransform("   ", sim.X_true);
  std::printf("\n");
  PrintTransform("Z =", report.result.Z);
  std::printf("  (world_from_base; truth:)\n");
  PrintTransform("   ", sim.Z_true);
  const TruthError e = CompareToTruth(report.result.X, report.result.Z, sim.X_true, sim.Z_true);
  const PairResidual rms = RmsResidual(report.result.residuals);
  std::printf("\nError against the truth:\n");
  std::printf("  X: rotation %.4f deg, translation %.4f mm\n", e.rot_err_x_deg, e.trans_err_x);
  std::printf("  Z: rotation %.4f deg, translation %.4f mm\n", e.rot_err_z_deg, e.trans_err_z);
  std::printf("  paper's metric ||X^-X||_F^2 + ||Z^-Z||_F^2 = %.4g\n", e.paper_error);
  if (report.result.uncertainty) {
    const Uncertainty& u = *report.result.uncertainty;
    std::printf("Expected RMS error (the method's own uncertainty):\n");
    std::printf("  X: rotation %.4f deg, translation %.4f mm\n", u.x_rotation_deg(), u.x_translation());
    std::printf("  Z: rotation %.4f deg, translation %.4f mm\n", u.z_rotation_deg(), u.z_translation());
  }
  std::printf("RMS residual of A_i X = Z B_i: %.4f deg, %.4f mm\n", rms.rotation_deg, rms.translation);
  return 0;
}

}  // namespace

Command AddSimulateCommand(CLI::App* parent) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* app = parent->add_subcommand(
      "simulate", "write the paper's PUMA 560 experiment as an input file, truth under \"truth\"");
  AddSimulationOptions(app, &args->sim);
  app->add_option("--units", args->units, "length unit of the output: mm or m")->capture_default_str();
  app->add_option("--outliers", args->outliers,
                  "fraction of the pairs replaced by gross outliers (a wrong detection, a pose "
                  "from another station), flagged under truth.outliers; for trying --robust")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  app->add_option("--outlier-seed", args->outlier_seed, "random seed of the outliers")
      ->capture_default_str();
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  NamedSimulationOptions& sim = args->sim;
  app->add_option("--cameras", sim.cameras,
                  "a cell of this many cameras (with --targets): labelled pairs, truth keyed by label "
                  "(docs/formats.md); noise per --case, --rotation-sigma-deg, --translation-sigma")
      ->check(CLI::Range(0, 1000));
  app->add_option("--targets", sim.targets, "a cell of this many targets (with --cameras)")
      ->check(CLI::Range(0, 1000));
  app->add_option("--setup", sim.setup,
                  "cell: eye-to-hand (fixed cameras, targets on the flange: X per target, Z per camera) "
                  "or eye-in-hand (a rig of cameras on the flange: X per camera, Z per target)")
      ->capture_default_str();
  app->add_option("--pair-fraction", sim.pair_fraction,
                  "cell: fraction of the camera-target pairs beyond a connecting backbone that ever see "
                  "each other")
      ->capture_default_str();
  app->add_option("--visibility", sim.visibility, "cell: probability a linked pair is seen at a station")
      ->capture_default_str();
  app->add_option("--weak-pairs", sim.weak_pairs,
                  "cell: fraction of the linked pairs off the backbone seen only at the narrow stations "
                  "(a few degrees of rotation: weak alone)")
      ->capture_default_str();
  app->add_option("--weak-stations", sim.weak_stations, "cell: fraction of the stations that are narrow")
      ->capture_default_str();
  app->add_option("--weak-spread-deg", sim.weak_spread_deg, "cell: rotation spread of the narrow stations")
      ->capture_default_str();
  app->add_option("--camera-noise-ratio", sim.camera_noise_ratio,
                  "cell: the last camera's noise on A over the first's (a geometric ramp; written per label)")
      ->capture_default_str();
  app->add_option("--nonrigid-deg", sim.nonrigid_deg,
                  "cell: per-axis deviation of each camera-target pair's own X and Z rotations (not a rigid cell)")
      ->capture_default_str();
  app->add_option("--nonrigid-translation", sim.nonrigid_translation,
                  "cell: the same for the translations, mm")
      ->capture_default_str();
  return {app, [args] { return RunSimulate(*args); }};
}

Command AddDemoCommand(CLI::App* parent) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* app = parent->add_subcommand(
      "demo", "simulate the paper's setup, calibrate it, print X, Z and the errors against the truth");
  AddSimulationOptions(app, &args->sim);
  app->add_option("--method,-m", args->method, "one of: " + MethodNames())->capture_default_str();
  return {app, [args] { return RunDemo(*args); }};
}

}  // namespace axzb::cli
