// axzb.calibrate, axzb.methods, axzb.cramer_rao_bound, axzb.certify: numpy
// in, the library's Calibrate (calibration/calibrate.h), CalibrateLabelled
// (calibration/labelled.h: with x=, z= labels), FirstOrderCovariance
// (model/uncertainty.h) and Certify (certify/certificate.h), results out.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include "axzb/app/pose_json.h"
#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/labelled.h"
#include "axzb/calibration/named_options.h"
#include "axzb/certify/certificate.h"
#include "axzb/core/matrices.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/uncertainty.h"
#include "axzb/solvers/method.h"
#include "bindings.h"
#include "convert.h"

namespace axzb::python {
namespace {

// What axzb.calibrate returns: the library's report and the method that ran.
struct PyCalibration {
  CalibrationReport report;
  Method method = Method::kMl;
};

// What axzb.calibrate returns with labels: the report and the problem it
// solved (for the labels).
struct PyLabelledCalibration {
  LabelledCalibrationReport report;
  LabelledProblem problem;
  std::string ToJson() const { return LabelledReportToJson(report, problem); }
};

// One label per pair from a list, a tuple or an array of strings; None: none.
// The residual of every pair: {'rotation_deg': (n,), 'translation': (n,),
// 'rms_rotation_deg', 'rms_translation'}.
py::dict ResidualsDict(const std::vector<PairResidual>& res) {
  Eigen::VectorXd rot(res.size()), trans(res.size());
  for (size_t i = 0; i < res.size(); ++i) {
    rot(i) = res[i].rotation_deg;
    trans(i) = res[i].translation;
  }
  const PairResidual rms = RmsResidual(res);
  py::dict d;
  d["rotation_deg"] = rot;
  d["translation"] = trans;
  d["rms_rotation_deg"] = rms.rotation_deg;
  d["rms_translation"] = rms.translation;
  return d;
}

std::vector<std::string> ToLabels(py::handle labels, const char* name) {
  if (labels.is_none()) return {};
  if (py::isinstance<py::str>(labels) || !py::isinstance<py::iterable>(labels)) {
    throw py::value_error(std::string(name) + ": must be one label per pair (a list or an array of strings), got " +
                          std::string(py::str(py::type::handle_of(labels).attr("__name__"))));
  }
  std::vector<std::string> out;
  for (py::handle item : py::iter(labels)) {
    if (!py::isinstance<py::str>(item)) {
      throw py::value_error(std::string(name) + "[" + std::to_string(out.size()) + "]: a label must be a string, got " +
                            std::string(py::str(py::type::handle_of(item).attr("__name__"))));
    }
    out.push_back(item.cast<std::string>());
  }
  return out;
}

LabelledProblem ToLabelledProblem(py::handle A, py::handle B, py::handle x, py::handle z, py::handle noise) {
  const Matrix4dList a = ToMatrices(A, "A");
  const Matrix4dList b = ToMatrices(B, "B");
  const StatusOr<Problem> poses = ProblemFromMatrices(a, b, std::nullopt);
  ThrowIfFailed(poses.check);
  StatusOr<LabelledProblem> problem = LabelPairs(poses.value.pairs, ToLabels(x, "x"), ToLabels(z, "z"));
  ThrowIfFailed(problem.check);
  if (!noise.is_none()) {
    const StatusOr<LabelledNoise> levels = ParseLabelledNoiseJson(JsonDumps(noise, "noise"));
    ThrowIfFailed(levels.check);
    problem.value.noise = levels.value.noise;
    problem.value.per_label = levels.value.per_label;
  }
  return std::move(problem.value);
}

PyLabelledCalibration RunLabelled(LabelledProblem problem, const CalibrateOptions& options) {
  PyLabelledCalibration out;
  out.problem = std::move(problem);
  {
    py::gil_scoped_release release;
    out.report = CalibrateLabelled(out.problem, options);
  }
  if (!out.report.ok()) throw py::value_error(out.report.message);
  return out;
}

// Label -> (4, 4) array.
py::dict ByLabel(const std::vector<std::string>& labels, const std::vector<Rigid3>& poses) {
  py::dict out;
  for (size_t k = 0; k < poses.size(); ++k) out[py::str(labels[k])] = poses[k].ToMatrix();
  return out;
}

std::string LabelledRepr(const PyLabelledCalibration& c) {
  const LabelledCalibrationReport& r = c.report;
  const PairResidual rms = RmsResidual(r.residuals);
  std::ostringstream s;
  s.precision(4);
  s << "<axzb.LabelledCalibrationResult method='" << MethodToString(r.method) << "', " << r.residuals.size()
    << " measurements, " << r.X.size() << " X (" << r.graph.edges.size() << " camera-target pairs), " << r.Z.size()
    << " Z, rms residual " << rms.rotation_deg << " deg / " << rms.translation << ", " << r.warnings.size()
    << " warning" << (r.warnings.size() == 1 ? "" : "s") << ">";
  for (size_t k = 0; k < r.X.size() && k < r.X_uncertainty.size(); ++k) {
    s << "\n  X '" << c.problem.x_labels[k] << "': expected error " << r.X_uncertainty[k].rotation_deg << " deg / "
      << r.X_uncertainty[k].translation;
  }
  for (size_t k = 0; k < r.Z.size() && k < r.Z_uncertainty.size(); ++k) {
    s << "\n  Z '" << c.problem.z_labels[k] << "': expected error " << r.Z_uncertainty[k].rotation_deg << " deg / "
      << r.Z_uncertainty[k].translation;
  }
  for (const std::string& w : r.warnings) s << "\n  warning: " << w;
  return s.str();
}

// The common form {"A": {"rotation_deg": r, "translation": t}, "B": {...}}
// with finite numbers >= 0 and no other keys, read directly (a JSON round
// trip costs several microseconds per call); anything else goes through the
// library's reader, which says what is wrong.
std::optional<NoiseModel> DirectNoise(py::handle noise) {
  if (!PyDict_Check(noise.ptr()) || PyDict_Size(noise.ptr()) != 2) return std::nullopt;
  NoiseModel model;
  for (const char* side : {"A", "B"}) {
    PyObject* level = PyDict_GetItemString(noise.ptr(), side);
    if (!level || !PyDict_Check(level) || PyDict_Size(level) != 2) return std::nullopt;
    double values[2];
    const char* keys[2] = {"rotation_deg", "translation"};
    for (int k = 0; k < 2; ++k) {
      PyObject* v = PyDict_GetItemString(level, keys[k]);
      if (!v || !(PyFloat_Check(v) || PyLong_Check(v))) return std::nullopt;
      values[k] = PyFloat_AsDouble(v);
      if (PyErr_Occurred() || !std::isfinite(values[k]) || values[k] < 0.0) {
        PyErr_Clear();
        return std::nullopt;
      }
    }
    NoiseLevel& l = side[0] == 'A' ? model.A : model.B;
    l.rotation_rad = values[0] * kRadPerDeg;
    l.translation = values[1];
  }
  return model;
}

std::optional<NoiseModel> ToNoise(py::handle noise) {
  if (noise.is_none()) return std::nullopt;
  if (const std::optional<NoiseModel> direct = DirectNoise(noise)) return direct;
  const StatusOr<NoiseModel> parsed = ParseNoiseJson(JsonDumps(noise, "noise"));
  ThrowIfFailed(parsed.check);
  return parsed.value;
}

Problem ToProblem(py::handle A, py::handle B, py::handle noise) {
  const Matrix4dList a = ToMatrices(A, "A");  // in this order: A's shape is reported first
  const Matrix4dList b = ToMatrices(B, "B");
  const StatusOr<Problem> problem = ProblemFromMatrices(a, b, ToNoise(noise));
  ThrowIfFailed(problem.check);
  return problem.value;
}

CalibrateOptions ToOptions(const NamedCalibrateOptions& named) {
  const StatusOr<CalibrateOptions> options = ToCalibrateOptions(named);
  ThrowIfFailed(options.check);
  return options.value;
}

PyCalibration Run(const Problem& problem, const CalibrateOptions& options) {
  PyCalibration out;
  out.method = options.method;
  {
    py::gil_scoped_release release;
    out.report = Calibrate(problem, options);
  }
  if (!out.report.result.ok()) throw py::value_error(out.report.result.message);
  return out;
}

py::dict SummaryDict(const CalibrationResult& r) {
  py::dict out;
  for (const SummaryField& f : SummaryFields(r.summary)) out[f.name] = f.value;
  if (r.robust) {
    for (const SummaryField& f : r.robust->Fields()) out[f.name] = f.value;
  }
  return out;
}

std::string Repr(const PyCalibration& c) {
  const CalibrationResult& r = c.report.result;
  const PairResidual rms = RmsResidual(r.residuals);
  std::ostringstream s;
  s.precision(4);
  s << "<axzb.CalibrationResult method='" << MethodToString(c.method) << "', " << r.residuals.size()
    << " pairs, rms residual " << rms.rotation_deg << " deg / " << rms.translation;
  if (r.uncertainty) {
    s << ", expected error X " << r.uncertainty->x_rotation_deg() << " deg / "
      << r.uncertainty->x_translation() << ", Z " << r.uncertainty->z_rotation_deg() << " deg / "
      << r.uncertainty->z_translation();
  }
  if (r.inliers) s << ", " << std::count(r.inliers->begin(), r.inliers->end(), true) << " inliers";
  s << ", " << r.warnings.size() << " warning" << (r.warnings.size() == 1 ? "" : "s") << ">\n";
  s.precision(6);
  const Eigen::IOFormat fmt(6, 0, " ", "\n", "    [", "]");
  s << "  X (camera_from_flange) =\n" << r.X.ToMatrix().format(fmt) << "\n";
  s << "  Z (world_from_base) =\n" << r.Z.ToMatrix().format(fmt);
  for (const std::string& w : r.warnings) s << "\n  warning: " << w;
  return s.str();
}

std::string CertificateRepr(const Certificate& c) {
  std::ostringstream s;
  s.precision(10);
  s << "<axzb.Certificate " << (c.certified ? "certified" : "not certified") << ", objective "
    << c.objective << ", lower_bound " << c.lower_bound;
  s.precision(3);
  s << ", gap " << c.gap() << ", from the " << CertificateSourceToString(c.details.source) << ", "
    << c.seconds * 1e3 << " ms>";
  return s.str();
}

// X and Z given as 4x4 homogeneous matrices: read and checked.
std::pair<Rigid3, Rigid3> ToXZ(py::object X, py::object Z) {
  const Eigen::Matrix4d mx = ToMatrix4(X, "X"), mz = ToMatrix4(Z, "Z");
  ThrowIfFailed(CheckHomogeneous(mx, "X"));
  ThrowIfFailed(CheckHomogeneous(mz, "Z"));
  return {Rigid3::FromMatrix(mx), Rigid3::FromMatrix(mz)};
}

}  // namespace

void BindCertificate(py::module_& m) {
  py::class_<Certificate>(m, "Certificate",
                          "A certificate of global optimality of the chordal cost C(X, Z) of "
                          "docs/formats.md (the JSON key 'certificate').")
      .def_property_readonly("certified", [](const Certificate& c) { return c.certified; },
                             "True only when objective - lower_bound <= 1e-6 max(1, |objective|): "
                             "X, Z are the global minimum of C")
      .def_property_readonly("objective", [](const Certificate& c) { return c.objective; },
                             "C at X, Z")
      .def_property_readonly("lower_bound", [](const Certificate& c) { return c.lower_bound; },
                             "a proven lower bound of C over all rigid X, Z")
      .def_property_readonly("gap", &Certificate::gap, "objective - lower_bound")
      .def_property_readonly("X", [](const Certificate& c) { return c.X.ToMatrix(); },
                             "(4, 4) the minimizer of C certified (or the best found): camera_from_flange")
      .def_property_readonly("Z", [](const Certificate& c) { return c.Z.ToMatrix(); },
                             "(4, 4) world_from_base")
      .def_property_readonly("seconds", [](const Certificate& c) { return c.seconds; },
                             "wall time of the certificate")
      .def_property_readonly("source", [](const Certificate& c) { return CertificateSourceToString(c.details.source); },
                             "'candidate' (the given X, Z refined) or 'relaxation' (the rounded SDP solution)")
      .def_property_readonly("fast_path_certified", [](const Certificate& c) { return c.details.fast_certified; },
                             "certified at the candidate without the relaxation")
      .def_property_readonly("relaxation_solved", [](const Certificate& c) { return c.details.relaxation_solved; },
                             "whether the SDP relaxation ran")
      .def_property_readonly("rotation_weight", [](const Certificate& c) { return c.rotation_weight; }, "w_R of C")
      .def_property_readonly("translation_weight", [](const Certificate& c) { return c.translation_weight; },
                             "w_t of C, 1 / length^2")
      .def_property_readonly("noise_estimated", [](const Certificate& c) { return c.noise_estimated; },
                             "the weights come from the noise estimated at the candidate")
      .def("__repr__", &CertificateRepr);

  m.def(
      "certify",
      [](py::object A, py::object B, py::object X, py::object Z, py::object noise, bool search) {
        const Problem problem = ToProblem(A, B, noise);
        const auto [x, z] = ToXZ(X, Z);
        const StatusOr<Certificate> c = [&, x = x, z = z] {
          py::gil_scoped_release release;
          return search ? Certify(problem, x, z) : CertifyCandidate(problem, x, z);
        }();
        ThrowIfFailed(c.check);
        return c.value;
      },
      py::arg("A"), py::arg("B"), py::arg("X"), py::arg("Z"), py::arg("noise") = py::none(),
      py::arg("search") = true,
      R"doc(Certify the global optimality of the chordal cost C of docs/formats.md at (X, Z).

A, B: (n, 4, 4) pairs as for axzb.calibrate; X, Z: (4, 4) the candidate (a
method's answer); noise: as for axzb.calibrate (None: the weights of C from
the noise estimated at X, Z). The candidate is refined to the local minimum
of C it lies in and certified there; with search=True (the default) the SDP
relaxation is solved when that does not certify, and its solution certified
in turn; search=False certifies the given candidate alone (a local minimum
that is not global comes back with certified False). Returns an
axzb.Certificate; ValueError on bad input.)doc");
}

void BindUncertainty(py::module_& m) {
  py::class_<Uncertainty>(m, "Uncertainty",
                          "First-order uncertainty of (X, Z) in the convention of the JSON output: "
                          "X' = (R_X Exp(w_X), t_X + v_X), likewise Z.")
      .def_property_readonly(
          "covariance", [](const Uncertainty& u) { return Eigen::MatrixXd(u.covariance); },
          "(12, 12) covariance of (w_X, v_X, w_Z, v_Z), rotations in radians")
      .def_property_readonly("x_rotation_deg", &Uncertainty::x_rotation_deg,
                             "expected RMS rotation error of X, degrees (sqrt trace of its block)")
      .def_property_readonly("x_translation", &Uncertainty::x_translation,
                             "expected RMS translation error of X, the data's unit")
      .def_property_readonly("z_rotation_deg", &Uncertainty::z_rotation_deg,
                             "expected RMS rotation error of Z, degrees")
      .def_property_readonly("z_translation", &Uncertainty::z_translation,
                             "expected RMS translation error of Z, the data's unit")
      .def_property_readonly("expected_paper_error", &ExpectedPaperError,
                             "expected ||X^-X||_F^2 + ||Z^-Z||_F^2 to first order")
      .def("__repr__", [](const Uncertainty& u) {
        std::ostringstream s;
        s.precision(4);
        s << "<axzb.Uncertainty X: " << u.x_rotation_deg() << " deg, " << u.x_translation()
          << "; Z: " << u.z_rotation_deg() << " deg, " << u.z_translation() << ">";
        return s.str();
      });
}

void BindCalibrate(py::module_& m) {
  py::class_<PyCalibration>(m, "CalibrationResult",
                            "The result of axzb.calibrate: X, Z of A_i X = Z B_i and what the "
                            "library says about them (the CLI's JSON, as attributes).")
      .def_property_readonly("X", [](const PyCalibration& c) { return c.report.result.X.ToMatrix(); },
                             "(4, 4) float64: X = camera_from_flange (hand-eye)")
      .def_property_readonly("Z", [](const PyCalibration& c) { return c.report.result.Z.ToMatrix(); },
                             "(4, 4) float64: Z = world_from_base (robot-world)")
      .def_property_readonly("method", [](const PyCalibration& c) { return MethodToString(c.method); },
                             "the method that ran (a name of axzb.methods())")
      .def_property_readonly("status", [](const PyCalibration& c) { return StatusToString(c.report.result.status); },
                             "the library's status: 'ok'")
      .def_property_readonly(
          "residuals",
          [](const PyCalibration& c) {
            return ResidualsDict(c.report.result.residuals);
          },
          "residual of every pair in A_i X = Z B_i, input order: {'rotation_deg': (n,), "
          "'translation': (n,), 'rms_rotation_deg', 'rms_translation'}")
      .def_property_readonly("warnings", [](const PyCalibration& c) { return c.report.result.warnings; },
                             "plain-words warnings about weak data or a doubtful result")
      .def_property_readonly(
          "diagnostics", [](const PyCalibration& c) { return py::object(JsonLoads(ReportToJson(c.report, c.method))["diagnostics"]); },
          "the diagnostics (dict, as the JSON key 'diagnostics': motion spread, condition, "
          "per-pair whitened residuals, the noise used, the convention check)")
      .def_property_readonly(
          "uncertainty", [](const PyCalibration& c) { return c.report.result.uncertainty; },
          "axzb.Uncertainty (ml only; None otherwise)")
      .def_property_readonly(
          "inliers",
          [](const PyCalibration& c) -> py::object {
            if (!c.report.result.inliers) return py::none();
            const std::vector<bool>& f = *c.report.result.inliers;
            py::array_t<bool> out(static_cast<py::ssize_t>(f.size()));
            for (size_t i = 0; i < f.size(); ++i) out.mutable_at(i) = f[i];
            return out;
          },
          "robust=True: (n,) bool, True for the pairs the result is computed from; else None")
      .def_property_readonly("summary", [](const PyCalibration& c) { return SummaryDict(c.report.result); },
                             "the solver's summary fields by name (the JSON key 'info')")
      .def_property_readonly("solve_seconds", [](const PyCalibration& c) { return c.report.solve_seconds; },
                             "wall time of the solve alone (median over `repeat` solves)")
      .def_property_readonly(
          "certificate", [](const PyCalibration& c) { return c.report.certificate; },
          "certify=True: the axzb.Certificate of global optimality of the chordal cost; else None")
      .def("to_json", [](const PyCalibration& c) { return ReportToJson(c.report, c.method); },
           "the CLI's JSON output (axzb calibrate), as text")
      .def("to_dict", [](const PyCalibration& c) { return JsonLoads(ReportToJson(c.report, c.method)); },
           "the CLI's JSON output (axzb calibrate) as a dict: json.loads(self.to_json())")
      .def("__repr__", &Repr);

  py::class_<PyLabelledCalibration>(
      m, "LabelledCalibrationResult",
      "The result of axzb.calibrate with x=, z= labels: every X and Z of a cell (the CLI's JSON for "
      "labelled input, as attributes).")
      .def_property_readonly("X", [](const PyLabelledCalibration& c) { return ByLabel(c.problem.x_labels, c.report.X); },
                             "dict label -> (4, 4) float64: each X (target_from_flange per target eye-to-hand, "
                             "camera_from_flange per camera eye-in-hand)")
      .def_property_readonly("Z", [](const PyLabelledCalibration& c) { return ByLabel(c.problem.z_labels, c.report.Z); },
                             "dict label -> (4, 4) float64: each Z (camera_from_base per camera eye-to-hand, "
                             "target_from_base per target eye-in-hand)")
      .def_property_readonly("x_labels", [](const PyLabelledCalibration& c) { return c.problem.x_labels; },
                             "the X labels, in order of first use (the order of the covariance's blocks)")
      .def_property_readonly("z_labels", [](const PyLabelledCalibration& c) { return c.problem.z_labels; },
                             "the Z labels, in order of first use")
      .def_property_readonly("method", [](const PyLabelledCalibration& c) { return MethodToString(c.report.method); },
                             "the method that ran: 'ml'")
      .def_property_readonly("status", [](const PyLabelledCalibration& c) { return StatusToString(c.report.status); },
                             "the library's status: 'ok'")
      .def_property_readonly(
          "uncertainty",
          [](const PyLabelledCalibration& c) -> py::object {
            py::dict d = JsonLoads(c.ToJson());
            if (!d.contains("uncertainty")) return py::none();
            py::dict u = d["uncertainty"];
            if (c.report.covariance.size() > 0) u["covariance"] = c.report.covariance;
            return u;
          },
          "{'X': {label: {'rotation_deg', 'translation'}}, 'Z': {...}, 'covariance': the joint (6K, 6K) "
          "array, 'covariance_blocks': [['X', label], ..., ['Z', label]] its order, (w, v) per block, "
          "rotations in radians}; None when not computed")
      .def_property_readonly(
          "residuals",
          [](const PyLabelledCalibration& c) {
            return ResidualsDict(c.report.residuals);
          },
          "residual of every measurement, input order: {'rotation_deg': (n,), 'translation': (n,), "
          "'rms_rotation_deg', 'rms_translation'}")
      .def_property_readonly("graph", [](const PyLabelledCalibration& c) { return py::object(JsonLoads(c.ToJson())["graph"]); },
                             "the measurement graph: {'edges': [{'x', 'z', 'measurements'}], 'components': "
                             "[{'X': [labels], 'Z': [labels]}]}")
      .def_property_readonly("pooling", [](const PyLabelledCalibration& c) { return py::object(JsonLoads(c.ToJson())["pooling"]); },
                             "{'rigid_cell', 'rotation_deg', 'translation'} and, with partial pooling, "
                             "'rounds' and 'pairs': [{'x', 'z', 'X', 'Z', 'uncertainty'}]: the estimated "
                             "per-axis spreads of each camera-target pair's own X and Z about the shared ones, "
                             "and each pair's own (the CLI's JSON)")
      .def_property_readonly("warnings", [](const PyLabelledCalibration& c) { return c.report.warnings; },
                             "plain-words warnings (a disconnected graph, likely typos in labels, estimated noise)")
      .def_property_readonly("solve_seconds", [](const PyLabelledCalibration& c) { return c.report.solve_seconds; },
                             "wall time of the solve")
      .def("to_json", &PyLabelledCalibration::ToJson, "the CLI's JSON output (axzb calibrate), as text")
      .def("to_dict", [](const PyLabelledCalibration& c) { return JsonLoads(c.ToJson()); },
           "the CLI's JSON output (axzb calibrate) as a dict: json.loads(self.to_json())")
      .def("__repr__", &LabelledRepr);

  m.def("methods", [] {
        std::vector<std::string> names;
        for (const MethodInfo& info : AllMethods()) names.push_back(info.name);
        return names;
      },
      "The method names of `axzb calibrate --method`, in the library's order.");

  m.def(
      "calibrate",
      [](py::object A, py::object B, const std::string& method, py::object noise, bool robust,
         bool invert_A, bool invert_B, int repeat, bool certify, uint64_t mpso_seed, int mpso_particles,
         int mpso_swarms, int mpso_iterations, int mpso_threads, bool mpso_polish,
         std::optional<std::pair<double, double>> mpso_range_tx,
         std::optional<std::pair<double, double>> mpso_range_tz, py::object x, py::object z,
         bool rigid_cell) -> py::object {
        NamedCalibrateOptions named;
        named.caller = Caller::kPython;
        named.method = method;
        named.robust = robust;
        named.invert_A = invert_A;
        named.invert_B = invert_B;
        named.repeat = repeat;
        named.certify = certify;
        named.rigid_cell = rigid_cell;
        named.mpso.seed = mpso_seed;
        named.mpso.swarm_size = mpso_particles;
        named.mpso.num_swarms = mpso_swarms;
        named.mpso.max_iterations = mpso_iterations;
        named.mpso.num_threads = mpso_threads;
        named.mpso.polish = mpso_polish;
        named.mpso_range_tx = mpso_range_tx;
        named.mpso_range_tz = mpso_range_tz;
        const CalibrateOptions options = ToOptions(named);
        if (!x.is_none() || !z.is_none()) return py::cast(RunLabelled(ToLabelledProblem(A, B, x, z, noise), options));
        return py::cast(Run(ToProblem(A, B, noise), options));
      },
      py::arg("A"), py::arg("B"), py::arg("method") = MethodToString(CalibrateOptions().method),
      py::arg("noise") = py::none(), py::arg("robust") = false, py::arg("invert_A") = false,
      py::arg("invert_B") = false, py::arg("repeat") = 1, py::arg("certify") = false,
      py::arg("mpso_seed") = MpsoOptions().seed, py::arg("mpso_particles") = MpsoOptions().swarm_size,
      py::arg("mpso_swarms") = MpsoOptions().num_swarms,
      py::arg("mpso_iterations") = MpsoOptions().max_iterations,
      py::arg("mpso_threads") = MpsoOptions().num_threads,
      py::arg("mpso_polish") = MpsoOptions().polish, py::arg("mpso_range_tx") = py::none(),
      py::arg("mpso_range_tz") = py::none(), py::arg("x") = py::none(), py::arg("z") = py::none(),
      py::arg("rigid_cell") = NamedCalibrateOptions().rigid_cell,
      R"doc(Solve A_i X = Z B_i (axzb calibrate).

A, B: (n, 4, 4) arrays (or lists of 4x4 matrices), A_i = world_from_camera,
B_i = base_from_flange (README, "The equation and the frames"); translations
in any one unit. method: a name of axzb.methods(). noise: None, or
{"A": {"rotation_deg": s, "translation": s}, "B": {...}}: the standard
deviation per axis of the measurement noise (a side left out is exact).
robust: tolerate outlier pairs (RANSAC, then the method on the inliers).
invert_A: the A_i are camera_from_world (OpenCV, PnP); invert_B: the B_i are
flange_from_base. repeat: solve this many times, solve_seconds is the median.
certify: also certify the global optimality of the chordal cost of docs/formats.md
from the method's answer (result.certificate, an axzb.Certificate).
mpso_*: the options of `--method mpso` (seed, particles per swarm, swarms,
iterations, threads (0: all cores), the final polish, search ranges (lo, hi)
of each component of t_X and t_Z).

x, z: several cameras and targets (labelled unknowns): one label per pair
(a list or an array of strings), A_i X_{x[i]} = Z_{z[i]} B_i; either may be
None (every pair "X" / "Z"). Eye-to-hand: x the target, z the camera; an
eye-in-hand rig: x the camera, z the target. noise may then hold
"per_label": {"cam_1": {"A": level, "B": level}}. The unknowns are solved
jointly by ml (another method, robust, certify and repeat are refused), by
default with partial pooling: each camera-target pair's own X and Z deviate
from the shared ones by spreads the data estimate (result.pooling);
rigid_cell=True asks for the strict model (one X and one Z per label bind
every measurement).

Returns an axzb.CalibrationResult, or with labels an
axzb.LabelledCalibrationResult (X, Z: dicts label -> (4, 4)). Raises
ValueError with the library's one-line message (which pair, what is wrong)
on bad input. The GIL is released during the solve.)doc");

  m.def(
      "cramer_rao_bound",
      [](py::object A, py::object B, py::object X, py::object Z, py::object noise) {
        if (noise.is_none()) throw py::value_error("noise: the bound needs a noise model");
        const Problem problem = ToProblem(A, B, noise);
        const auto [x, z] = ToXZ(X, Z);
        const StatusOr<Uncertainty> bound = [&, x = x, z = z] {
          py::gil_scoped_release release;
          return CramerRaoBound(problem.pairs, x, z, *problem.noise);
        }();
        ThrowIfFailed(bound.check);
        return bound.value;
      },
      py::arg("A"), py::arg("B"), py::arg("X"), py::arg("Z"), py::arg("noise"),
      R"doc(The Cramer-Rao bound of (X, Z) (model/uncertainty.h).

A, B: the noise-free pairs (n, 4, 4) (axzb.simulate(case=1, ...) gives them for
the same stations as any other case of that seed); X, Z: the truth (4, 4);
noise: the noise model, as for axzb.calibrate. Returns an axzb.Uncertainty
(covariance (12, 12), expected RMS errors). ValueError when the data do not
determine X and Z.)doc");

  // The C++ side of python/bench/bench_overhead.py: Calibrate() alone,
  // `repeat` times on one converted problem; the median seconds of one call.
  m.def(
      "_time_calibrate",
      [](py::object A, py::object B, const std::string& method, py::object noise, int repeat) {
        const Problem problem = ToProblem(A, B, noise);
        NamedCalibrateOptions named;
        named.caller = Caller::kPython;
        named.method = method;
        const CalibrateOptions options = ToOptions(named);
        std::vector<double> seconds(static_cast<size_t>(std::max(repeat, 1)));
        py::gil_scoped_release release;
        for (double& s : seconds) {
          const auto start = std::chrono::steady_clock::now();
          const CalibrationReport report = Calibrate(problem, options);
          s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (!report.result.ok()) s = -1.0;
        }
        std::nth_element(seconds.begin(), seconds.begin() + seconds.size() / 2, seconds.end());
        return seconds[seconds.size() / 2];
      },
      py::arg("A"), py::arg("B"), py::arg("method") = "ml", py::arg("noise") = py::none(),
      py::arg("repeat") = 1000,
      "Benchmark helper: median wall seconds of one C++ Calibrate() call on these data.");
}

}  // namespace axzb::python
