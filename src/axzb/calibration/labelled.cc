#include "axzb/calibration/labelled.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/model/observability.h"
#include "axzb/numerics/information.h"
#include "axzb/numerics/statistics.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/ml_objective.h"

namespace axzb {

namespace {

using internal::MlState;
using internal::MlTerm;
using internal::MlUnknowns;

struct Prepared {
  LabelledProblem problem;  // conventions applied, rotations snapped
  int num_x = 0, num_z = 0;
};

Rigid3 Snapped(const Rigid3& t) { return Rigid3(ProjectToSO3(t.rotation), t.translation); }

Prepared PrepareLabelled(const LabelledProblem& problem, const CalibrateOptions& options) {
  Prepared p;
  p.problem = problem;
  for (LabelledPair& pair : p.problem.pairs) {
    if (options.invert_A) pair.A = pair.A.Inverse();
    if (options.invert_B) pair.B = pair.B.Inverse();
    pair.A = Snapped(pair.A);
    pair.B = Snapped(pair.B);
  }
  p.num_x = static_cast<int>(problem.x_labels.size());
  p.num_z = static_cast<int>(problem.z_labels.size());
  return p;
}

// --------------------------------------------------------------- graph ---

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

MeasurementGraph GraphOf(const Prepared& p) {
  MeasurementGraph graph;
  std::map<std::pair<int, int>, int> count;
  for (const LabelledPair& pair : p.problem.pairs) ++count[{pair.x, pair.z}];
  std::vector<int> parent(p.num_x + p.num_z);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [key, n] : count) {
    graph.edges.push_back({key.first, key.second, n});
    parent[Find(parent, key.first)] = Find(parent, p.num_x + key.second);
  }
  std::map<int, int> component_of_root;
  const auto component = [&](int node) {
    const int root = Find(parent, node);
    const auto it = component_of_root.find(root);
    if (it != component_of_root.end()) return it->second;
    const int c = static_cast<int>(component_of_root.size());
    component_of_root[root] = c;
    return c;
  };
  for (int x = 0; x < p.num_x; ++x) graph.x_component.push_back(component(x));
  for (int z = 0; z < p.num_z; ++z) graph.z_component.push_back(component(p.num_x + z));
  graph.components = static_cast<int>(component_of_root.size());
  return graph;
}

// An unknown's name in messages: "X 'tag_3'".
std::string NameOf(const Prepared& p, bool is_x, int k) {
  return std::string(is_x ? "X '" : "Z '") + (is_x ? p.problem.x_labels[k] : p.problem.z_labels[k]) + "'";
}

// Before solving: every unknown has 3 measurements or more, taken at two
// flange orientations or more.
Check CheckUnknowns(const Prepared& p) {
  for (bool is_x : {true, false}) {
    const int count = is_x ? p.num_x : p.num_z;
    for (int k = 0; k < count; ++k) {
      std::vector<Eigen::Matrix3d> rotations;
      for (const LabelledPair& pair : p.problem.pairs) {
        if ((is_x ? pair.x : pair.z) == k) rotations.push_back(pair.B.rotation);
      }
      if (rotations.empty()) {
        return Failure(Status::kDegenerate, NameOf(p, is_x, k) + " has no measurement");
      }
      if (rotations.size() < 3) {
        return Failure(Status::kTooFewPairs, NameOf(p, is_x, k) + " has only " +
                                                 std::to_string(rotations.size()) +
                                                 " measurements (need 3)");
      }
      MotionOptions motion_options;
      motion_options.distinct_deg = 1e-6;
      if (SummarizeMotion(rotations, motion_options).distinct_orientations < 2) {
        return Failure(Status::kDegenerate,
                       NameOf(p, is_x, k) + " is not determined: all its " +
                           std::to_string(rotations.size()) +
                           " measurements have the same flange orientation (no rotation)");
      }
    }
  }
  return Check::Ok();
}

// --------------------------------------------------------------- noise ---

// Each measurement's noise model: its labels' or the default; without any,
// estimated per camera-target pair from the residuals at (X, Z) (the
// component's pooled estimate for pairs of fewer than 4 measurements).
std::vector<NoiseModel> NoiseModels(const Prepared& p, const MlUnknowns& u, bool* estimated) {
  const size_t M = p.problem.pairs.size();
  std::vector<NoiseModel> models(M);
  *estimated = false;
  bool any_missing = false;
  for (size_t m = 0; m < M; ++m) {
    const std::optional<NoiseModel> given = NoiseOfPair(p.problem, m);
    if (given && HasNoiseScale(*given)) {
      models[m] = *given;
    } else {
      any_missing = true;
    }
  }
  if (!any_missing) return models;
  *estimated = true;
  std::map<std::pair<int, int>, std::vector<size_t>> by_edge;
  for (size_t m = 0; m < M; ++m) by_edge[{p.problem.pairs[m].x, p.problem.pairs[m].z}].push_back(m);
  // The pooled estimate over every measurement (the fallback).
  std::vector<PosePair> all;
  std::vector<Rigid3> Xs, Zs;
  double rot2 = 0.0, trans2 = 0.0;
  for (size_t m = 0; m < M; ++m) {
    const LabelledPair& pair = p.problem.pairs[m];
    const Vector6d e = PairError({pair.A, pair.B}, u.X[pair.x], u.Z[pair.z]);
    rot2 += e.head<3>().squaredNorm();
    trans2 += e.tail<3>().squaredNorm();
  }
  NoiseModel pooled;
  const double dof = std::max(1.0, 3.0 * M - 6.0 * (p.num_x + p.num_z) / 2.0);
  pooled.A.rotation_rad = std::sqrt(rot2 / dof);
  pooled.A.translation = std::sqrt(trans2 / dof);
  for (const auto& [edge, members] : by_edge) {
    NoiseModel model = pooled;
    if (members.size() >= 4) {
      std::vector<PosePair> pairs;
      for (size_t m : members) pairs.push_back({p.problem.pairs[m].A, p.problem.pairs[m].B});
      model = EstimateNoise(pairs, u.X[edge.first], u.Z[edge.second]);
      model.A.rotation_rad = std::hypot(model.A.rotation_rad, model.B.rotation_rad);
      model.B = NoiseLevel{};
    }
    for (size_t m : members) {
      const std::optional<NoiseModel> given = NoiseOfPair(p.problem, m);
      if (!(given && HasNoiseScale(*given))) models[m] = model;
    }
  }
  return models;
}

std::vector<MlTerm> TermsOf(const Prepared& p, const std::vector<NoiseModel>& models) {
  std::vector<PosePair> all;
  for (const LabelledPair& pair : p.problem.pairs) all.push_back({pair.A, pair.B});
  const double length = CharacteristicLength(all);
  std::vector<MlTerm> terms;
  for (size_t m = 0; m < p.problem.pairs.size(); ++m) {
    const LabelledPair& pair = p.problem.pairs[m];
    const NoiseModel& model = models[m];
    terms.push_back({{pair.A, pair.B},
                     pair.x,
                     pair.z,
                     FloorNoise(model, length),
                     model.B.rotation_rad > 0.0 || model.B.translation > 0.0});
  }
  return terms;
}

// -------------------------------------------------------------- starts ---

// The chordal mean of rotations and the mean of translations.
Rigid3 MeanPose(const std::vector<Rigid3>& poses) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const Rigid3& pose : poses) {
    R += pose.rotation;
    t += pose.translation;
  }
  return Rigid3(ProjectToSO3(R), t / static_cast<double>(poses.size()));
}

// The per-pair solutions chained over a spanning tree (header): the edge
// best determined alone first, then every unknown next to a known one.
StatusOr<MlUnknowns> ChainedStart(const Prepared& p, const MeasurementGraph& graph,
                                  const CalibrateOptions& options) {
  MlUnknowns u;
  u.X.assign(p.num_x, Rigid3());
  u.Z.assign(p.num_z, Rigid3());
  std::vector<bool> known_x(p.num_x, false), known_z(p.num_z, false);
  for (int component = 0; component < graph.components; ++component) {
    // The seed: the edge of this component with most measurements whose
    // motion determines X and Z alone.
    int seed = -1;
    for (size_t e = 0; e < graph.edges.size(); ++e) {
      const GraphEdge& edge = graph.edges[e];
      if (graph.x_component[edge.x] != component || edge.measurements < 3) continue;
      const Problem alone = PairProblem(p.problem, edge.x, edge.z);
      if (!CheckObservable(alone.pairs, options.solver.kronecker.observability_tolerance_rad).ok()) {
        continue;
      }
      if (seed < 0 || edge.measurements > graph.edges[seed].measurements) seed = static_cast<int>(e);
    }
    if (seed < 0) {
      return Failure(Status::kDegenerate,
                     "no camera-target pair of the component of " +
                         NameOf(p, true, std::find(graph.x_component.begin(), graph.x_component.end(),
                                                   component) - graph.x_component.begin()) +
                         " determines its X and Z alone, so there is no start");
    }
    const GraphEdge& edge = graph.edges[seed];
    const Solution<KroneckerSummary> start =
        internal::KroneckerCore(PairProblem(p.problem, edge.x, edge.z), options.solver.kronecker);
    if (!start.ok()) return Failure(start.status, "start: " + start.message);
    u.X[edge.x] = start.X;
    u.Z[edge.z] = start.Z;
    known_x[edge.x] = known_z[edge.z] = true;
    for (bool grew = true; grew;) {
      grew = false;
      for (int z = 0; z < p.num_z; ++z) {
        if (known_z[z]) continue;
        std::vector<Rigid3> estimates;
        for (const LabelledPair& pair : p.problem.pairs) {
          if (pair.z == z && known_x[pair.x]) estimates.push_back(pair.A * u.X[pair.x] * pair.B.Inverse());
        }
        if (estimates.empty()) continue;
        u.Z[z] = MeanPose(estimates);
        known_z[z] = grew = true;
      }
      for (int x = 0; x < p.num_x; ++x) {
        if (known_x[x]) continue;
        std::vector<Rigid3> estimates;
        for (const LabelledPair& pair : p.problem.pairs) {
          if (pair.x == x && known_z[pair.z]) estimates.push_back(pair.A.Inverse() * u.Z[pair.z] * pair.B);
        }
        if (estimates.empty()) continue;
        u.X[x] = MeanPose(estimates);
        known_x[x] = grew = true;
      }
    }
  }
  return u;
}

// ---------------------------------------------------------------- solve ---

struct JointFit {
  MlState state;
  std::vector<NoiseModel> models;
  bool noise_estimated = false;
  internal::MlMinimization minimization;
};

JointFit Minimize(const Prepared& p, const MlUnknowns& start, const CalibrateOptions& options) {
  const MlOptions& ml = options.solver.ml;
  JointFit fit;
  fit.models = NoiseModels(p, start, &fit.noise_estimated);
  std::vector<MlTerm> terms = TermsOf(p, fit.models);
  fit.state = internal::StartState(terms, start);
  const int rounds = fit.noise_estimated ? ml.max_noise_rounds : 1;
  internal::MlRho rho;
  rho.loss = ml.loss;
  rho.scale = ml.loss_scale;
  for (int round = 0; round < rounds; ++round) {
    fit.minimization = internal::MinimizeMlObjective(terms, rho, fit.state, ml.max_iterations);
    fit.state = fit.minimization.state;
    if (!fit.noise_estimated) break;
    bool estimated = false;
    const std::vector<NoiseModel> next = NoiseModels(p, fit.state.unknowns, &estimated);
    double change = 0.0;
    for (size_t m = 0; m < next.size(); ++m) {
      change = std::max({change,
                         std::abs(next[m].A.rotation_rad / fit.models[m].A.rotation_rad - 1.0),
                         std::abs(next[m].A.translation / fit.models[m].A.translation - 1.0)});
    }
    fit.models = next;
    terms = TermsOf(p, fit.models);
    if (!(change > 1e-6)) break;
  }
  return fit;
}

LabelledCalibrationReport Report(const Prepared& p, const MeasurementGraph& graph, const JointFit& fit) {
  LabelledCalibrationReport report;
  report.graph = graph;
  report.X = fit.state.unknowns.X;
  report.Z = fit.state.unknowns.Z;
  std::vector<PosePair> all;
  for (const LabelledPair& pair : p.problem.pairs) all.push_back({pair.A, pair.B});
  const double length = CharacteristicLength(all);
  for (size_t m = 0; m < p.problem.pairs.size(); ++m) {
    const LabelledPair& pair = p.problem.pairs[m];
    report.residuals.push_back(PairResiduals({PosePair{pair.A, pair.B}}, report.X[pair.x], report.Z[pair.z])[0]);
  }
  const Eigen::MatrixXd F = internal::MlInformation(TermsOf(p, fit.models), fit.state);
  const int K = p.num_x + p.num_z;
  const InformationInverse<Eigen::Dynamic> inverse = InvertInformation<Eigen::Dynamic>(F);
  // Observability, unknown by unknown, on its marginal (every other unknown
  // a nuisance parameter): the unknown in the X slots of a 12-parameter
  // information whose Z slots are a unit placeholder (AssessObservability
  // judges the first 12; only the X part is read).
  for (int k = 0; k < K; ++k) {
    const bool is_x = k < p.num_x;
    const int index = is_x ? k : k - p.num_x;
    Eigen::MatrixXd Fk;
    if (!inverse.singular) {
      Fk = Eigen::MatrixXd::Identity(12, 12);
      Fk.topLeftCorner<6, 6>() = inverse.covariance.block<6, 6>(6 * k, 6 * k).inverse();
      const Eigen::Matrix<double, 6, 6> C = inverse.covariance.block<6, 6>(6 * k, 6 * k);
      const UnknownUncertainty u{std::sqrt(C.topLeftCorner<3, 3>().trace()) * kDegPerRad,
                                 std::sqrt(C.bottomRightCorner<3, 3>().trace())};
      (is_x ? report.X_uncertainty : report.Z_uncertainty).push_back(u);
    } else {
      std::vector<int> order;
      for (int j = 0; j < 6; ++j) order.push_back(6 * k + j);
      for (int j = 0; j < 6 * K; ++j) {
        if (j / 6 != k) order.push_back(j);
      }
      Fk = Eigen::MatrixXd::Zero(6 * K + 6, 6 * K + 6);
      for (int a = 0; a < 6 * K; ++a) {
        for (int b = 0; b < 6 * K; ++b) Fk(a < 6 ? a : a + 6, b < 6 ? b : b + 6) = F(order[a], order[b]);
      }
      Fk.block<6, 6>(6, 6).setIdentity();
    }
    const Observability o = AssessObservability(Fk, length);
    for (const UndeterminedDirection& d : o.undetermined) {
      if (d.part != PosePart::kRotationX && d.part != PosePart::kTranslationX) continue;
      PoseFrames frames;
      frames.x_from = is_x ? "flange" : "base";
      frames.x_to = is_x ? "sensor" : "world";
      const std::string text = DescribeUndetermined(d, length, frames);
      const std::string part = d.part == PosePart::kRotationX ? "rotation" : "translation";
      const std::string prefix = "the " + part + " of X";
      return Failure(Status::kDegenerate,
                     "the " + part + " of " + NameOf(p, is_x, index) + text.substr(prefix.size()));
    }
  }
  if (!inverse.singular) report.covariance = inverse.covariance;
  report.MarkOk();
  return report;
}

}  // namespace

LabelledCalibrationReport CalibrateLabelled(const LabelledProblem& problem,
                                            const CalibrateOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  if (const Check check = CheckLabelledProblem(problem); !check.ok()) return check;
  if (options.method != Method::kMl) {
    return Failure(Status::kInvalidOptions,
                   std::string("method '") + MethodToString(options.method) +
                       "' solves one camera-target pair; with labelled unknowns use " +
                       OptionWithValue("method", "ml", options.caller));
  }
  for (const auto& [asked, name] : {std::pair{options.robust, "robust"}, std::pair{options.certify, "certify"}}) {
    if (asked) {
      return Failure(Status::kInvalidOptions, FlagName(name, options.caller) +
                                                  " is not available with labelled unknowns (x, z labels): "
                                                  "solve without it");
    }
  }
  if (options.repeat != 1) {
    return Failure(Status::kInvalidOptions,
                   OptionWithValue("repeat", std::to_string(options.repeat), options.caller, false) +
                       " is not available with labelled unknowns (x, z labels): solve once");
  }
  const auto begin = std::chrono::steady_clock::now();
  const Prepared p = PrepareLabelled(problem, options);
  const MeasurementGraph graph = GraphOf(p);
  if (const Check check = CheckUnknowns(p); !check.ok()) return check;
  const StatusOr<MlUnknowns> start = ChainedStart(p, graph, options);
  if (!start.ok()) return start.check;
  const JointFit fit = Minimize(p, start.value, options);
  if (!fit.minimization.converged) {
    return Failure(Status::kNoConvergence,
                   "ml: the joint solve did not reach a minimum in " +
                       std::to_string(fit.minimization.iterations) + " iterations");
  }
  LabelledCalibrationReport report = Report(p, graph, fit);
  if (!report.ok()) return report;
  report.method = options.method;
  report.rigid_cell = true;
  report.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  if (graph.components > 1) {
    report.warnings.push_back("the measurement graph has " + std::to_string(graph.components) +
                              " components that share no unknown; each is solved alone, and their "
                              "frames are not tied together");
  }
  for (const std::string& w : LabelTypoWarnings(problem)) report.warnings.push_back(w);
  if (fit.noise_estimated) {
    report.warnings.push_back(
        "no noise model for some measurements: weights estimated from the residuals of each "
        "camera-target pair");
  }
  return report;
}

}  // namespace axzb
