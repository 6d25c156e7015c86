// axzb.simulate and axzb.study: the paper's experiment (simulation/,
// app/study.h), with the truth; axzb.simulate(cameras=K, targets=T): a cell
// of several cameras and targets (simulation/cell.h).
#include <sstream>

#include "axzb/app/pose_json.h"
#include "axzb/app/named_study_options.h"
#include "axzb/app/study.h"
#include "axzb/simulation/cell.h"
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

// A cell, in metres as simulated and in millimetres as handed out (the unit
// of the paper's simulation and of `axzb simulate`).
struct PyCellSimulation {
  CellSimulation metres;
  CellSimulation mm;
  CellOptions options;
  std::string ToJson() const { return CellSimulationToJson(metres, options, 1000.0, "mm"); }
};

std::vector<std::string> LabelsOf(const LabelledProblem& problem, bool x) {
  std::vector<std::string> out;
  for (const LabelledPair& p : problem.pairs) out.push_back(x ? problem.x_labels[p.x] : problem.z_labels[p.z]);
  return out;
}

py::dict TruthByLabel(const std::vector<std::string>& labels, const std::vector<Rigid3>& truth) {
  py::dict out;
  for (size_t k = 0; k < truth.size(); ++k) out[py::str(labels[k])] = truth[k].ToMatrix();
  return out;
}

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

  py::class_<PyCellSimulation>(m, "CellSimulation",
                               "A simulated cell of several cameras and targets (axzb simulate --cameras K "
                               "--targets T), labelled, with the truth; lengths in mm.")
      .def_property_readonly("A", [](const PyCellSimulation& s) {
        return StackMatrices(s.mm.problem.pairs, [](const LabelledPair& p) { return p.A; });
      }, "(n, 4, 4) A_m: camera_from_target (eye-to-hand) or target_from_camera (eye-in-hand), noisy")
      .def_property_readonly("B", [](const PyCellSimulation& s) {
        return StackMatrices(s.mm.problem.pairs, [](const LabelledPair& p) { return p.B; });
      }, "(n, 4, 4) B_m = base_from_flange, noisy")
      .def_property_readonly("x", [](const PyCellSimulation& s) { return LabelsOf(s.mm.problem, true); },
                             "the X label of every measurement, as axzb.calibrate's x= takes it")
      .def_property_readonly("z", [](const PyCellSimulation& s) { return LabelsOf(s.mm.problem, false); },
                             "the Z label of every measurement, as axzb.calibrate's z= takes it")
      .def_property_readonly("noise", [](const PyCellSimulation& s) -> py::object {
        py::dict d = JsonLoads(s.ToJson());
        return d.contains("noise") ? py::object(d["noise"]) : py::object(py::none());
      }, "the noise model that generated the data (with per_label when the cameras differ), as "
         "axzb.calibrate's noise= takes it")
      .def_property_readonly("X_true", [](const PyCellSimulation& s) {
        return TruthByLabel(s.mm.problem.x_labels, s.mm.X_true);
      }, "dict label -> (4, 4): the true X")
      .def_property_readonly("Z_true", [](const PyCellSimulation& s) {
        return TruthByLabel(s.mm.problem.z_labels, s.mm.Z_true);
      }, "dict label -> (4, 4): the true Z")
      .def_property_readonly("station", [](const PyCellSimulation& s) { return s.mm.station; },
                             "the station of every measurement")
      .def_property_readonly("weak", [](const PyCellSimulation& s) { return s.mm.weak; },
                             "per measurement: whether its camera-target pair is weak (seen only at stations "
                             "of a few degrees of rotation)")
      .def("to_json", &PyCellSimulation::ToJson, "the output of axzb simulate --cameras K --targets T, as text (mm)")
      .def("to_dict", [](const PyCellSimulation& s) { return JsonLoads(s.ToJson()); },
           "the output of axzb simulate --cameras K --targets T as a dict")
      .def("__repr__", [](const PyCellSimulation& s) {
        std::ostringstream o;
        o << "<axzb.CellSimulation " << CellSetupToString(s.options.setup) << ", " << s.options.num_cameras
          << " cameras, " << s.options.num_targets << " targets, " << s.options.num_stations << " stations, "
          << s.mm.problem.pairs.size() << " measurements, seed " << s.options.seed << ">";
        return o.str();
      });

  m.def(
      "simulate",
      [](int noise_case, int stations, uint64_t seed, const std::string& noise, double rotation_sigma_deg,
         double translation_sigma, const std::string& robot, double outliers, uint64_t outlier_seed, int cameras,
         int targets, const std::string& setup, double pair_fraction, double visibility, double weak_pairs,
         double weak_stations, double weak_spread_deg, double camera_noise_ratio, double nonrigid_deg,
         double nonrigid_translation) -> py::object {
        NamedSimulationOptions named;
        named.noise_case = noise_case;
        named.stations = stations;
        named.seed = seed;
        named.distribution = noise;
        named.rotation_sigma_deg = rotation_sigma_deg;
        named.translation_sigma = translation_sigma;
        named.robot = robot;
        named.cameras = cameras;
        named.targets = targets;
        named.setup = setup;
        named.pair_fraction = pair_fraction;
        named.visibility = visibility;
        named.weak_pairs = weak_pairs;
        named.weak_stations = weak_stations;
        named.weak_spread_deg = weak_spread_deg;
        named.camera_noise_ratio = camera_noise_ratio;
        named.nonrigid_deg = nonrigid_deg;
        named.nonrigid_translation = nonrigid_translation;
        if (IsCellSimulation(named)) {
          if (outliers > 0.0) throw py::value_error("outliers: not available for a cell (cameras, targets)");
          const StatusOr<CellOptions> options = ToCellOptions(named);
          ThrowIfFailed(options.check);
          PyCellSimulation out;
          out.options = options.value;
          {
            py::gil_scoped_release release;
            out.metres = SimulateCell(options.value);
            out.mm = ScaleLengths(out.metres, 1000.0);
          }
          return py::cast(std::move(out));
        }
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
        return py::cast(
            PySimulation{std::move(sim.value.simulation), options.value, std::move(sim.value.is_outlier)});
      },
      py::arg("case") = NamedSimulationOptions().noise_case,
      py::arg("stations") = NamedSimulationOptions().stations, py::arg("seed") = NamedSimulationOptions().seed,
      py::arg("noise") = NamedSimulationOptions().distribution,
      py::arg("rotation_sigma_deg") = NamedSimulationOptions().rotation_sigma_deg,
      py::arg("translation_sigma") = NamedSimulationOptions().translation_sigma,
      py::arg("robot") = NamedSimulationOptions().robot, py::arg("outliers") = 0.0, py::arg("outlier_seed") = 1,
      py::arg("cameras") = 0, py::arg("targets") = 0, py::arg("setup") = NamedSimulationOptions().setup,
      py::arg("pair_fraction") = NamedSimulationOptions().pair_fraction,
      py::arg("visibility") = NamedSimulationOptions().visibility,
      py::arg("weak_pairs") = NamedSimulationOptions().weak_pairs,
      py::arg("weak_stations") = NamedSimulationOptions().weak_stations,
      py::arg("weak_spread_deg") = NamedSimulationOptions().weak_spread_deg,
      py::arg("camera_noise_ratio") = NamedSimulationOptions().camera_noise_ratio,
      py::arg("nonrigid_deg") = 0.0, py::arg("nonrigid_translation") = 0.0,
      R"doc(The paper's PUMA 560 experiment (axzb simulate), truth included.

case: 1 no noise, 2 on A, 3 on B, 4 on A and B; stations: n; seed: the same
seed gives the same data (and the same stations for every case); noise:
"uniform" (the paper's) or "gaussian"; the standard deviations per axis
(degrees, mm); robot: "puma560" or "ur5"; outliers: a fraction of the pairs
replaced by gross outliers (flagged in .outliers). Returns an
axzb.Simulation: .A, .B, .noise for axzb.calibrate, .X_true, .Z_true.

cameras, targets (either > 0, the other then 1 when left at 0): a cell of
several cameras and targets instead (axzb simulate --cameras K --targets
T): setup "eye-to-hand" (fixed cameras, targets on the flange) or
"eye-in-hand" (a rig of cameras on the flange); the stations, seed, noise,
case and deviations above apply to it (robot does not). pair_fraction: the
share of camera-target pairs beyond a connecting backbone that see each
other; visibility: the chance a linked pair is seen at a station;
weak_pairs, weak_stations, weak_spread_deg: pairs seen only at stations of
that rotation spread; camera_noise_ratio: the last camera's noise on A over
the first's; nonrigid_deg, nonrigid_translation (mm): each pair's own X and
Z deviate from the shared ones by that much (not a rigid cell). Returns an
axzb.CellSimulation: .A, .B, .x, .z, .noise for axzb.calibrate, .X_true,
.Z_true (dicts by label), lengths in mm.)doc");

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
