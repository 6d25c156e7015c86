#include "axzb/solvers/internal/ml_objective.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>

#include "axzb/core/so3.h"
#include "axzb/model/noise.h"
#include "axzb/model/residual.h"

namespace axzb::internal {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

// The per-axis variances of one side, as a diagonal.
Vector6d Variances(const NoiseLevel& level) {
  Vector6d v;
  v.head<3>().setConstant(level.rotation_rad * level.rotation_rad);
  v.tail<3>().setConstant(level.translation * level.translation);
  return v;
}

Rigid3 Retract(const Rigid3& T, const Vector6d& d) {
  return Rigid3(T.rotation * ExpSO3(d.head<3>()), T.translation + d.tail<3>());
}

// r_B = B^ (-) B: the nuisance's own residual (its noise, up to sign).
Vector6d NuisanceResidual(const Rigid3& B_hat, const Rigid3& B) {
  Vector6d r;
  r.head<3>() = LogSO3(B.rotation.transpose() * B_hat.rotation);
  r.tail<3>() = B_hat.translation - B.translation;
  return r;
}

// One term at its current B^: whitened e' and J (S = L L^T), and s.
struct WhitenedTerm {
  Vector6d r;
  Matrix6x12d G;
  double s = 0.0;
};

// The Woodbury quantities of a term at (X, Z, B^).
struct TermModel {
  PairLinearization lin;
  Matrix6d K = Matrix6d::Zero();
  Matrix6d JrB_inverse = Matrix6d::Identity();
  Vector6d r_B = Vector6d::Zero();
  Vector6d e_prime = Vector6d::Zero();
  Matrix6d S = Matrix6d::Zero();
};

TermModel ModelOf(const MlTerm& term, const Rigid3& X, const Rigid3& Z, const Rigid3& B_hat) {
  TermModel m;
  m.lin = LinearizePair(PosePair{term.pair.A, B_hat}, X, Z);
  const Vector6d var_a = Variances(term.noise.A);
  m.S = var_a.asDiagonal();
  m.e_prime = m.lin.residual;
  if (!term.noisy_b) return m;
  m.r_B = NuisanceResidual(B_hat, term.pair.B);
  m.JrB_inverse.topLeftCorner<3, 3>() = RightJacobianSO3(m.r_B.head<3>());
  m.K = m.lin.b_jacobian;
  m.K.leftCols<3>() = m.lin.b_jacobian.leftCols<3>() * m.JrB_inverse.topLeftCorner<3, 3>();
  m.e_prime = m.lin.residual - m.K * m.r_B;
  const Matrix6d KD = m.K * Variances(term.noise.B).asDiagonal();
  m.S.noalias() += KD.lazyProduct(m.K.transpose());
  return m;
}

// L^-1 for S = L L^T: the Cholesky factor and its inverse by forward
// substitution, at fixed size (Eigen's LLT and triangular solves take
// general loops for a 6x6).
Matrix6d InverseCholeskyFactor(const Matrix6d& S) {
  double L[6][6] = {};
  double inverse_diagonal[6];
  for (int j = 0; j < 6; ++j) {
    double d = S(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    L[j][j] = std::sqrt(d);
    inverse_diagonal[j] = 1.0 / L[j][j];
    for (int i = j + 1; i < 6; ++i) {
      double sum = S(i, j);
      for (int k = 0; k < j; ++k) sum -= L[i][k] * L[j][k];
      L[i][j] = sum * inverse_diagonal[j];
    }
  }
  Matrix6d W = Matrix6d::Zero();
  for (int j = 0; j < 6; ++j) {
    W(j, j) = inverse_diagonal[j];
    for (int i = j + 1; i < 6; ++i) {
      double sum = 0.0;
      for (int k = j; k < i; ++k) sum += L[i][k] * W(k, j);
      W(i, j) = -sum * inverse_diagonal[i];
    }
  }
  return W;
}

// Optimizes B^ of one term for (X, Z) (header) and returns its whitened
// linearization at the fixed point.
WhitenedTerm SettleTerm(const MlTerm& term, const Rigid3& X, const Rigid3& Z, Rigid3* B_hat,
                        int max_steps) {
  WhitenedTerm w;
  TermModel m = ModelOf(term, X, Z, *B_hat);
  if (!term.noisy_b) {
    // S = Sigma_A is diagonal.
    const Vector6d inverse_sd = Variances(term.noise.A).cwiseSqrt().cwiseInverse();
    w.r = inverse_sd.cwiseProduct(m.e_prime);
    w.G = inverse_sd.asDiagonal() * m.lin.jacobian;
    w.s = w.r.squaredNorm();
    return w;
  }
  const Vector6d var_b = Variances(term.noise.B);
  const Vector6d inverse_sd_b = var_b.cwiseSqrt().cwiseInverse();
  Matrix6d W = InverseCholeskyFactor(m.S);
  for (int iteration = 0; iteration < max_steps; ++iteration) {
    // r_B <- -Sigma_B K^T S^-1 e', S^-1 = W^T W.
    const Vector6d u = -var_b.cwiseProduct(m.K.transpose() * (W.transpose() * (W * m.e_prime)));
    Vector6d step = u - m.r_B;
    step.head<3>() = m.JrB_inverse.topLeftCorner<3, 3>() * step.head<3>().eval();
    if (!step.allFinite()) break;
    *B_hat = Retract(*B_hat, step);
    if (step.cwiseProduct(inverse_sd_b).norm() < 1e-9) break;
    m = ModelOf(term, X, Z, *B_hat);
    W = InverseCholeskyFactor(m.S);
  }
  w.r = W * m.e_prime;
  w.G.noalias() = W.lazyProduct(m.lin.jacobian);
  w.s = w.r.squaredNorm();
  return w;
}

int NumUnknowns(const MlState& state) {
  return static_cast<int>(state.unknowns.X.size() + state.unknowns.Z.size());
}

// Profile at `state` with every term's whitened linearization.
// max_steps Gauss-Newton steps of each B^ at most: 12 settle it; 0 gives
// the first-order linearization at the current B^.
double Settle(const std::vector<MlTerm>& terms, const MlRho& rho, MlState* state,
              std::vector<WhitenedTerm>* whitened, int max_steps = 12) {
  whitened->resize(terms.size());
  double objective = 0.0;
  for (size_t m = 0; m < terms.size(); ++m) {
    const MlTerm& term = terms[m];
    (*whitened)[m] = SettleTerm(term, state->unknowns.X[term.x], state->unknowns.Z[term.z],
                                &state->B_hat[m], max_steps);
    objective += rho.Value((*whitened)[m].s);
  }
  return 0.5 * objective;
}

// The normal equations sum w J^T S^-1 J, sum w J^T S^-1 e' in the layout of
// MlInformation, w = rho'(s) (1 when `unit_weights`).
void Normal(const std::vector<MlTerm>& terms, const std::vector<WhitenedTerm>& whitened,
            const MlRho& rho, int num_x, bool unit_weights, Eigen::MatrixXd* H, Eigen::VectorXd* g) {
  for (size_t m = 0; m < terms.size(); ++m) {
    const WhitenedTerm& w = whitened[m];
    const double weight = unit_weights ? 1.0 : rho.Derivative(w.s);
    Matrix12d h;
    h.noalias() = weight * w.G.transpose().lazyProduct(w.G);
    const Vector12d gm = weight * (w.G.transpose() * w.r);
    const int at[2] = {6 * terms[m].x, 6 * (num_x + terms[m].z)};
    for (int a = 0; a < 2; ++a) {
      g->segment<6>(at[a]) += gm.segment<6>(6 * a);
      for (int b = 0; b < 2; ++b) H->block<6, 6>(at[a], at[b]) += h.block<6, 6>(6 * a, 6 * b);
    }
  }
}

// The offset of an unknown's (w, v) in the layout of MlInformation.
int OffsetOf(bool x_side, int k, int num_x) { return 6 * (x_side ? k : num_x + k); }

// A tie whitened by its spread: r = Sigma^-1/2 d and the derivatives.
struct WhitenedTie {
  Vector6d r;
  Matrix6d G_member, G_center;
};

WhitenedTie WhitenTie(const MlTie& tie, const MlUnknowns& u) {
  const MlTieLinearization lin = LinearizeTie(tie, u);
  const Vector6d inverse_sd = Variances(tie.spread).cwiseSqrt().cwiseInverse();
  return {inverse_sd.cwiseProduct(lin.deviation), inverse_sd.asDiagonal() * lin.d_member,
          inverse_sd.asDiagonal() * lin.d_center};
}

// 1/2 sum of the ties' d^T Sigma^-1 d.
double TiesObjective(const std::vector<MlTie>& ties, const MlUnknowns& u) {
  double sum = 0.0;
  for (const MlTie& tie : ties) sum += WhitenTie(tie, u).r.squaredNorm();
  return 0.5 * sum;
}

// The ties' terms of the normal equations (prior: no loss weight).
void NormalOfTies(const std::vector<MlTie>& ties, const MlUnknowns& u, Eigen::MatrixXd* H,
                  Eigen::VectorXd* g) {
  const int num_x = static_cast<int>(u.X.size());
  for (const MlTie& tie : ties) {
    const WhitenedTie w = WhitenTie(tie, u);
    const int at[2] = {OffsetOf(tie.x_side, tie.member, num_x), OffsetOf(tie.x_side, tie.center, num_x)};
    const Matrix6d* G[2] = {&w.G_member, &w.G_center};
    for (int a = 0; a < 2; ++a) {
      g->segment<6>(at[a]) += G[a]->transpose() * w.r;
      for (int b = 0; b < 2; ++b) H->block<6, 6>(at[a], at[b]) += G[a]->transpose() * *G[b];
    }
  }
}

// The normal equations of one iteration, H x = b and the damped
// (H + lambda diag(d)) x = b: dense LDL^T with pivoting, or with ties
// simplicial sparse LDL^T (header), its ordering and pattern analysed once
// for every damping. A solution is not finite when the matrix cannot be
// factored.
class NormalSystem {
 public:
  NormalSystem(const Eigen::MatrixXd& H, bool sparse) : H_(H), sparse_(sparse) {
    if (!sparse_) return;
    Hs_ = H.sparseView();
    ldlt_.analyzePattern(Hs_);
  }

  Eigen::VectorXd Solve(const Eigen::VectorXd& b) {
    if (!sparse_) return H_.ldlt().solve(b);
    return Factored(Hs_, b);
  }

  Eigen::VectorXd SolveDamped(const Eigen::VectorXd& b, double lambda, const Eigen::VectorXd& d) {
    if (!sparse_) {
      Eigen::MatrixXd damped = H_;
      damped.diagonal() += lambda * d;
      return damped.ldlt().solve(b);
    }
    Eigen::SparseMatrix<double> damped = Hs_;
    for (int i = 0; i < damped.rows(); ++i) damped.coeffRef(i, i) += lambda * d(i);
    return Factored(damped, b);
  }

  // x^T H x.
  double Quadratic(const Eigen::VectorXd& x) const { return sparse_ ? x.dot(Hs_ * x) : x.dot(H_ * x); }

 private:
  Eigen::VectorXd Factored(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& b) {
    ldlt_.factorize(M);
    if (ldlt_.info() != Eigen::Success) return Eigen::VectorXd::Constant(b.size(), NAN);
    return ldlt_.solve(b);
  }

  const Eigen::MatrixXd& H_;
  const bool sparse_;
  Eigen::SparseMatrix<double> Hs_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

MlUnknowns Step(const MlUnknowns& u, const Eigen::VectorXd& delta) {
  MlUnknowns out = u;
  const int num_x = static_cast<int>(u.X.size());
  for (int k = 0; k < num_x; ++k) out.X[k] = Retract(u.X[k], delta.segment<6>(6 * k));
  for (size_t k = 0; k < u.Z.size(); ++k) {
    out.Z[k] = Retract(u.Z[k], delta.segment<6>(6 * (num_x + static_cast<int>(k))));
  }
  return out;
}

}  // namespace

MlTieLinearization LinearizeTie(const MlTie& tie, const MlUnknowns& unknowns) {
  const std::vector<Rigid3>& side = tie.x_side ? unknowns.X : unknowns.Z;
  const Rigid3& center = side[tie.center];
  const Rigid3& member = side[tie.member];
  MlTieLinearization lin;
  lin.deviation.head<3>() = LogSO3(center.rotation.transpose() * member.rotation);
  lin.deviation.tail<3>() = member.translation - center.translation;
  const Eigen::Matrix3d inverse_jr = InverseRightJacobianSO3(lin.deviation.head<3>());
  lin.d_member.setIdentity();
  lin.d_member.topLeftCorner<3, 3>() = inverse_jr;
  lin.d_center = -Matrix6d::Identity();
  lin.d_center.topLeftCorner<3, 3>() = -inverse_jr.transpose();
  return lin;
}

double MlRho::Value(double s) const {
  const double a2 = scale * scale;
  switch (loss) {
    case MlLoss::kNone: return s;
    case MlLoss::kHuber: return s <= a2 ? s : 2.0 * scale * std::sqrt(s) - a2;
    case MlLoss::kCauchy: return a2 * std::log1p(s / a2);
  }
  return s;
}

double MlRho::Derivative(double s) const {
  const double a2 = scale * scale;
  switch (loss) {
    case MlLoss::kNone: return 1.0;
    case MlLoss::kHuber: return s <= a2 ? 1.0 : scale / std::sqrt(s);
    case MlLoss::kCauchy: return 1.0 / (1.0 + s / a2);
  }
  return 1.0;
}

std::vector<MlTerm> TermsOf(const std::vector<PosePair>& pairs, const NoiseModel& noise) {
  const NoiseModel floored = FloorNoise(noise, CharacteristicLength(pairs));
  const bool noisy_b = noise.B.rotation_rad > 0.0 || noise.B.translation > 0.0;
  std::vector<MlTerm> terms;
  terms.reserve(pairs.size());
  for (const PosePair& pair : pairs) terms.push_back({pair, 0, 0, floored, noisy_b});
  return terms;
}

MlState StartState(const std::vector<MlTerm>& terms, const MlUnknowns& unknowns) {
  MlState state;
  state.unknowns = unknowns;
  for (const MlTerm& term : terms) state.B_hat.push_back(term.pair.B);
  return state;
}

double ProfileObjective(const std::vector<MlTerm>& terms, const MlRho& rho, MlState* state,
                        std::vector<double>* s) {
  std::vector<WhitenedTerm> whitened;
  const double objective = Settle(terms, rho, state, &whitened);
  if (s) {
    s->clear();
    for (const WhitenedTerm& w : whitened) s->push_back(w.s);
  }
  return objective;
}

MlMinimization MinimizeMlObjective(const std::vector<MlTerm>& terms, const MlRho& rho,
                                   MlState start, int max_iterations, const std::vector<MlTie>& ties,
                                   bool polish) {
  const int num_x = static_cast<int>(start.unknowns.X.size());
  const int p = 6 * NumUnknowns(start);
  const bool sparse = !ties.empty();
  MlMinimization out;
  out.state = std::move(start);
  std::vector<WhitenedTerm> whitened;
  double objective = Settle(terms, rho, &out.state, &whitened) + TiesObjective(ties, out.state.unknowns);
  out.start_objective = objective;

  double length2 = 0.0;
  for (const MlTerm& term : terms) {
    length2 += term.pair.A.translation.squaredNorm() + term.pair.B.translation.squaredNorm();
  }
  const double length = terms.empty() || length2 == 0.0 ? 1.0 : std::sqrt(length2 / (2.0 * terms.size()));
  double lambda = 1e-4;
  for (;;) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
    Normal(terms, whitened, rho, num_x, false, &H, &g);
    NormalOfTies(ties, out.state.unknowns, &H, &g);
    NormalSystem normal(H, sparse);
    const Eigen::VectorXd newton_step = normal.Solve(g);
    out.decrement = newton_step.allFinite() ? 0.5 * std::max(0.0, g.dot(newton_step)) : INFINITY;
    out.converged = out.decrement <= kMlDecrementTolerance * (1.0 + objective);
    // Converged; iterate on to rounding (cheap Gauss-Newton steps) so that
    // the answer does not depend on the start, the pair order or the unit.
    const double rounding = 1e-24 * (1.0 + objective);
    if (out.decrement <= rounding || (out.converged && !polish)) break;
    if (out.iterations >= max_iterations) break;
    const Eigen::VectorXd diagonal = H.diagonal().cwiseMax(1e-12 * H.diagonal().maxCoeff());
    bool accepted = false;
    while (lambda < 1e12) {
      const Eigen::VectorXd delta = -normal.SolveDamped(g, lambda, diagonal);
      if (!delta.allFinite()) {
        lambda *= 5.0;
        continue;
      }
      // Converged, a damped step whose predicted decrease is below rounding
      // ends the polishing (larger damping only shrinks it further).
      if (out.converged && -(g.dot(delta) + 0.5 * normal.Quadratic(delta)) <= rounding) break;
      MlState trial = out.state;
      trial.unknowns = Step(out.state.unknowns, delta);
      std::vector<WhitenedTerm> trial_whitened;
      const double trial_objective =
          Settle(terms, rho, &trial, &trial_whitened) + TiesObjective(ties, trial.unknowns);
      if (std::isfinite(trial_objective) && trial_objective < objective) {
        out.state = std::move(trial);
        whitened = std::move(trial_whitened);
        objective = trial_objective;
        lambda = std::max(lambda / 3.0, 1e-10);
        accepted = true;
        break;
      }
      lambda *= 5.0;
    }
    if (!accepted) {
      // No step lowers the objective: at rounding when the Newton step itself
      // is below rounding of the parameters (exact data), else stuck.
      double rotation = 0.0, translation = 0.0;
      for (int k = 0; k < p / 6; ++k) {
        rotation = std::max(rotation, newton_step.segment<3>(6 * k).norm());
        translation = std::max(translation, newton_step.segment<3>(6 * k + 3).norm());
      }
      out.converged = out.converged || (rotation <= 1e-10 && translation <= 1e-10 * length);
      break;
    }
    ++out.iterations;
  }
  out.objective = objective;
  return out;
}

MlUnknowns GaussNewtonLanding(const std::vector<MlTerm>& terms, const MlRho& rho, MlState start) {
  const int p = 6 * NumUnknowns(start);
  std::vector<WhitenedTerm> whitened;
  Settle(terms, rho, &start, &whitened, 0);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  Normal(terms, whitened, rho, static_cast<int>(start.unknowns.X.size()), false, &H, &g);
  const Eigen::VectorXd delta = -H.ldlt().solve(g);
  if (!delta.allFinite()) return start.unknowns;
  return Step(start.unknowns, delta);
}

Eigen::MatrixXd MlInformation(const std::vector<MlTerm>& terms, const MlState& state,
                              const std::vector<MlTie>& ties) {
  const int p = 6 * NumUnknowns(state);
  MlState settled = state;
  std::vector<WhitenedTerm> whitened;
  Settle(terms, MlRho(), &settled, &whitened);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  Normal(terms, whitened, MlRho(), static_cast<int>(state.unknowns.X.size()), true, &H, &g);
  NormalOfTies(ties, state.unknowns, &H, &g);
  return H;
}

}  // namespace axzb::internal
