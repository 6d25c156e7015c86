// axzb.plan, axzb.check, axzb.update: the JSON documents of `axzb plan`,
// `axzb check` and `axzb update` (CONTRACT.md, app/plan_io.h) given as
// dicts or file paths, read and run by the app layer as the CLI does; the
// results are the CLI's JSON output, parsed.
#include <optional>
#include <string>

#include "axzb/app/json_io.h"
#include "axzb/app/plan_io.h"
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
        const Document doc = ReadDocument(input, "input");
        const std::optional<PlanCriterion> parsed_criterion = StringToPlanCriterion(criterion);
        if (!parsed_criterion) {
          throw py::value_error("criterion: '" + criterion + "' is not a criterion (known: a, d)");
        }
        StatusOr<PlanRequest> request = ParsePlanJson(doc.text, doc.name);
        ThrowIfFailed(request.check);
        if (robot) {
          const std::optional<Robot> built_in = BuiltInRobot(*robot);
          if (!built_in) {
            throw py::value_error("robot: '" + *robot + "' is not a built-in robot (known: puma560, ur5)");
          }
          request.value.robot = built_in;
          request.value.candidates.clear();
        }
        if (samples) request.value.samples = *samples;
        if (seed) request.value.seed = *seed;
        PlanOptions options;
        options.count = count ? *count : request.value.count.value_or(10);
        options.criterion = *parsed_criterion;
        options.exchange_passes = exchange_passes;
        options.order_path = order_path;
        options.guard_rounds = guard_rounds;
        std::string error;
        if (!options.IsValid(&error)) throw py::value_error(error);
        const StatusOr<PlanOutcome> outcome = [&] {
          py::gil_scoped_release release;
          return RunPlan(request.value, options);
        }();
        if (!outcome.ok()) throw py::value_error(doc.name + ": " + outcome.check.message);
        return JsonLoads(PlanToJson(outcome.value, options));
      },
      py::arg("input"), py::arg("count") = py::none(), py::arg("criterion") = "a",
      py::arg("robot") = py::none(), py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("exchange_passes") = PlanOptions().exchange_passes, py::arg("order_path") = false,
      py::arg("guard_rounds") = PlanOptions().guard_rounds);

  m.def(
      "_check",
      [](py::object calibration, py::object data, double alpha) {
        const Document cal = ReadDocument(calibration, "calibration");
        const Document new_data = ReadDocument(data, "data");
        DriftOptions options;
        options.alpha = alpha;
        const StatusOr<CheckOutcome> outcome = [&] {
          py::gil_scoped_release release;
          return RunCheck(cal.text, cal.name, new_data.text, new_data.name, options);
        }();
        ThrowIfFailed(outcome.check);
        py::dict out = JsonLoads(DriftReportToJson(outcome.value.report));
        out["warnings"] = outcome.value.warnings;
        return out;
      },
      py::arg("calibration"), py::arg("data"), py::arg("alpha") = DriftOptions().alpha);

  m.def(
      "_update",
      [](py::object calibration, py::object data) {
        const Document cal = ReadDocument(calibration, "calibration");
        const Document new_data = ReadDocument(data, "data");
        const StatusOr<UpdateOutcome> outcome = [&] {
          py::gil_scoped_release release;
          return RunUpdate(cal.text, cal.name, new_data.text, new_data.name);
        }();
        ThrowIfFailed(outcome.check);
        return JsonLoads(IncrementalToJson(outcome.value.state, outcome.value.stations_added));
      },
      py::arg("calibration"), py::arg("data"));
}

}  // namespace axzb::python
