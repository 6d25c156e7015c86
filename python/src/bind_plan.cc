// axzb.plan, axzb.check, axzb.update: the JSON documents of `axzb plan`,
// `axzb check` and `axzb update` (docs/formats.md) given as dicts or file
// paths, read by the app layer's readers, run by the planning layer as the
// CLI runs them; the results are the CLI's JSON output, parsed.
#include <optional>
#include <string>

#include "axzb/app/calibration_file.h"
#include "axzb/app/check_json.h"
#include "axzb/app/plan_json.h"
#include "axzb/app/text_files.h"
#include "axzb/candidates/named_plan_options.h"
#include "axzb/candidates/plan_request.h"
#include "axzb/planning/drift.h"
#include "bindings.h"
#include "convert.h"

namespace axzb::python {
namespace {

struct Document {
  std::string text;
  std::string name;
};

// A path (str or os.PathLike) is read; anything else is a JSON-like object.
Document ReadDocument(py::handle obj, const char* name) {
  if (py::isinstance<py::str>(obj) || py::hasattr(obj, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(obj)).cast<std::string>();
    const StatusOr<std::string> text = ReadTextFile(path);
    ThrowIfFailed(text.check);
    return {text.value, path};
  }
  return {JsonDumps(obj, name), name};
}

}  // namespace

void BindPlan(py::module_& m) {
  m.def(
      "_plan",
      [](py::object input, std::optional<int> count, const std::string& criterion,
         std::optional<std::string> robot, std::optional<int> samples, std::optional<uint64_t> seed,
         int exchange_passes, bool order_path, int guard_rounds) {
        NamedPlanOptions named;
        named.count = count;
        named.criterion = criterion;
        named.robot = robot;
        named.samples = samples;
        named.seed = seed;
        named.exchange_passes = exchange_passes;
        named.order_path = order_path;
        named.guard_rounds = guard_rounds;
        const Document doc = ReadDocument(input, "input");
        StatusOr<PlanRequest> request = ParsePlanJson(doc.text, doc.name);
        ThrowIfFailed(request.check);
        const StatusOr<NamedPlan> plan = ApplyNamedPlanOptions(named, std::move(request.value));
        ThrowIfFailed(plan.check);
        const StatusOr<PlanOutcome> outcome = [&] {
          py::gil_scoped_release release;
          return PlanFromRequest(plan.value.request, plan.value.options);
        }();
        if (!outcome.ok()) throw py::value_error(doc.name + ": " + outcome.check.message);
        return JsonLoads(PlanToJson(outcome.value, plan.value.options));
      },
      py::arg("input"), py::arg("count") = py::none(), py::arg("criterion") = NamedPlanOptions().criterion,
      py::arg("robot") = py::none(), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("exchange_passes") = NamedPlanOptions().exchange_passes, py::arg("order_path") = false,
      py::arg("guard_rounds") = NamedPlanOptions().guard_rounds);

  m.def(
      "_check",
      [](py::object calibration, py::object data, double alpha) {
        const Document cal = ReadDocument(calibration, "calibration");
        const Document new_data = ReadDocument(data, "data");
        DriftOptions options;
        options.alpha = alpha;
        const StatusOr<CheckInput> input =
            ParseCheckInput(cal.text, cal.name, new_data.text, new_data.name, options);
        ThrowIfFailed(input.check);
        const StatusOr<DriftReport> report = [&] {
          py::gil_scoped_release release;
          return CheckDrift(input.value.calibration, input.value.pairs, input.value.options);
        }();
        if (!report.ok()) throw py::value_error(new_data.name + ": " + report.check.message);
        py::dict out = JsonLoads(DriftReportToJson(report.value));
        out["warnings"] = input.value.warnings;
        return out;
      },
      py::arg("calibration"), py::arg("data"), py::arg("alpha") = DriftOptions().alpha);

  m.def(
      "_update",
      [](py::object calibration, py::object data) {
        const Document cal = ReadDocument(calibration, "calibration");
        const Document new_data = ReadDocument(data, "data");
        StatusOr<UpdateInput> input = ParseUpdateInput(cal.text, cal.name, new_data.text, new_data.name);
        ThrowIfFailed(input.check);
        IncrementalCalibration& state = input.value.state;
        const Check added = [&] {
          py::gil_scoped_release release;
          return state.Add(input.value.pairs);
        }();
        if (!added.ok()) throw py::value_error(new_data.name + ": " + added.message);
        return JsonLoads(IncrementalToJson(state, static_cast<int>(input.value.pairs.size())));
      },
      py::arg("calibration"), py::arg("data"));
}

}  // namespace axzb::python
