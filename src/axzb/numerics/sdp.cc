#include "axzb/numerics/sdp.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace axzb {

double SparseSymmetric::QuadraticForm(const Eigen::VectorXd& x) const {
  double sum = 0.0;
  for (const SymmetricEntry& e : entries) {
    sum += (e.row == e.col ? 1.0 : 2.0) * e.value * x(e.row) * x(e.col);
  }
  return sum;
}

Eigen::VectorXd SparseSymmetric::Apply(const Eigen::VectorXd& x) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(x.size());
  for (const SymmetricEntry& e : entries) {
    out(e.row) += e.value * x(e.col);
    if (e.row != e.col) out(e.col) += e.value * x(e.row);
  }
  return out;
}

double SparseSymmetric::Inner(const Eigen::MatrixXd& V) const {
  // trace(A V) = sum_ab A(a, b) V(b, a); also right for a non-symmetric V.
  double sum = 0.0;
  for (const SymmetricEntry& e : entries) {
    sum += e.row == e.col ? e.value * V(e.row, e.row) : e.value * (V(e.row, e.col) + V(e.col, e.row));
  }
  return sum;
}

void SparseSymmetric::AddTo(double scale, Eigen::MatrixXd* V) const {
  for (const SymmetricEntry& e : entries) {
    (*V)(e.row, e.col) += scale * e.value;
    if (e.row != e.col) (*V)(e.col, e.row) += scale * e.value;
  }
}

double SparseSymmetric::FrobeniusNorm() const {
  // Repeated entries add, so sum them up first.
  std::vector<SymmetricEntry> sorted = entries;
  std::sort(sorted.begin(), sorted.end(), [](const SymmetricEntry& a, const SymmetricEntry& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  double sum = 0.0;
  for (size_t k = 0; k < sorted.size();) {
    double v = 0.0;
    size_t l = k;
    for (; l < sorted.size() && sorted[l].row == sorted[k].row && sorted[l].col == sorted[k].col; ++l) {
      v += sorted[l].value;
    }
    sum += (sorted[k].row == sorted[k].col ? 1.0 : 2.0) * v * v;
    k = l;
  }
  return std::sqrt(sum);
}

bool SdpOptions::IsValid(std::string* error) const {
  if (max_iterations < 1) {
    *error = "sdp: max_iterations must be at least 1";
    return false;
  }
  if (!(tolerance > 0.0 && tolerance < 1.0)) {
    *error = "sdp: tolerance must be in (0, 1)";
    return false;
  }
  if (std::isnan(stop_at_dual_objective) || std::isnan(stop_at_primal_objective)) {
    *error = "sdp: the stopping objectives must not be NaN";
    return false;
  }
  return true;
}

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The longest alpha with V + alpha dV positive semidefinite (infinity when
// dV keeps it so for every alpha >= 0); V positive definite.
double MaxStep(const MatrixXd& V, const MatrixXd& dV) {
  const Eigen::LLT<MatrixXd> llt(V);
  if (llt.info() != Eigen::Success) return 0.0;
  const MatrixXd T = llt.matrixL().solve(dV);
  const MatrixXd W = llt.matrixL().solve(T.transpose());
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (W + W.transpose()), Eigen::EigenvaluesOnly)
          .eigenvalues()(0);
  return lambda_min >= 0.0 ? std::numeric_limits<double>::infinity() : -1.0 / lambda_min;
}

// The data scaled to unit norms (C, each A_i), with the columns each A_i
// touches (for the Schur complement).
struct Scaled {
  MatrixXd C;
  std::vector<SparseSymmetric> A;
  VectorXd b;
  double c_scale = 1.0;  // C = c_scale C~
  VectorXd a_scale;      // A_i = a_scale_i A~_i, b_i = a_scale_i b~_i
  std::vector<std::vector<int>> columns;
  // Dense constraints (more than 2n entries each on average): vec A~_i as
  // column i of an n^2 x m matrix, so that A(V) and sum y_i A_i are products.
  bool dense = false;
  MatrixXd packed;
};

Scaled Scale(const SdpProblem& problem) {
  Scaled s;
  const int m = static_cast<int>(problem.A.size());
  const double c_norm = problem.C.norm();
  s.c_scale = c_norm > 0.0 ? c_norm : 1.0;
  s.C = problem.C / s.c_scale;
  s.A = problem.A;
  s.b = problem.b;
  s.a_scale = VectorXd::Ones(m);
  s.columns.resize(m);
  for (int i = 0; i < m; ++i) {
    const double norm = problem.A[i].FrobeniusNorm();
    if (norm > 0.0) s.a_scale(i) = norm;
    for (SymmetricEntry& e : s.A[i].entries) {
      e.value /= s.a_scale(i);
      s.columns[i].push_back(e.row);
      s.columns[i].push_back(e.col);
    }
    s.b(i) /= s.a_scale(i);
    std::sort(s.columns[i].begin(), s.columns[i].end());
    s.columns[i].erase(std::unique(s.columns[i].begin(), s.columns[i].end()), s.columns[i].end());
  }
  const int n = static_cast<int>(problem.C.rows());
  size_t entries = 0;
  for (const SparseSymmetric& a : s.A) entries += a.entries.size();
  s.dense = entries > static_cast<size_t>(m) * n * 2;
  if (s.dense) {
    s.packed = MatrixXd::Zero(n * n, m);
    MatrixXd A(n, n);
    for (int i = 0; i < m; ++i) {
      A.setZero();
      s.A[i].AddTo(1.0, &A);
      s.packed.col(i) = Eigen::Map<const VectorXd>(A.data(), n * n);
    }
  }
  return s;
}

MatrixXd DualSlack(const Scaled& s, const VectorXd& y) {
  if (s.dense) {
    const VectorXd sum = s.packed * y;
    return s.C - Eigen::Map<const MatrixXd>(sum.data(), s.C.rows(), s.C.cols());
  }
  MatrixXd S = s.C;
  for (size_t i = 0; i < s.A.size(); ++i) s.A[i].AddTo(-y(i), &S);
  return S;
}

// Dense constraints: M_ij = <B_i, B_j> with B_i = R^T A_i L^-T, X = R R^T and
// S = L L^T, so M is a Gram matrix formed by matrix products.
MatrixXd DenseSchurComplement(const Scaled& s, const MatrixXd& X, const Eigen::LLT<MatrixXd>& s_llt) {
  const int m = static_cast<int>(s.A.size());
  const int n = static_cast<int>(X.rows());
  const Eigen::LLT<MatrixXd> x_llt(X);
  const MatrixXd Rt = x_llt.matrixU();  // R^T, X = R R^T with R = L_X
  const MatrixXd L_inv_t =
      s_llt.matrixU().solve(MatrixXd::Identity(n, n));  // L^-T = (L^T)^-1
  MatrixXd B(n * n, m);
  for (int i = 0; i < m; ++i) {
    const Eigen::Map<const MatrixXd> A(s.packed.col(i).data(), n, n);
    Eigen::Map<MatrixXd>(B.col(i).data(), n, n).noalias() = Rt * A * L_inv_t;
  }
  return B.transpose() * B;
}

// M_ij = <A_i, X A_j S^-1>, symmetrized.
MatrixXd SchurComplement(const Scaled& s, const MatrixXd& X, const MatrixXd& S_inv,
                         const Eigen::LLT<MatrixXd>& s_llt) {
  const int m = static_cast<int>(s.A.size());
  const int n = static_cast<int>(X.rows());
  if (s.dense) return DenseSchurComplement(s, X, s_llt);
  MatrixXd M(m, m);
  for (int j = 0; j < m; ++j) {
    const std::vector<int>& cols = s.columns[j];
    const int k = static_cast<int>(cols.size());
    // Y = (X A_j) restricted to the columns A_j touches.
    MatrixXd Y = MatrixXd::Zero(n, k);
    for (const SymmetricEntry& e : s.A[j].entries) {
      const int ic = static_cast<int>(std::lower_bound(cols.begin(), cols.end(), e.col) - cols.begin());
      Y.col(ic) += e.value * X.col(e.row);
      if (e.row != e.col) {
        const int ir = static_cast<int>(std::lower_bound(cols.begin(), cols.end(), e.row) - cols.begin());
        Y.col(ir) += e.value * X.col(e.col);
      }
    }
    MatrixXd S_rows(k, n);
    for (int c = 0; c < k; ++c) S_rows.row(c) = S_inv.row(cols[c]);
    const MatrixXd W = Y * S_rows;  // X A_j S^-1
    for (int i = 0; i < m; ++i) M(i, j) = s.A[i].Inner(W);
  }
  return 0.5 * (M + M.transpose());
}

VectorXd ApplyA(const Scaled& s, const MatrixXd& V) {
  if (s.dense) {
    // trace(A V) = sum_ab A(a, b) V(b, a) = <A, V^T>.
    const MatrixXd Vt = V.transpose();
    return s.packed.transpose() * Eigen::Map<const VectorXd>(Vt.data(), Vt.size());
  }
  VectorXd out(s.A.size());
  for (size_t i = 0; i < s.A.size(); ++i) out(i) = s.A[i].Inner(V);
  return out;
}

double Inner(const MatrixXd& U, const MatrixXd& V) { return (U.array() * V.array()).sum(); }

}  // namespace

SdpResult SolveSdp(const SdpProblem& problem, const SdpOptions& options) {
  const int n = static_cast<int>(problem.C.rows());
  const int m = static_cast<int>(problem.A.size());
  const Scaled s = Scale(problem);
  const double b_norm = s.b.norm();

  // CSDP's start: X = 10 alpha I, S = 10 beta I.
  double alpha = 0.0;
  for (int i = 0; i < m; ++i) alpha = std::max(alpha, n * (1.0 + std::abs(s.b(i))) / 2.0);
  const double beta = 2.0 / std::sqrt(static_cast<double>(n));
  MatrixXd X = 10.0 * std::max(alpha, 1.0) * MatrixXd::Identity(n, n);
  VectorXd y = VectorXd::Zero(m);
  MatrixXd S = 10.0 * beta * MatrixXd::Identity(n, n);
  bool dual_feasible = false;
  if (options.dual_start.size() == m) {
    const VectorXd y0 = options.dual_start.cwiseProduct(s.a_scale) / s.c_scale;
    const MatrixXd S0 = DualSlack(s, y0);
    if (y0.allFinite() && Eigen::LLT<MatrixXd>(S0).info() == Eigen::Success) {
      y = y0;
      S = S0;
      dual_feasible = true;
    }
  }

  SdpResult result;
  auto finish = [&](bool converged, bool stopped_early) {
    result.converged = converged;
    result.stopped_early = stopped_early;
    result.X = X;
    result.y = y.cwiseQuotient(s.a_scale) * s.c_scale;
    result.primal_objective = s.c_scale * Inner(s.C, X);
    result.dual_objective = s.c_scale * s.b.dot(y);
    result.primal_infeasibility = (s.b - ApplyA(s, X)).norm() / (1.0 + b_norm);
    result.dual_infeasibility = (DualSlack(s, y) - S).norm() / (1.0 + s.C.norm());
    return result;
  };

  for (result.iterations = 0; result.iterations < options.max_iterations; ++result.iterations) {
    const MatrixXd Rd = DualSlack(s, y) - S;  // C - sum y A - S
    const VectorXd Rp = s.b - ApplyA(s, X);
    const double primal = Inner(s.C, X), dual = s.b.dot(y);
    const double gap = std::abs(primal - dual) / (1.0 + std::abs(primal) + std::abs(dual));
    const double p_inf = Rp.norm() / (1.0 + b_norm);
    const double d_inf = Rd.norm() / (1.0 + s.C.norm());
    if (gap < options.tolerance && p_inf < options.tolerance && d_inf < options.tolerance) {
      return finish(true, false);
    }
    if (p_inf < 1e-8 && s.c_scale * primal <= options.stop_at_primal_objective) {
      return finish(false, true);
    }
    if (s.c_scale * dual >= options.stop_at_dual_objective &&
        Eigen::LLT<MatrixXd>(DualSlack(s, y)).info() == Eigen::Success) {
      return finish(false, true);
    }

    const Eigen::LLT<MatrixXd> s_llt(S);
    if (s_llt.info() != Eigen::Success) break;
    const MatrixXd S_inv = s_llt.solve(MatrixXd::Identity(n, n));
    const double mu = Inner(X, S) / n;
    const Eigen::LLT<MatrixXd> m_llt(SchurComplement(s, X, S_inv, s_llt));
    if (m_llt.info() != Eigen::Success) break;

    const VectorXd rhs_common = s.b + ApplyA(s, X * Rd * S_inv);
    const VectorXd a_S_inv = ApplyA(s, S_inv);
    auto direction = [&](double sigma_mu, const MatrixXd* second_order, MatrixXd* dX, VectorXd* dy,
                         MatrixXd* dS) {
      VectorXd rhs = rhs_common - sigma_mu * a_S_inv;
      if (second_order) rhs += ApplyA(s, *second_order * S_inv);
      *dy = m_llt.solve(rhs);
      *dS = Rd;
      if (s.dense) {
        const VectorXd sum = s.packed * *dy;
        *dS -= Eigen::Map<const MatrixXd>(sum.data(), n, n);
      } else {
        for (int i = 0; i < m; ++i) s.A[i].AddTo(-(*dy)(i), dS);
      }
      MatrixXd D = sigma_mu * S_inv - X - X * *dS * S_inv;
      if (second_order) D -= *second_order * S_inv;
      *dX = 0.5 * (D + D.transpose());
    };

    // Predictor (affine scaling), then Mehrotra's corrector.
    MatrixXd dX, dS;
    VectorXd dy;
    direction(0.0, nullptr, &dX, &dy, &dS);
    const double ap_aff = std::min(1.0, MaxStep(X, dX));
    const double ad_aff = std::min(1.0, MaxStep(S, dS));
    const double mu_aff = Inner(X + ap_aff * dX, S + ad_aff * dS) / n;
    const double sigma = std::clamp(std::pow(mu_aff / mu, 3.0), 0.0, 1.0);
    const MatrixXd second_order = dX * dS;
    direction(sigma * mu, &second_order, &dX, &dy, &dS);
    const double ap = std::min(1.0, 0.95 * MaxStep(X, dX));
    const double ad = std::min(1.0, 0.95 * MaxStep(S, dS));
    if (!(ap > 0.0 && ad > 0.0) || !dX.allFinite() || !dy.allFinite()) break;

    X += ap * dX;
    y += ad * dy;
    S += ad * dS;
    if (dual_feasible) {
      // Keep S = C - sum y A exactly (the direction does, up to rounding).
      const MatrixXd exact = DualSlack(s, y);
      if (Eigen::LLT<MatrixXd>(exact).info() == Eigen::Success) S = exact;
    }
    S = 0.5 * (S + S.transpose());
  }
  return finish(false, false);
}

}  // namespace axzb
