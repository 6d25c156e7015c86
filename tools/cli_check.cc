// axzb check CALIBRATION DATA [--output FILE] [--alpha A]
// Exit status: 0 consistent, 3 the calibration no longer holds, 1 an error.
#include <iostream>
#include <memory>

#include "axzb/app/check_json.h"
#include "axzb/app/text_files.h"
#include "axzb/planning/drift.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

constexpr int kNoLongerHolds = 3;

struct CheckArgs {
  std::string calibration;
  std::string data;
  std::string output = "-";
  double alpha = DriftOptions().alpha;
};

int RunCheck(const CheckArgs& args) {
  const StatusOr<std::string> calibration_text = ReadTextFile(args.calibration);
  if (!calibration_text.ok()) return Fail(calibration_text.check.message);
  const StatusOr<std::string> data_text = ReadTextFile(args.data);
  if (!data_text.ok()) return Fail(data_text.check.message);
  DriftOptions options;
  options.alpha = args.alpha;
  const StatusOr<CheckInput> input =
      ParseCheckInput(calibration_text.value, args.calibration, data_text.value, args.data, options);
  if (!input.ok()) return Fail(input.check.message);
  for (const std::string& w : input.value.warnings) std::cerr << "axzb: warning: " << w << "\n";
  const StatusOr<DriftReport> report =
      CheckDrift(input.value.calibration, input.value.pairs, input.value.options);
  if (!report.ok()) return Fail(args.data + ": " + report.check.message);
  std::cerr << "axzb: " << report.value.verdict << "\n";
  const Check written = WriteTextFile(args.output, DriftReportToJson(report.value));
  if (!written.ok()) return Fail(written.message);
  return report.value.consistent ? 0 : kNoLongerHolds;
}

}  // namespace

Command AddCheckCommand(CLI::App* parent) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* app = parent->add_subcommand(
      "check", "test new pairs against a calibration: exit 0 consistent, 3 the calibration no "
               "longer holds (X or Z moved), 1 an error");
  app->add_option("calibration", args->calibration, "the JSON that calibrate wrote")->required();
  app->add_option("data", args->data, "new pairs, in calibrate's input format, or -")->required();
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  app->add_option("--alpha", args->alpha,
                  "false-alarm probability of the verdict when nothing changed")
      ->capture_default_str()
      ->check(CLI::Range(1e-12, 0.5));
  app->footer(kConvention);
  return {app, [args] { return RunCheck(*args); }};
}

}  // namespace axzb::cli
