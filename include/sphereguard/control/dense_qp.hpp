#pragma once
// A dense convex QP for the control step (a dozen variables, tens of inequalities), solved by a
// primal active-set method (Nocedal & Wright, Numerical Optimization, 2nd ed., algorithm 16.3);
// from an infeasible start, a phase-1 QP first finds the point of least violation. OSQP and
// qpOASES are not in Debian 12; at this size a dense solve is fast.
#include <vector>

#include <Eigen/Core>

namespace sphereguard {

/// min 1/2 x^T H x + g^T x subject to A x >= b (row-wise). H symmetric positive definite.
struct DenseQp {
  Eigen::MatrixXd H;  ///< n x n
  Eigen::VectorXd g;  ///< n
  Eigen::MatrixXd A;  ///< m x n, one inequality per row
  Eigen::VectorXd b;  ///< m
};

enum class QpStatus {
  kSolved,         ///< KKT conditions hold to the tolerance
  kInfeasible,     ///< no x meets every row: x is the phase-1 point (least largest violation)
  kMaxIterations,  ///< stopped at the iteration budget (x is feasible, not optimal)
};

const char* to_string(QpStatus status);

/// The solution and its multipliers: H x + g = A^T lambda, lambda >= 0, lambda_i = 0 off the
/// active set.
struct QpResult {
  Eigen::VectorXd x;
  Eigen::VectorXd lambda;   ///< m, one per row of A
  std::vector<int> active;  ///< the rows of the final working set
  QpStatus status = QpStatus::kSolved;
  int iterations = 0;      ///< of both phases
  double violation = 0.0;  ///< largest max(b - A x) at the returned x (<= 0 when feasible)
};

/// Solves the QP from x0 (any point: when it breaks a row by more than `tolerance`, phase 1 first
/// minimises the largest violation t over (x, t), A x + t >= b, t >= 0, from x0). Rows dependent
/// on the working set are not added to it; `max_iterations` bounds each phase.
/// std::invalid_argument on mismatched sizes.
QpResult solve_dense_qp(const DenseQp& qp, const Eigen::VectorXd& x0, int max_iterations = 100,
                        double tolerance = 1e-10);

}  // namespace sphereguard
