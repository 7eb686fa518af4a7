#include "sphereguard/control/dense_qp.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <stdexcept>

namespace sphereguard {

namespace {

// The working-set equality QP at x: min 1/2 p^T H p + (H x + g)^T p s.t. A_W p = 0. Returns p and
// the multipliers of the working rows (H p + H x + g = A_W^T mu).
struct StepAndMultipliers {
  Eigen::VectorXd p, mu;
};

StepAndMultipliers working_step(const DenseQp& qp, const Eigen::VectorXd& x,
                                const std::vector<int>& W) {
  const Eigen::Index n = x.size(), w = static_cast<Eigen::Index>(W.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + w, n + w);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + w);
  K.topLeftCorner(n, n) = qp.H;
  for (Eigen::Index k = 0; k < w; ++k) {
    K.block(n + k, 0, 1, n) = qp.A.row(W[k]);
    K.block(0, n + k, n, 1) = -qp.A.row(W[k]).transpose();
  }
  rhs.head(n) = -(qp.H * x + qp.g);
  const Eigen::VectorXd s = K.partialPivLu().solve(rhs);
  return {s.head(n), s.tail(w)};
}

// Whether row i of A is linearly independent of the working rows (so the KKT matrix stays
// regular).
bool independent(const DenseQp& qp, const std::vector<int>& W, int i) {
  if (W.empty()) return qp.A.row(i).norm() > 0.0;
  Eigen::MatrixXd rows(W.size() + 1, qp.A.cols());
  for (std::size_t k = 0; k < W.size(); ++k) rows.row(k) = qp.A.row(W[k]);
  rows.row(W.size()) = qp.A.row(i);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(rows);
  lu.setThreshold(1e-10);
  return lu.rank() == static_cast<Eigen::Index>(W.size() + 1);
}

}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSolved:
      return "solved";
    case QpStatus::kInfeasible:
      return "infeasible";
    case QpStatus::kMaxIterations:
      return "max_iterations";
  }
  return "?";
}

namespace {

// Phase 2 from a feasible x: the primal active-set iteration.
void active_set(const DenseQp& qp, int max_iterations, double tolerance, QpResult& out) {
  const Eigen::Index n = qp.H.rows(), m = qp.A.rows();
  std::vector<int>& W = out.active;
  W.clear();
  const Eigen::VectorXd slack = qp.A * out.x - qp.b;
  for (Eigen::Index i = 0; i < m; ++i) {
    if (slack[i] <= tolerance && static_cast<Eigen::Index>(W.size()) < n &&
        independent(qp, W, static_cast<int>(i))) {
      W.push_back(static_cast<int>(i));
    }
  }
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    ++out.iterations;
    const StepAndMultipliers s = working_step(qp, out.x, W);
    if (s.p.norm() <= tolerance * (1.0 + out.x.norm())) {
      // At the working set's minimum: optimal unless a multiplier is negative.
      Eigen::Index worst = -1;
      double most_negative = -tolerance;
      for (Eigen::Index k = 0; k < s.mu.size(); ++k) {
        if (s.mu[k] < most_negative) most_negative = s.mu[k], worst = k;
      }
      if (worst < 0) {
        out.lambda.setZero();
        for (std::size_t k = 0; k < W.size(); ++k) out.lambda[W[k]] = std::max(s.mu[k], 0.0);
        out.status = QpStatus::kSolved;
        return;
      }
      W.erase(W.begin() + worst);
      continue;
    }
    // The longest step along p that keeps every other row feasible; the blocking row joins W.
    double alpha = 1.0;
    int blocking = -1;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (std::find(W.begin(), W.end(), static_cast<int>(i)) != W.end()) continue;
      const double rate = qp.A.row(i).dot(s.p);
      if (rate >= 0.0) continue;
      const double room = std::max(qp.A.row(i).dot(out.x) - qp.b[i], 0.0);
      if (room / -rate < alpha) alpha = room / -rate, blocking = static_cast<int>(i);
    }
    out.x += alpha * s.p;
    if (blocking >= 0 && independent(qp, W, blocking)) W.push_back(blocking);
  }
  out.status = QpStatus::kMaxIterations;
}

// Phase 1: min t + 1e-9/2 |x - x0|^2 + 1e-9/2 t^2 over (x, t), A x + t >= b, t >= 0, from the
// feasible (x0, largest violation). Returns the x found and its t.
std::pair<Eigen::VectorXd, double> least_violation(const DenseQp& qp, const Eigen::VectorXd& x0,
                                                   double violation, int max_iterations,
                                                   double tolerance, int& iterations) {
  const Eigen::Index n = qp.H.rows(), m = qp.A.rows();
  DenseQp p1;
  p1.H = 1e-9 * Eigen::MatrixXd::Identity(n + 1, n + 1);
  p1.g = Eigen::VectorXd::Zero(n + 1);
  p1.g.head(n) = -1e-9 * x0;
  p1.g[n] = 1.0;
  p1.A = Eigen::MatrixXd::Zero(m + 1, n + 1);
  p1.A.topLeftCorner(m, n) = qp.A;
  p1.A.block(0, n, m, 1).setOnes();
  p1.A(m, n) = 1.0;
  p1.b = Eigen::VectorXd::Zero(m + 1);
  p1.b.head(m) = qp.b;
  QpResult r;
  r.x = Eigen::VectorXd(n + 1);
  r.x << x0, violation;
  r.lambda = Eigen::VectorXd::Zero(m + 1);
  active_set(p1, max_iterations, tolerance, r);
  iterations += r.iterations;
  return {r.x.head(n), r.x[n]};
}

double largest_violation(const DenseQp& qp, const Eigen::VectorXd& x) {
  return qp.A.rows() == 0 ? 0.0 : (qp.b - qp.A * x).maxCoeff();
}

}  // namespace

QpResult solve_dense_qp(const DenseQp& qp, const Eigen::VectorXd& x0, int max_iterations,
                        double tolerance) {
  const Eigen::Index n = qp.H.rows(), m = qp.A.rows();
  if (qp.H.cols() != n || qp.g.size() != n || x0.size() != n || qp.A.cols() != n ||
      qp.b.size() != m) {
    throw std::invalid_argument("solve_dense_qp: H, g, A, b and x0 do not fit together");
  }
  QpResult out;
  out.x = x0;
  out.lambda = Eigen::VectorXd::Zero(m);
  const double violation = largest_violation(qp, x0);
  if (violation > tolerance) {
    auto [x, t] = least_violation(qp, x0, violation, max_iterations, tolerance, out.iterations);
    out.x = std::move(x);
    out.violation = largest_violation(qp, out.x);
    if (out.violation > std::max(tolerance, 1e-9 * (1.0 + std::abs(t)))) {
      out.status = QpStatus::kInfeasible;
      return out;
    }
  }
  active_set(qp, max_iterations, tolerance, out);
  out.violation = largest_violation(qp, out.x);
  return out;
}

}  // namespace sphereguard
