// axzb.simulate and axzb.study: the paper's experiment (simulation/,
// app/study.h), with the truth.
#include <sstream>

#include "axzb/app/pose_json.h"
#include "axzb/app/named_study_options.h"
#include "axzb/app/study.h"
#include "axzb/simulation/named_options.h"
#include "axzb/simulation/outliers.h"
#include "axzb/simulation/simulator.h"
#include "bindings.h"
#include "convert.h"

namespace axzb::python {
namespace {

struct PySimulation {
  Simulation simulation;
  SimulationOptions options;
  std::vector<bool> outliers;
  std::string ToJson() const { return SimulationToJson(simulation, options, 1.0, "mm", outliers); }
};

py::dict TruthErrorDict(const TruthError& e) {
  py::dict d;
  d["paper_error"] = e.paper_error;
  d["rot_err_x_deg"] = e.rot_err_x_deg;
  d["trans_err_x"] = e.trans_err_x;
  d["rot_err_z_deg"] = e.rot_err_z_deg;
  d["trans_err_z"] = e.trans_err_z;
  return d;
}

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<PySimulation>(m, "Simulation",
                           "Simulated data of the paper's experiment (axzb simulate), with the truth.")
      .def_property_readonly("A", [](const PySimulation& s) {
        return StackMatrices(s.simulation.problem.pairs, [](const PosePair& p) { return p.A; });
      }, "(n, 4, 4) A_i = world_from_camera, noisy per the case")
      .def_property_readonly("B", [](const PySimulation& s) {
        return StackMatrices(s.simulation.problem.pairs, [](const PosePair& p) { return p.B; });
      }, "(n, 4, 4) B_i = base_from_flange, noisy per the case")
      .def_property_readonly("noise", [](const PySimulation& s) -> py::object {
        py::dict d = JsonLoads(s.ToJson());
        return d.contains("noise") ? py::object(d["noise"]) : py::object(py::none());
      }, "the noise model that generated the data, as axzb.calibrate's noise= takes it")
      .def_property_readonly("X_true", [](const PySimulation& s) { return s.simulation.X_true.ToMatrix(); },
                             "(4, 4) the true X = camera_from_flange")
      .def_property_readonly("Z_true", [](const PySimulation& s) { return s.simulation.Z_true.ToMatrix(); },
                             "(4, 4) the true Z = world_from_base")
      .def_property_readonly("joints", [](const PySimulation& s) { return s.simulation.joints; },
                             "the joint vector q_i of every station, radians")
      .def_property_readonly("outliers", [](const PySimulation& s) { return s.outliers; },
                             "per pair, True where a gross outlier replaced it (outliers > 0); else empty")
      .def("to_json", &PySimulation::ToJson, "the output of axzb simulate, as text (mm)")
      .def("to_dict", [](const PySimulation& s) { return JsonLoads(s.ToJson()); },
           "the output of axzb simulate (the input format of calibrate, plus truth) as a dict")
      .def("__repr__", [](const PySimulation& s) {
        std::ostringstream o;
        o << "<axzb.Simulation " << s.options.robot.name << ", case " << static_cast<int>(s.options.noise_case)
          << ", " << s.simulation.problem.pairs.size() << " stations, "
          << NoiseDistributionToString(s.options.distribution) << " noise, seed " << s.options.seed << ">";
        return o.str();
      });

  m.def(
      "simulate",
      [](int noise_case, int stations, uint64_t seed, const std::string& noise, double rotation_sigma_deg,
         double translation_sigma, const std::string& robot, double outliers, uint64_t outlier_seed) {
        NamedSimulationOptions named;
        named.noise_case = noise_case;
        named.stations = stations;
        named.seed = seed;
        named.distribution = noise;
        named.rotation_sigma_deg = rotation_sigma_deg;
        named.translation_sigma = translation_sigma;
        named.robot = robot;
        const StatusOr<SimulationOptions> options = ToSimulationOptions(named);
        ThrowIfFailed(options.check);
        OutlierOptions outlier_options;
        outlier_options.fraction = outliers;
        outlier_options.seed = outlier_seed;
        StatusOr<SimulationWithOutliers> sim = [&] {
          py::gil_scoped_release release;
          return SimulateWithOutliers(options.value, outlier_options);
        }();
        ThrowIfFailed(sim.check);
        return PySimulation{std::move(sim.value.simulation), options.value, std::move(sim.value.is_outlier)};
      },
      py::arg("case") = NamedSimulationOptions().noise_case,
      py::arg("stations") = NamedSimulationOptions().stations, py::arg("seed") = NamedSimulationOptions().seed,
      py::arg("noise") = NamedSimulationOptions().distribution,
      py::arg("rotation_sigma_deg") = NamedSimulationOptions().rotation_sigma_deg,
      py::arg("translation_sigma") = NamedSimulationOptions().translation_sigma,
      py::arg("robot") = NamedSimulationOptions().robot, py::arg("outliers") = 0.0, py::arg("outlier_seed") = 1,
      R"doc(The paper's PUMA 560 experiment (axzb simulate), truth included.

case: 1 no noise, 2 on A, 3 on B, 4 on A and B; stations: n; seed: the same
seed gives the same data (and the same stations for every case); noise:
"uniform" (the paper's) or "gaussian"; the standard deviations per axis
(degrees, mm); robot: "puma560" or "ur5"; outliers: a fraction of the pairs
replaced by gross outliers (flagged in .outliers). Returns an
axzb.Simulation: .A, .B, .noise for axzb.calibrate, .X_true, .Z_true.)doc");

  m.def(
      "study",
      [](int trials, std::vector<int> stations, std::optional<std::vector<std::string>> methods,
         std::vector<int> cases, const std::string& noise, uint64_t seed, int threads,
         std::optional<std::string> out) {
        NamedStudyOptions named;
        named.trials = trials;
        named.stations = stations;
        named.seed = seed;
        named.threads = threads;
        named.distribution = noise;
        if (methods) named.methods = *methods;
        named.cases = cases;
        const StatusOr<StudyOptions> options = ToStudyOptions(named);
        ThrowIfFailed(options.check);
        const StatusOr<StudyResult> result = [&] {
          py::gil_scoped_release release;
          return RunStudy(options.value);
        }();
        ThrowIfFailed(result.check);
        if (out) ThrowIfFailed(WriteStudyFiles(result.value, *out));
        py::list rows;
        for (const StudyRow& r : result.value.rows) {
          py::dict d = TruthErrorDict(r.error);
          d["case"] = static_cast<int>(r.noise_case);
          d["stations"] = r.stations;
          d["method"] = MethodToString(r.method);
          d["trial"] = r.trial;
          d["data_seed"] = r.data_seed;
          d["status"] = StatusToString(r.status);
          d["message"] = r.message;
          d["solve_seconds"] = r.solve_seconds;
          rows.append(d);
        }
        py::list summary;
        for (const StudySummary& s : Summarize(result.value)) {
          py::dict d;
          d["case"] = static_cast<int>(s.noise_case);
          d["stations"] = s.stations;
          d["method"] = MethodToString(s.method);
          d["ok"] = s.ok;
          d["failed"] = s.failed;
          d["median"] = TruthErrorDict(s.median);
          d["rms"] = TruthErrorDict(s.rms);
          d["median_solve_seconds"] = s.median_solve_seconds;
          summary.append(d);
        }
        py::dict d;
        d["rows"] = rows;
        d["summary"] = summary;
        d["results_csv"] = StudyResultsCsv(result.value);
        d["summary_md"] = StudySummaryMarkdown(result.value, Summarize(result.value));
        d["wall_seconds"] = result.value.wall_seconds;
        return d;
      },
      py::arg("trials") = NamedStudyOptions().trials, py::arg("stations") = NamedStudyOptions().stations,
      py::arg("methods") = py::none(), py::arg("cases") = NamedStudyOptions().cases,
      py::arg("noise") = NamedStudyOptions().distribution, py::arg("seed") = NamedStudyOptions().seed,
      py::arg("threads") = NamedStudyOptions().threads,
      py::arg("out") = py::none(),
      R"doc(The paper's experiment (axzb study, without the plots).

trials per (case, stations, method); stations: the station counts; methods:
names of axzb.methods() (None: all); cases: noise cases 1-4; noise: "uniform"
or "gaussian"; seed; threads (0: all cores); out: a folder to write
results.csv, summary.csv, summary.md (and bound.csv) into, as the CLI does.
Returns a dict: 'rows' (one dict per calibration: case, stations, method,
trial, status, message, paper_error, rot_err_x_deg, trans_err_x,
rot_err_z_deg, trans_err_z, solve_seconds), 'summary' (medians and RMS per
(case, stations, method)), 'results_csv', 'summary_md', 'wall_seconds'.)doc");
}

}  // namespace axzb::python
