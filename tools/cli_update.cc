// axzb update CALIBRATION DATA [--output FILE]
// Adds new stations to a calibration without solving again from scratch
// (planning/incremental.h).
#include <iostream>
#include <memory>

#include "axzb/app/calibration_file.h"
#include "axzb/app/text_files.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct UpdateArgs {
  std::string calibration;
  std::string data;
  std::string output = "-";
};

int RunUpdate(const UpdateArgs& args) {
  const StatusOr<std::string> calibration_text = ReadTextFile(args.calibration);
  if (!calibration_text.ok()) return Fail(calibration_text.check.message);
  const StatusOr<std::string> data_text = ReadTextFile(args.data);
  if (!data_text.ok()) return Fail(data_text.check.message);
  StatusOr<UpdateInput> input =
      ParseUpdateInput(calibration_text.value, args.calibration, data_text.value, args.data);
  if (!input.ok()) return Fail(input.check.message);
  IncrementalCalibration& state = input.value.state;
  const Check added = state.Add(input.value.pairs);
  if (!added.ok()) return Fail(args.data + ": " + added.message);
  const Check written =
      WriteTextFile(args.output, IncrementalToJson(state, static_cast<int>(input.value.pairs.size())));
  return written.ok() ? 0 : Fail(written.message);
}

}  // namespace

Command AddUpdateCommand(CLI::App* parent) {
  auto args = std::make_shared<UpdateArgs>();
  CLI::App* app = parent->add_subcommand(
      "update", "add new stations to a calibration (calibrate's JSON with its uncertainty) "
                "without solving again from scratch");
  app->add_option("calibration", args->calibration, "the JSON that calibrate (or update) wrote")
      ->required();
  app->add_option("data", args->data, "new pairs, in calibrate's input format, or -")->required();
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  app->footer(kConvention);
  return {app, [args] { return RunUpdate(*args); }};
}

}  // namespace axzb::cli
