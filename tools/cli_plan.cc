// axzb plan INPUT [--count K] [--output FILE] [--criterion a|d] [--robot NAME]
//                 [--samples N] [--seed S] [--exchange-passes P] [--order-path]
#include <iostream>
#include <memory>

#include "axzb/app/plan_json.h"
#include "axzb/app/text_files.h"
#include "axzb/candidates/named_plan_options.h"
#include "axzb/candidates/plan_request.h"
#include "cli_common.h"

namespace axzb::cli {
namespace {

struct PlanArgs {
  std::string input;
  std::string output = "-";
  NamedPlanOptions named;
};

int RunPlan(const PlanArgs& args) {
  const StatusOr<std::string> text = ReadTextFile(args.input);
  if (!text.ok()) return Fail(text.check.message);
  StatusOr<PlanRequest> request = ParsePlanJson(text.value, args.input);
  if (!request.ok()) return Fail(request.check.message);
  const StatusOr<NamedPlan> plan = ApplyNamedPlanOptions(args.named, std::move(request.value));
  if (!plan.ok()) return Fail(plan.check.message);
  const StatusOr<PlanOutcome> outcome = PlanFromRequest(plan.value.request, plan.value.options);
  if (!outcome.ok()) return Fail(args.input + ": " + outcome.check.message);
  const Check written = WriteTextFile(args.output, PlanToJson(outcome.value, plan.value.options));
  return written.ok() ? 0 : Fail(written.message);
}

}  // namespace

Command AddPlanCommand(CLI::App* parent) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* app = parent->add_subcommand(
      "plan", "choose the next stations: the candidate flange poses that most reduce the "
              "expected error of X and Z (docs/formats.md)");
  app->add_option("input", args->input,
                  "input JSON (X, Z, noise, optional pairs, candidates or robot), or -")
      ->required();
  app->add_option("--count,-k", args->named.count, "stations to choose (default: the input's count, else 10)")
      ->check(CLI::PositiveNumber);
  app->add_option("--output,-o", args->output, "output JSON file (default: standard output)");
  app->add_option("--criterion", args->named.criterion,
                  "a: the normalized trace of the covariance (default); d: log det")
      ->capture_default_str();
  app->add_option("--robot", args->named.robot,
                  "sample candidates in the joint space of a built-in robot: puma560, ur5");
  app->add_option("--samples", args->named.samples, "joint-space samples (default: the input's, else 10000)")
      ->check(CLI::PositiveNumber);
  app->add_option("--seed", args->named.seed, "seed of the joint-space samples (default: the input's, else 1)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--exchange-passes", args->named.exchange_passes,
                  "exchange passes after the greedy choice; 0: plain greedy")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--guard-rounds", args->named.guard_rounds,
                  "criterion a: rounds of the guard that keeps every part (rotation and "
                  "translation of X and Z) no worse than random sets' median; 0: off")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_flag("--order-path", args->named.order_path,
                "visit the chosen stations in nearest-neighbour order (shorter robot path)");
  app->footer(kConvention);
  return {app, [args] { return RunPlan(*args); }};
}

}  // namespace axzb::cli
