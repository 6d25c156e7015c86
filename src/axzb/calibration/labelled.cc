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

// Which X and Z of the unknowns each measurement uses, indices into
// MlUnknowns::X and ::Z: its labels' (the strict model), or its pair's own
// (partial pooling).
struct Assignment {
  std::vector<int> x, z;  // per measurement
};

Assignment SharedAssignment(const Prepared& p) {
  Assignment a;
  for (const LabelledPair& pair : p.problem.pairs) {
    a.x.push_back(pair.x);
    a.z.push_back(pair.z);
  }
  return a;
}

// --------------------------------------------------------------- noise ---

// Each measurement's noise model: its labels' or the default; without any,
// estimated per camera-target pair from the residuals at the X and Z that
// `at` assigns it (the estimate over every measurement for pairs of fewer
// than 4 measurements).
std::vector<NoiseModel> NoiseModels(const Prepared& p, const MlUnknowns& u, const Assignment& at,
                                    bool* estimated) {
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
    const Vector6d e = PairError({pair.A, pair.B}, u.X[at.x[m]], u.Z[at.z[m]]);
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
      model = EstimateNoise(pairs, u.X[at.x[members[0]]], u.Z[at.z[members[0]]]);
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

std::vector<MlTerm> TermsOf(const Prepared& p, const std::vector<NoiseModel>& models, const Assignment& at) {
  std::vector<PosePair> all;
  for (const LabelledPair& pair : p.problem.pairs) all.push_back({pair.A, pair.B});
  const double length = CharacteristicLength(all);
  std::vector<MlTerm> terms;
  for (size_t m = 0; m < p.problem.pairs.size(); ++m) {
    const LabelledPair& pair = p.problem.pairs[m];
    const NoiseModel& model = models[m];
    terms.push_back({{pair.A, pair.B},
                     at.x[m],
                     at.z[m],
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
  const Assignment at = SharedAssignment(p);
  JointFit fit;
  fit.models = NoiseModels(p, start, at, &fit.noise_estimated);
  std::vector<MlTerm> terms = TermsOf(p, fit.models, at);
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
    const std::vector<NoiseModel> next = NoiseModels(p, fit.state.unknowns, at, &estimated);
    double change = 0.0;
    for (size_t m = 0; m < next.size(); ++m) {
      change = std::max({change,
                         std::abs(next[m].A.rotation_rad / fit.models[m].A.rotation_rad - 1.0),
                         std::abs(next[m].A.translation / fit.models[m].A.translation - 1.0)});
    }
    fit.models = next;
    terms = TermsOf(p, fit.models, at);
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
  const Eigen::MatrixXd F = internal::MlInformation(TermsOf(p, fit.models, SharedAssignment(p)), fit.state);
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

// ------------------------------------------------------------- pooling ---

constexpr int kMaxPoolingRounds = 60;

// The unknowns of the pooled model (header): MlUnknowns::X holds the shared
// X_0..X_{Kx-1}, then the own X_e of every camera-target pair e (graph.edges
// order) whose X label is in two pairs or more; a pair whose X label is in
// no other pair uses the shared X (its deviation cannot be told apart from
// it). Likewise Z. One tie per own unknown, to its label's shared one.
struct PooledLayout {
  Assignment at;
  int num_x = 0, num_z = 0;                // sizes of MlUnknowns::X, ::Z
  std::vector<int> x_of_edge, z_of_edge;   // per edge, into MlUnknowns::X, ::Z
  std::vector<internal::MlTie> ties;       // spreads set per round
  std::vector<int> tie_edge;               // per tie
};

PooledLayout LayoutOf(const Prepared& p, const MeasurementGraph& graph) {
  PooledLayout layout;
  std::vector<int> x_pairs(p.num_x, 0), z_pairs(p.num_z, 0);
  for (const GraphEdge& edge : graph.edges) {
    ++x_pairs[edge.x];
    ++z_pairs[edge.z];
  }
  layout.num_x = p.num_x;
  layout.num_z = p.num_z;
  std::map<std::pair<int, int>, int> edge_index;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const GraphEdge& edge = graph.edges[e];
    edge_index[{edge.x, edge.z}] = static_cast<int>(e);
    layout.x_of_edge.push_back(x_pairs[edge.x] > 1 ? layout.num_x++ : edge.x);
    layout.z_of_edge.push_back(z_pairs[edge.z] > 1 ? layout.num_z++ : edge.z);
    if (x_pairs[edge.x] > 1) {
      layout.ties.push_back({true, edge.x, layout.x_of_edge.back(), {}});
      layout.tie_edge.push_back(static_cast<int>(e));
    }
    if (z_pairs[edge.z] > 1) {
      layout.ties.push_back({false, edge.z, layout.z_of_edge.back(), {}});
      layout.tie_edge.push_back(static_cast<int>(e));
    }
  }
  for (const LabelledPair& pair : p.problem.pairs) {
    const int e = edge_index.at({pair.x, pair.z});
    layout.at.x.push_back(layout.x_of_edge[e]);
    layout.at.z.push_back(layout.z_of_edge[e]);
  }
  return layout;
}

// The posterior covariance C = F^-1 of the pooled model at its mode (F:
// MlInformation with the ties; the Laplace approximation), by the Schur
// complement on the shared unknowns S: a pair's own unknowns (its group g)
// are in its measurements and its ties only, so
//     C_SS = (F_SS - sum_g F_Sg F_gg^-1 F_gS)^-1,   C_gS = -F_gg^-1 F_gS C_SS,
//     C_gg = F_gg^-1 + F_gg^-1 F_gS C_SS F_Sg F_gg^-1,
// and a tie's deviation d has Cov(d) = D C_(m,c) D^T, D = [D_member D_center]
// (ml_objective.h).
struct PooledPosterior {
  InformationInverse<Eigen::Dynamic> shared;  // over X_0..X_{Kx-1}, Z_0..Z_{Kz-1}
  std::vector<Matrix6d> own_x, own_z;         // per edge
  std::vector<Matrix6d> deviation;            // per tie
};

PooledPosterior Posterior(const Prepared& p, const PooledLayout& layout, const Eigen::MatrixXd& F,
                          const MlUnknowns& u) {
  // Offsets in F's layout (MlInformation) and in S's.
  const auto in_F = [&](bool x_side, int k) { return 6 * (x_side ? k : layout.num_x + k); };
  const auto in_S = [&](bool x_side, int k) { return 6 * (x_side ? k : p.num_x + k); };
  const auto append_block = [](int at, std::vector<int>* indices) {
    for (int j = 0; j < 6; ++j) indices->push_back(at + j);
  };
  std::vector<int> S;
  for (int k = 0; k < p.num_x; ++k) append_block(in_F(true, k), &S);
  for (int k = 0; k < p.num_z; ++k) append_block(in_F(false, k), &S);
  const size_t E = layout.x_of_edge.size();
  // Per edge: its group's indices and where its own X and Z sit in it (-1: shared).
  std::vector<std::vector<int>> groups(E);
  std::vector<int> x_in_group(E, -1), z_in_group(E, -1);
  for (size_t e = 0; e < E; ++e) {
    if (layout.x_of_edge[e] >= p.num_x) {
      x_in_group[e] = static_cast<int>(groups[e].size());
      append_block(in_F(true, layout.x_of_edge[e]), &groups[e]);
    }
    if (layout.z_of_edge[e] >= p.num_z) {
      z_in_group[e] = static_cast<int>(groups[e].size());
      append_block(in_F(false, layout.z_of_edge[e]), &groups[e]);
    }
  }
  Eigen::MatrixXd reduced = F(S, S);
  std::vector<Eigen::MatrixXd> F_gg_inverse(E), W(E);
  for (size_t e = 0; e < E; ++e) {
    if (groups[e].empty()) continue;
    const Eigen::MatrixXd F_gg = F(groups[e], groups[e]);
    const Eigen::MatrixXd F_gS = F(groups[e], S);
    F_gg_inverse[e] = F_gg.ldlt().solve(Eigen::MatrixXd::Identity(F_gg.rows(), F_gg.cols()));
    W[e] = F_gg_inverse[e] * F_gS;
    reduced -= F_gS.transpose() * W[e];
  }
  PooledPosterior post;
  post.shared = InvertInformation<Eigen::Dynamic>(Eigen::MatrixXd(0.5 * (reduced + reduced.transpose())));
  if (post.shared.singular) return post;
  const Eigen::MatrixXd& C = post.shared.covariance;
  std::vector<Eigen::MatrixXd> C_gg(E), C_gS(E);
  for (size_t e = 0; e < E; ++e) {
    if (!groups[e].empty()) {
      C_gS[e] = -W[e] * C;
      C_gg[e] = F_gg_inverse[e] + W[e] * C * W[e].transpose();
    }
    const int x = layout.x_of_edge[e], z = layout.z_of_edge[e];
    post.own_x.push_back(x_in_group[e] >= 0 ? Matrix6d(C_gg[e].block<6, 6>(x_in_group[e], x_in_group[e]))
                                            : Matrix6d(C.block<6, 6>(in_S(true, x), in_S(true, x))));
    post.own_z.push_back(z_in_group[e] >= 0 ? Matrix6d(C_gg[e].block<6, 6>(z_in_group[e], z_in_group[e]))
                                            : Matrix6d(C.block<6, 6>(in_S(false, z), in_S(false, z))));
  }
  for (size_t t = 0; t < layout.ties.size(); ++t) {
    const internal::MlTie& tie = layout.ties[t];
    const int e = layout.tie_edge[t];
    const int m = tie.x_side ? x_in_group[e] : z_in_group[e];
    const int c = in_S(tie.x_side, tie.center);
    const internal::MlTieLinearization lin = internal::LinearizeTie(tie, u);
    const Matrix6d cross = lin.d_member * C_gS[e].block<6, 6>(m, c) * lin.d_center.transpose();
    post.deviation.push_back(lin.d_member * C_gg[e].block<6, 6>(m, m) * lin.d_member.transpose() +
                             lin.d_center * C.block<6, 6>(c, c) * lin.d_center.transpose() + cross +
                             cross.transpose());
  }
  return post;
}

// The search of one spread tau (header) in u = log tau^2 for the fixed point
// of the EM update tau^2 <- G(tau^2): h(u) = log(G / tau^2) = 0, h
// decreasing in u. A secant step on h where its slope is negative (the EM
// map's rate r gives h' = r - 1 in (-1, 0): the step -h / h' is the EM step
// h accelerated), the EM step h otherwise, at most a factor e^3 in tau^2;
// once h has been seen on both sides of 0, steps stay inside that bracket
// (else its midpoint). Towards a boundary at tau = 0, h ~ -c tau^2 (small,
// and secant steps of about -1 that would never end): straight to lo, the
// floor. At lo with h <= 0 the spread is at the boundary: zero, the strict
// model. Settled when the next step is below a quarter of the standard error
// of log tau^2, sqrt(2 / gamma) (gamma: the number of deviation axes the
// data determine, sum 1 - Var(d) / tau^2; MacKay 1992, "Bayesian
// interpolation"), or 5e-3: finer than that the data do not tell.
struct SpreadSearch {
  double u = 0.0, lo = 0.0, hi = 0.0;
  bool settled = false;
  bool at_zero = false;

  // h at u, and gamma (the number of deviation axes the data determine).
  void Update(double h, double gamma) {
    if (h > 0.0) {
      below_ = std::max(below_, u);
    } else {
      above_ = std::min(above_, u);
    }
    double step = h;
    if (has_previous_ && u != u_previous_) {
      const double slope = (h - h_previous_) / (u - u_previous_);
      if (slope < 0.0) step = -h / slope;
    }
    step = std::clamp(step, -3.0, 3.0);
    if (h < 0.0 && h > -0.05 && step < -0.5 && below_ == -INFINITY) step = lo - u;
    double next = std::clamp(u + step, lo, hi);
    if (!(next > below_ && next < above_) && below_ > -INFINITY && above_ < INFINITY) {
      next = 0.5 * (below_ + above_);
    }
    at_zero = u <= lo && h <= 0.0;
    const double tolerance = std::max(5e-3, 0.25 * std::sqrt(2.0 / std::max(gamma, 1e-12)));
    settled = at_zero || std::abs(next - u) < tolerance || (u >= hi && h >= 0.0) || above_ - below_ < tolerance;
    has_previous_ = true;
    u_previous_ = u;
    h_previous_ = h;
    u = next;
  }
  double Tau() const { return std::exp(0.5 * u); }

 private:
  bool has_previous_ = false;
  double u_previous_ = 0.0, h_previous_ = 0.0;
  double below_ = -INFINITY, above_ = INFINITY;  // h > 0 at below_, h <= 0 at above_
};

struct PooledFit {
  Check check = Check::Ok();
  MlState state;
  PooledLayout layout;
  PooledPosterior posterior;
  NoiseLevel spread;  // per axis, of the last mode; 0 for a part at the boundary
  int rounds = 0;
  bool settled = false;
  bool rigid = false;  // both spreads at the boundary: the strict model
};

// Requires a layout with ties.
PooledFit Pool(const Prepared& p, const MeasurementGraph& graph, const JointFit& strict,
               PooledLayout layout_of_graph, const CalibrateOptions& options) {
  const MlOptions& ml = options.solver.ml;
  PooledFit fit;
  fit.layout = std::move(layout_of_graph);
  PooledLayout& layout = fit.layout;
  // The start: the strict fit, every pair's own unknowns at the shared ones.
  fit.state = strict.state;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    if (layout.x_of_edge[e] >= p.num_x) fit.state.unknowns.X.push_back(strict.state.unknowns.X[graph.edges[e].x]);
    if (layout.z_of_edge[e] >= p.num_z) fit.state.unknowns.Z.push_back(strict.state.unknowns.Z[graph.edges[e].z]);
  }
  std::vector<NoiseModel> models = strict.models;
  // The scale of the search: the measurements' RMS noise per axis.
  double rotation2 = 0.0, translation2 = 0.0;
  for (const NoiseModel& m : models) {
    rotation2 += m.A.rotation_rad * m.A.rotation_rad + m.B.rotation_rad * m.B.rotation_rad;
    translation2 += m.A.translation * m.A.translation + m.B.translation * m.B.translation;
  }
  const double rotation_scale = std::sqrt(rotation2 / models.size());
  const double translation_scale = std::sqrt(translation2 / models.size());
  std::vector<PosePair> all;
  for (const LabelledPair& pair : p.problem.pairs) all.push_back({pair.A, pair.B});
  const double length = CharacteristicLength(all);
  const auto search_of = [](double scale, double hi) {
    SpreadSearch s;
    s.u = std::log(std::pow(3.0 * scale, 2));
    s.lo = std::log(std::pow(1e-2 * scale, 2));
    s.hi = std::max(s.u, std::log(hi * hi));
    return s;
  };
  SpreadSearch rotation = search_of(rotation_scale, 0.5);
  SpreadSearch translation = search_of(translation_scale, std::max(length, 1e3 * translation_scale));
  internal::MlRho rho;
  rho.loss = ml.loss;
  rho.scale = ml.loss_scale;
  // The mode at the ties' spreads from fit.state, and its posterior (false
  // and fit.check set when it fails).
  const auto solve = [&](bool polish) {
    const std::vector<MlTerm> terms = TermsOf(p, models, layout.at);
    const internal::MlMinimization mode =
        internal::MinimizeMlObjective(terms, rho, fit.state, ml.max_iterations, layout.ties, polish);
    if (!mode.converged) {
      fit.check = Failure(Status::kNoConvergence, "ml: the pooled solve did not reach a minimum in " +
                                                      std::to_string(mode.iterations) + " iterations");
      return false;
    }
    fit.state = mode.state;
    fit.posterior =
        Posterior(p, layout, internal::MlInformation(terms, fit.state, layout.ties), fit.state.unknowns);
    if (fit.posterior.shared.singular) {
      fit.check = Failure(Status::kDegenerate, "ml: the pooled model leaves the shared unknowns undetermined");
      return false;
    }
    return true;
  };
  for (fit.rounds = 1; fit.rounds <= kMaxPoolingRounds; ++fit.rounds) {
    const NoiseLevel tau{rotation.Tau(), translation.Tau()};
    for (internal::MlTie& tie : layout.ties) tie.spread = tau;
    if (!solve(false)) return fit;
    // The EM update (header): tau^2 <- mean over the ties' axes of d^2 +
    // Var(d); gamma = sum over them of 1 - Var(d) / tau^2.
    double d2_rotation = 0.0, d2_translation = 0.0, var_rotation = 0.0, var_translation = 0.0;
    for (size_t t = 0; t < layout.ties.size(); ++t) {
      const Vector6d d = internal::LinearizeTie(layout.ties[t], fit.state.unknowns).deviation;
      const Matrix6d& V = fit.posterior.deviation[t];
      var_rotation += V.topLeftCorner<3, 3>().trace();
      var_translation += V.bottomRightCorner<3, 3>().trace();
      d2_rotation += d.head<3>().squaredNorm();
      d2_translation += d.tail<3>().squaredNorm();
    }
    const double axes = 3.0 * layout.ties.size();
    const double tr2 = tau.rotation_rad * tau.rotation_rad, tt2 = tau.translation * tau.translation;
    fit.spread = tau;
    rotation.Update(std::log((d2_rotation + var_rotation) / axes / tr2), axes - var_rotation / tr2);
    translation.Update(std::log((d2_translation + var_translation) / axes / tt2), axes - var_translation / tt2);
    double change = 0.0;
    if (strict.noise_estimated) {
      bool estimated = false;
      const std::vector<NoiseModel> next = NoiseModels(p, fit.state.unknowns, layout.at, &estimated);
      for (size_t m = 0; m < next.size(); ++m) {
        change = std::max({change, std::abs(next[m].A.rotation_rad / models[m].A.rotation_rad - 1.0),
                           std::abs(next[m].A.translation / models[m].A.translation - 1.0)});
      }
      models = next;
    }
    if (rotation.settled && translation.settled && !(change > 1e-4)) {
      fit.settled = true;
      break;
    }
  }
  fit.rounds = std::min(fit.rounds, kMaxPoolingRounds);
  fit.rigid = rotation.at_zero && translation.at_zero;
  // The answer: the mode at the last spreads, iterated on to rounding (so
  // that it does not depend on the start, the pair order or the unit).
  if (!fit.rigid && !solve(true)) return fit;
  if (rotation.at_zero) fit.spread.rotation_rad = 0.0;
  if (translation.at_zero) fit.spread.translation = 0.0;
  return fit;
}

// Every pair's own unknowns when they are the shared ones (the strict model).
std::vector<PairUnknowns> StrictPairUnknowns(const MeasurementGraph& graph, const LabelledCalibrationReport& strict) {
  std::vector<PairUnknowns> out;
  const bool known = strict.X_uncertainty.size() == strict.X.size();
  for (const GraphEdge& edge : graph.edges) {
    out.push_back({edge.x, edge.z, strict.X[edge.x], strict.Z[edge.z],
                   known ? strict.X_uncertainty[edge.x] : UnknownUncertainty{},
                   known ? strict.Z_uncertainty[edge.z] : UnknownUncertainty{}});
  }
  return out;
}

UnknownUncertainty UncertaintyOf(const Matrix6d& C) {
  return {std::sqrt(C.topLeftCorner<3, 3>().trace()) * kDegPerRad, std::sqrt(C.bottomRightCorner<3, 3>().trace())};
}

// The report of the pooled model: the shared unknowns, each pair's own, the
// residuals under the own ones, the covariance of the shared ones.
void ReportPooled(const Prepared& p, const MeasurementGraph& graph, const PooledFit& fit,
                  LabelledCalibrationReport* report) {
  const MlUnknowns& u = fit.state.unknowns;
  const PooledLayout& layout = fit.layout;
  report->X.assign(u.X.begin(), u.X.begin() + p.num_x);
  report->Z.assign(u.Z.begin(), u.Z.begin() + p.num_z);
  report->residuals.clear();
  for (size_t m = 0; m < p.problem.pairs.size(); ++m) {
    const LabelledPair& pair = p.problem.pairs[m];
    report->residuals.push_back(
        PairResiduals({PosePair{pair.A, pair.B}}, u.X[layout.at.x[m]], u.Z[layout.at.z[m]])[0]);
  }
  report->covariance = fit.posterior.shared.covariance;
  report->X_uncertainty.clear();
  report->Z_uncertainty.clear();
  for (int k = 0; k < p.num_x + p.num_z; ++k) {
    const UnknownUncertainty unc = UncertaintyOf(report->covariance.block<6, 6>(6 * k, 6 * k));
    (k < p.num_x ? report->X_uncertainty : report->Z_uncertainty).push_back(unc);
  }
  report->pair_unknowns.clear();
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    report->pair_unknowns.push_back({graph.edges[e].x, graph.edges[e].z, u.X[layout.x_of_edge[e]],
                                     u.Z[layout.z_of_edge[e]], UncertaintyOf(fit.posterior.own_x[e]),
                                     UncertaintyOf(fit.posterior.own_z[e])});
  }
  report->pooling_rotation_deg = fit.spread.rotation_rad * kDegPerRad;
  report->pooling_translation = fit.spread.translation;
  report->pooling_rounds = fit.rounds;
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
  report.rigid_cell = options.rigid_cell;
  std::vector<std::string> pooling_warnings;
  if (!options.rigid_cell) {
    PooledLayout layout = LayoutOf(p, graph);
    if (layout.ties.empty()) {
      report.pair_unknowns = StrictPairUnknowns(graph, report);
      pooling_warnings.push_back(
          "no unknown is in two camera-target pairs or more: how far the pairs deviate from a rigid "
          "cell cannot be estimated, and the strict model is the answer");
    } else {
      const PooledFit pooled = Pool(p, graph, fit, std::move(layout), options);
      if (!pooled.check.ok()) {
        report.pair_unknowns = StrictPairUnknowns(graph, report);
        pooling_warnings.push_back("partial pooling failed (" + pooled.check.message +
                                   "): the strict model is the answer");
      } else if (pooled.rigid) {
        // Both spreads at the boundary: the strict model is the estimate.
        report.pair_unknowns = StrictPairUnknowns(graph, report);
        report.pooling_rounds = pooled.rounds;
      } else {
        ReportPooled(p, graph, pooled, &report);
      }
      if (pooled.check.ok() && !pooled.settled) {
        pooling_warnings.push_back("the pooling spreads did not settle in " + std::to_string(kMaxPoolingRounds) +
                                   " rounds; the last are reported");
      }
    }
  }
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
  report.warnings.insert(report.warnings.end(), pooling_warnings.begin(), pooling_warnings.end());
  return report;
}

}  // namespace axzb
