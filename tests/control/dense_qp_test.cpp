// The dense active-set QP against brute force: for small random QPs, the optimum is the best
// feasible point among the equality-constrained minimisers of every subset of rows (a convex QP's
// optimum has some active set); the solver's answer must match it and satisfy the KKT conditions.
// Negative controls: the KKT check refuses the unconstrained minimiser of a constrained problem,
// and an infeasible system is reported as such.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "sphereguard/control/dense_qp.hpp"

namespace sphereguard {
namespace {

double objective(const DenseQp& qp, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
}

// The KKT residual of (x, lambda): max of stationarity, negative multipliers, violation and
// complementarity.
double kkt_residual(const DenseQp& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda) {
  const Eigen::VectorXd slack = qp.A * x - qp.b;
  double r = (qp.H * x + qp.g - qp.A.transpose() * lambda).lpNorm<Eigen::Infinity>();
  for (Eigen::Index i = 0; i < slack.size(); ++i) {
    r = std::max({r, -lambda[i], -slack[i], std::abs(lambda[i] * slack[i])});
  }
  return r;
}

// Brute force: the smallest objective over the feasible minimisers of every row subset (at most
// n rows) held as equalities.
Eigen::VectorXd brute_force(const DenseQp& qp) {
  const int n = static_cast<int>(qp.H.rows()), m = static_cast<int>(qp.A.rows());
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  for (int mask = 0; mask < (1 << m); ++mask) {
    std::vector<int> rows;
    for (int i = 0; i < m; ++i) {
      if (mask & (1 << i)) rows.push_back(i);
    }
    if (static_cast<int>(rows.size()) > n) continue;
    const int k = static_cast<int>(rows.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    Eigen::VectorXd rhs(n + k);
    K.topLeftCorner(n, n) = qp.H;
    rhs.head(n) = -qp.g;
    for (int j = 0; j < k; ++j) {
      K.block(0, n + j, n, 1) = qp.A.row(rows[j]).transpose();
      K.block(n + j, 0, 1, n) = qp.A.row(rows[j]);
      rhs[n + j] = qp.b[rows[j]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
    if (!lu.isInvertible()) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    if ((qp.A * x - qp.b).minCoeff() < -1e-9) continue;
    if (objective(qp, x) < best) best = objective(qp, x), best_x = x;
  }
  return best_x;
}

DenseQp random_qp(std::mt19937& rng, int n, int m, const Eigen::VectorXd& x_feasible) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DenseQp qp;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = gauss(rng);
  qp.H = M * M.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  qp.g = Eigen::VectorXd(n);
  for (int i = 0; i < n; ++i) qp.g[i] = 3.0 * gauss(rng);
  qp.A = Eigen::MatrixXd(m, n);
  for (int i = 0; i < m * n; ++i) qp.A.data()[i] = gauss(rng);
  // Rows through the feasible point (active there) or with slack.
  qp.b = qp.A * x_feasible;
  for (int i = 0; i < m; ++i) qp.b[i] -= u(rng) < 0.3 ? 0.0 : u(rng);
  return qp;
}

TEST(DenseQp, MatchesBruteForceOnRandomProblems) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> dim(1, 5), rows(1, 10);
  std::normal_distribution<double> gauss(0.0, 1.0);
  int constrained = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = dim(rng), m = rows(rng);
    Eigen::VectorXd feasible(n), start(n);
    for (int i = 0; i < n; ++i) feasible[i] = gauss(rng), start[i] = 2.0 * gauss(rng);
    const DenseQp qp = random_qp(rng, n, m, feasible);
    // Half from the feasible point, half from a random (often infeasible) one: phase 1 then.
    const QpResult r = solve_dense_qp(qp, trial % 2 ? feasible : start);
    ASSERT_EQ(r.status, QpStatus::kSolved) << "trial " << trial;
    const Eigen::VectorXd x = brute_force(qp);
    ASSERT_EQ(x.size(), n);
    EXPECT_LT((r.x - x).norm(), 1e-6 * (1.0 + x.norm())) << "trial " << trial;
    EXPECT_LT(kkt_residual(qp, r.x, r.lambda), 1e-7) << "trial " << trial;
    EXPECT_LE(r.violation, 1e-9);
    constrained += r.lambda.maxCoeff() > 1e-6;
  }
  EXPECT_GT(constrained, 150);  // most problems have active constraints at the optimum
}

TEST(DenseQp, KktCheckRefusesTheUnconstrainedMinimiser) {
  // Negative control of the checker: min |x - (2, 2)|^2 s.t. x1 + x2 <= 1.
  DenseQp qp{2.0 * Eigen::Matrix2d::Identity(), Eigen::Vector2d(-4, -4), Eigen::RowVector2d(-1, -1),
             Eigen::VectorXd::Constant(1, -1.0)};
  EXPECT_GT(kkt_residual(qp, Eigen::Vector2d(2, 2), Eigen::VectorXd::Zero(1)), 1.0);
  const QpResult r = solve_dense_qp(qp, Eigen::Vector2d(0, 0));
  EXPECT_EQ(r.status, QpStatus::kSolved);
  EXPECT_LT((r.x - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(r.lambda[0], 3.0, 1e-12);  // 2 (x - 2) = -lambda
}

TEST(DenseQp, ReportsAnInfeasibleSystemWithItsLeastViolation) {
  // x >= 1 and x <= -1: no solution; the least largest violation is 1, at x = 0.
  DenseQp qp{Eigen::MatrixXd::Identity(1, 1), Eigen::VectorXd::Zero(1),
             (Eigen::MatrixXd(2, 1) << 1, -1).finished(), Eigen::Vector2d(1, 1)};
  const QpResult r = solve_dense_qp(qp, Eigen::VectorXd::Constant(1, 5.0));
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_NEAR(r.violation, 1.0, 1e-6);
  EXPECT_NEAR(r.x[0], 0.0, 1e-6);
  EXPECT_THROW(solve_dense_qp(qp, Eigen::VectorXd::Zero(2)), std::invalid_argument);
}

}  // namespace
}  // namespace sphereguard
