// A small primal-dual interior-point method for semidefinite programs with
// one dense block and sparse symmetric constraint matrices:
//
//     (P)  min <C, X>   s.t.  <A_i, X> = b_i  (i = 1..m),  X >= 0 (PSD)
//     (D)  max b^T y    s.t.  S = C - sum_i y_i A_i >= 0,
//
// <U, V> = trace(U V) for symmetric U, V. The certificate of global
// optimality (certify/) solves two of these: the relaxation of the rotation
// problem (n = 9K + 1, m = 20K + 1, each A_i with a few entries) and the
// choice of Lagrange multipliers (n = 9K, dense A_i).
//
// Method: the HKM search direction (Helmberg, Rendl, Vanderbei, Wolkowicz
// 1996; Kojima, Shindoh, Hara 1997; Monteiro 1997) with Mehrotra's
// predictor-corrector, the choice of CSDP (Borchers 1999, "CSDP, a C library
// for semidefinite programming"), from an infeasible start (X = xi I,
// S = eta I, y = 0) or from a given dual-feasible y. Each iteration forms the
// Schur complement M_ij = <A_i, X A_j S^-1> (from the entries of A_i, so a
// sparse constraint costs O(n^2) per column of A_j it touches), factors it
// by Cholesky and takes the longest steps that keep X and S positive
// definite (times 0.95). The data are scaled first (C and each A_i to unit
// Frobenius norm) and the iterates scaled back.
//
// The constraints must be linearly independent (M is then positive
// definite); the caller owns that. Nothing here is a proof: a caller that
// needs a bound evaluates it from y itself (the dual objective of any y is a
// lower bound of (P) once C - sum y_i A_i is PSD, which the caller checks).
#ifndef AXZB_NUMERICS_SDP_H_
#define AXZB_NUMERICS_SDP_H_

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace axzb {

// One entry of a symmetric matrix, row <= col: the matrix holds `value` at
// (row, col) and at (col, row). Entries may repeat (they add).
struct SymmetricEntry {
  int row = 0;
  int col = 0;
  double value = 0.0;
};

// A sparse symmetric n x n matrix as its upper-triangle entries.
struct SparseSymmetric {
  std::vector<SymmetricEntry> entries;

  // x^T A x.
  double QuadraticForm(const Eigen::VectorXd& x) const;
  // A x.
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const;
  // <A, V> = trace(A V) for a symmetric V.
  double Inner(const Eigen::MatrixXd& V) const;
  // V += scale * A.
  void AddTo(double scale, Eigen::MatrixXd* V) const;
  double FrobeniusNorm() const;
};

struct SdpProblem {
  Eigen::MatrixXd C;                // n x n, symmetric
  std::vector<SparseSymmetric> A;   // m constraint matrices, n x n
  Eigen::VectorXd b;                // m
};

struct SdpOptions {
  int max_iterations = 100;
  // Converged when the relative duality gap, the relative primal
  // infeasibility ||b - A(X)|| / (1 + ||b||) and the relative dual
  // infeasibility ||C - sum y A - S||_F / (1 + ||C||_F) are all below this.
  double tolerance = 1e-10;
  // Stop early, once the dual iterate is feasible (C - sum y A positive
  // definite) with b^T y >= this (infinity: never).
  double stop_at_dual_objective = std::numeric_limits<double>::infinity();
  // Stop early, once the primal iterate is feasible to 1e-8 (relative) with
  // <C, X> <= this (-infinity: never): the dual optimum is then below it
  // (up to that infeasibility), for a caller that only needs to know
  // whether the dual optimum exceeds a threshold.
  double stop_at_primal_objective = -std::numeric_limits<double>::infinity();
  // A dual start y (m entries) with C - sum y A positive definite, or empty
  // for the infeasible start. A y that is not dual feasible is ignored.
  Eigen::VectorXd dual_start;

  bool IsValid(std::string* error) const;
};

struct SdpResult {
  bool converged = false;        // to `tolerance`
  bool stopped_early = false;    // at stop_at_dual_objective or stop_at_primal_objective
  int iterations = 0;
  Eigen::MatrixXd X;             // primal, n x n
  Eigen::VectorXd y;             // dual, m
  double primal_objective = 0.0;  // <C, X>
  double dual_objective = 0.0;    // b^T y
  double primal_infeasibility = 0.0;  // relative, as in SdpOptions::tolerance
  double dual_infeasibility = 0.0;
};

// Requires options.IsValid(), C square and every A_i and b of matching
// sizes (a programmer error otherwise). Never throws; on a numerical
// breakdown (a Schur complement that is not positive definite) it returns
// the last iterate with converged = false.
SdpResult SolveSdp(const SdpProblem& problem, const SdpOptions& options = {});

}  // namespace axzb

#endif  // AXZB_NUMERICS_SDP_H_
