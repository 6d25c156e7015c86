// axzb calibrate INPUT [--method NAME] [--output FILE] [--repeat K] ...
#include <iostream>
#include <memory>
#include <variant>

#include "axzb/app/pose_input.h"
#include "axzb/app/pose_json.h"
#include "axzb/app/text_files.h"
#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/labelled.h"
#include "axzb/calibration/named_options.h"
#include "axzb/calibration/solve.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct CalibrateArgs {
  std::string input;
  std::string output = "-";
  std::string noise_model;            // a "noise" object replacing the input's
  NamedCalibrateOptions named;        // --method, --repeat, --invert-*, --robust, --mpso-*
  std::vector<double> mpso_range_tx;  // LO,HI of every component; empty: from the data
  std::vector<double> mpso_range_tz;
};

int RunCalibrate(const CalibrateArgs& args) {
  NamedCalibrateOptions named = args.named;
  named.caller = Caller::kCli;
  if (!args.mpso_range_tx.empty()) named.mpso_range_tx = std::make_pair(args.mpso_range_tx[0], args.mpso_range_tx[1]);
  if (!args.mpso_range_tz.empty()) named.mpso_range_tz = std::make_pair(args.mpso_range_tz[0], args.mpso_range_tz[1]);
  const StatusOr<CalibrateOptions> options = ToCalibrateOptions(named);
  if (!options.ok()) return Fail(options.check.message);
  StatusOr<PoseInput> input = ReadPoseInput(args.input);
  if (!input.ok()) return Fail(input.check.message);
  if (!args.noise_model.empty()) {
    input = WithNoiseModel(std::move(input.value), args.noise_model);
    if (!input.ok()) return Fail("--noise-model: " + input.check.message);
  }

  if (const auto* labelled = std::get_if<LabelledProblem>(&input.value)) {
    const LabelledCalibrationReport report = CalibrateLabelled(*labelled, options.value);
    if (!report.ok()) return Fail(args.input + ": " + report.message);
    for (const std::string& w : report.warnings) std::cerr << "axzb: warning: " << w << "\n";
    const Check written = WriteTextFile(args.output, LabelledReportToJson(report, *labelled));
    return written.ok() ? 0 : Fail(written.message);
  }
  const CalibrationReport report = Calibrate(std::get<Problem>(input.value), options.value);
  if (!report.result.ok()) return Fail(args.input + ": " + report.result.message);
  for (const std::string& w : report.result.warnings) std::cerr << "axzb: warning: " << w << "\n";
  const Check written = WriteTextFile(args.output, ReportToJson(report, options.value.method));
  return written.ok() ? 0 : Fail(written.message);
}

}  // namespace

Command AddCalibrateCommand(CLI::App* parent) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* app = parent->add_subcommand(
      "calibrate",
      "solve A_i X = Z B_i for the pairs of a JSON file (the pose JSON of docs/formats.md; pairs "
      "with \"x\"/\"z\" labels: several cameras and targets) or a folder of tag_T_cam_C_A.csv / "
      "tag_T_cam_C_B.csv files");
  app->add_option("input", args->input,
                  "input JSON file, - for standard input, or a folder of tag_T_cam_C_{A,B}.csv files")
      ->required();
  app->add_option("--method,-m", args->named.method, "one of: " + MethodNames())->capture_default_str();
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  app->add_option("--noise-model", args->noise_model,
                  "the noise model as a JSON \"noise\" object, replacing the input's, e.g. "
                  "'{\"A\": {\"rotation_deg\": 0.1, \"translation\": 0.001}}' (\"per_label\" "
                  "allowed with labels); a CSV folder carries none");
  app->add_option("--repeat", args->named.repeat,
                  "solve K times, report the median time of one solve as solve_seconds")
      ->capture_default_str();
  app->add_flag("--invert-A", args->named.invert_A,
                "the A_i are camera_from_world (OpenCV, PnP): invert them first");
  app->add_flag("--invert-B", args->named.invert_B, "the B_i are flange_from_base: invert them first");
  app->add_flag("--robust", args->named.robust,
                "tolerate outlier pairs (RANSAC over sets of 3 pairs, then the method on the "
                "inliers); adds \"inliers\" to the output");
  app->add_flag("--rigid-cell", args->named.rigid_cell,
                "labelled input: the strict model, one X and one Z per label binding every measurement "
                "(default: partial pooling, each camera-target pair's own X and Z deviating from the "
                "shared ones by a spread the data estimate)");
  app->add_flag("--certify", args->named.certify,
                "certify the global optimality of the chordal cost (docs/formats.md); adds "
                "\"certificate\" to the output");
  app->add_option("--mpso-seed", args->named.mpso.seed, "mpso: random seed; the same seed gives the same result")
      ->capture_default_str();
  app->add_option("--mpso-particles", args->named.mpso.swarm_size, "mpso: particles per swarm")
      ->capture_default_str();
  app->add_option("--mpso-swarms", args->named.mpso.num_swarms, "mpso: independent swarms")
      ->capture_default_str();
  app->add_option("--mpso-iterations", args->named.mpso.max_iterations, "mpso: iterations (iter_max)")
      ->capture_default_str();
  app->add_option("--mpso-range-tx", args->mpso_range_tx,
                  "mpso: search range LO,HI of each component of t_X, in the input's unit "
                  "(default: derived from the data)")
      ->expected(2)
      ->delimiter(',');
  app->add_option("--mpso-range-tz", args->mpso_range_tz,
                  "mpso: search range LO,HI of each component of t_Z (default: from the data)")
      ->expected(2)
      ->delimiter(',');
  app->add_option("--mpso-threads", args->named.mpso.num_threads,
                  "mpso: threads, 0 = all cores (never changes the result)")
      ->capture_default_str();
  app->add_flag("--mpso-polish,!--mpso-no-polish", args->named.mpso.polish,
                "mpso: final Levenberg-Marquardt polish of each swarm's best (default: on)");
  app->footer(kConvention);
  return {app, [args] { return RunCalibrate(*args); }};
}

}  // namespace axzb::cli
