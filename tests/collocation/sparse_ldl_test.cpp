// colloco::SparseLdl against dense linear algebra, and as Ipopt's linear solver.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "../support/alloc_counter.hpp"
#include "colloco/collocation/transcription.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/nlp/sparse_ldl.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "test_problems.hpp"

namespace colloco {
namespace {

struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  void add(int r, int c, double v) {
    rows.push_back(r);
    cols.push_back(c);
    values.push_back(v);
  }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (size_t t = 0; t < rows.size(); ++t) {
      A(rows[t], cols[t]) += values[t];
      if (rows[t] != cols[t]) A(cols[t], rows[t]) += values[t];
    }
    return A;
  }
};

// A random KKT matrix [H + delta I, J'; J, -dc I] in lower-triangle triplets, with a sparse
// random Hessian H (possibly indefinite) and a sparse full-rank Jacobian J (m <= nx). Some
// diagonal entries are split into two triplets, and the constraint diagonal is present with value
// dc (zero by default), as in Ipopt's augmented system.
Triplets randomKkt(std::mt19937& rng, int nx, int m, double delta, bool indefinite, double dc = 0.0,
                   bool coupled = true) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, nx - 1);
  Triplets k;
  k.n = nx + m;
  for (int i = 0; i < nx; ++i) {
    const double h = indefinite ? u(rng) : 1.0 + std::abs(u(rng));
    k.add(i, i, 0.5 * (h + delta));
    k.add(i, i, 0.5 * (h + delta));  // duplicate: summed
    if (coupled && i > 0 && u(rng) > 0.3) k.add(i, i - 1, 0.3 * u(rng));
  }
  for (int c = 0; c < m; ++c) {
    const int row = nx + c;
    k.add(row, c, 1.0 + std::abs(u(rng)));  // J has a full-rank diagonal part
    for (int e = 0; e < 3; ++e) k.add(row, pick(rng), u(rng));
    k.add(row, row, -dc);
  }
  return k;
}

int denseNegativeEigenvalues(const Eigen::MatrixXd& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  return static_cast<int>((es.eigenvalues().array() < 0.0).count());
}

// Factorizes k and checks the inertia (Sylvester: the signs of D are the inertia of A) and the
// backward error of a solve, relative to |A| |x| + |b|. A static (unpivoted) order bounds that
// error by the growth |L| |D| |L'| / |A|, which for KKT matrices grows with |J|^2 / lambda_min(H)
// and the conditioning of J rather than staying at machine precision; over the 40 trials of the
// first test below it reached 3.1e-12. Bound 1e-11 (Ipopt refines its solutions iteratively).
void expectSolvesWithItsInertia(const Triplets& k, int trial) {
  SparseLdl ldl;
  ldl.analyze(k.n, static_cast<int>(k.rows.size()), k.rows.data(), k.cols.data());
  const Eigen::MatrixXd A = k.dense();
  ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok) << "trial " << trial;
  EXPECT_EQ(ldl.negativeEigenvalues(), denseNegativeEigenvalues(A)) << "trial " << trial;
  Eigen::VectorXd b = Eigen::VectorXd::Random(k.n), x = b;
  ldl.solve(x.data());
  const double scale = (A.cwiseAbs() * x.cwiseAbs() + b.cwiseAbs()).maxCoeff();
  EXPECT_LT((A * x - b).cwiseAbs().maxCoeff() / scale, 1e-11) << "trial " << trial;
}

TEST(SparseLdl, SolvesRandomKktSystemsAndCountsTheirInertia) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    const int nx = 5 + trial, m = 2 + trial / 2;
    const bool indefinite = trial % 2 == 1;
    expectSolvesWithItsInertia(randomKkt(rng, nx, m, indefinite ? 0.2 : 0.0, indefinite), trial);
  }
}

// A diagonal (1,1) block, as a limited-memory Hessian's, makes every variable a one- or
// two-column supernode whose updates take the narrow path of the factorization; the solution and
// the inertia must be those of the dense matrix as for the coupled Hessians above.
TEST(SparseLdl, SolvesKktSystemsWithADiagonalHessian) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 20 + 3 * trial, m = 5 + trial;
    const bool indefinite = trial % 2 == 1;
    expectSolvesWithItsInertia(
        randomKkt(rng, nx, m, indefinite ? 0.2 : 0.0, indefinite, 0.0, false), trial);
  }
}

TEST(SparseLdl, RefactorizesNewValuesWithTheSameOrder) {
  std::mt19937 rng(3);
  Triplets k = randomKkt(rng, 30, 12, 0.0, false);
  SparseLdl ldl;
  ldl.analyze(k.n, static_cast<int>(k.rows.size()), k.rows.data(), k.cols.data());
  ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok);
  const long fill = ldl.factorNonZeros();
  EXPECT_GT(fill, 0);
  for (int round = 0; round < 5; ++round) {
    for (double& v : k.values) v *= 1.0 + 0.1 * round;
    // a non-zero constraint diagonal (Ipopt's -delta_c) keeps the order valid
    for (size_t t = 0; t < k.rows.size(); ++t)
      if (k.rows[t] == k.cols[t] && k.rows[t] >= 30) k.values[t] = -1e-8;
    ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok);
    EXPECT_EQ(ldl.factorNonZeros(), fill);
    const Eigen::MatrixXd A = k.dense();
    EXPECT_EQ(ldl.negativeEigenvalues(), 12);
    Eigen::VectorXd b = Eigen::VectorXd::Random(k.n), x = b;
    ldl.solve(x.data());
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-10);
  }
}

TEST(SparseLdl, ReportsASingularMatrix) {
  // [1 1 0; 1 1 0; 0 0 0] has a zero pivot after the first elimination, and an empty row
  const int rows[] = {0, 1, 1, 2}, cols[] = {0, 0, 1, 2};
  const double values[] = {1.0, 1.0, 1.0, 0.0};
  SparseLdl ldl;
  ldl.analyze(3, 4, rows, cols);
  EXPECT_EQ(ldl.factorize(values), SparseLdl::Status::Singular);
  EXPECT_FALSE(ldl.factorized());
  // a regularised copy factorizes: two positive, one negative eigenvalue
  const double regular[] = {1.0, 1.0, 1.0 - 1e-3, -1e-3};
  EXPECT_EQ(ldl.factorize(regular), SparseLdl::Status::Ok);
  EXPECT_EQ(ldl.negativeEigenvalues(), 2);
}

TEST(SparseLdl, RejectsAnIndexOutsideTheMatrix) {
  const int rows[] = {0, 3}, cols[] = {0, 1};
  SparseLdl ldl;
  EXPECT_THROW(ldl.analyze(3, 2, rows, cols), std::invalid_argument);
}

TEST(SparseLdl, FactorizeAndSolveDoNotAllocateAfterTheFirstFactorization) {
  std::mt19937 rng(11);
  Triplets k = randomKkt(rng, 40, 15, 0.0, false);
  SparseLdl ldl;
  ldl.analyze(k.n, static_cast<int>(k.rows.size()), k.rows.data(), k.cols.data());
  ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok);
  std::vector<double> rhs(k.n, 1.0);
  test::AllocationGuard guard;
  for (int round = 0; round < 3; ++round) {
    ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok);
    ldl.solve(rhs.data());
  }
  EXPECT_EQ(guard.count(), 0u);
}

// The kick's KKT matrix at its initial guess, [I 1e3 + H(λ = 0), J'; J, 0]: positive definite
// (1,1) block and J of full rank (smallest singular value 0.019), so it is non-singular with n
// positive and m negative eigenvalues. Matching each constraint row to a single eliminated
// variable made a leading block singular here: the hip flexors and glutei act on the hip only,
// so two velocity-defect rows are proportional over the controls eliminated first.
TEST(SparseLdl, FactorizesTheKickKktMatrixWithItsInertia) {
  const scenario::Scenario sc = scenario::loadScenario(COLLOCO_SOURCE_DIR "/scenarios/kick.yaml");
  for (int grid : {10, 60}) {
    scenario::BuiltProblem built = scenario::buildProblem(sc, grid);
    Transcription nlp(built.problem, built.collocation.scheme, built.collocation.grids,
                      HessianOption::JacobianDifferences);
    const int n = nlp.numVariables(), m = nlp.numConstraints();
    std::vector<double> x(n), lambda(m, 0.0);
    nlp.initialPoint(x.data());
    const int nj = nlp.jacobianNonZeros(), nh = nlp.hessianNonZeros();
    std::vector<int> jr(nj), jc(nj), hr(nh), hc(nh);
    std::vector<double> jv(nj), hv(nh);
    nlp.jacobianStructure(jr.data(), jc.data());
    nlp.hessianStructure(hr.data(), hc.data());
    ASSERT_TRUE(nlp.jacobianValues(x.data(), true, jv.data()));
    ASSERT_TRUE(nlp.hessianValues(x.data(), false, 1.0, lambda.data(), true, hv.data()));
    Triplets k;
    k.n = n + m;
    for (int t = 0; t < nh; ++t) k.add(hr[t], hc[t], hv[t]);
    for (int i = 0; i < n; ++i) k.add(i, i, 1e3);
    for (int t = 0; t < nj; ++t) k.add(n + jr[t], jc[t], jv[t]);
    for (int i = 0; i < m; ++i) k.add(n + i, n + i, 0.0);  // Ipopt's -delta_c slot
    SparseLdl ldl;
    ldl.analyze(k.n, static_cast<int>(k.rows.size()), k.rows.data(), k.cols.data());
    ASSERT_EQ(ldl.factorize(k.values.data()), SparseLdl::Status::Ok) << grid << " grid points";
    EXPECT_EQ(ldl.negativeEigenvalues(), m);
    const Eigen::MatrixXd A = k.dense();
    Eigen::VectorXd b = Eigen::VectorXd::Random(k.n), sol = b;
    ldl.solve(sol.data());
    // backward error as in SolvesRandomKktSystemsAndCountsTheirInertia (measured 4e-16 here)
    const double scale = (A.cwiseAbs() * sol.cwiseAbs() + b.cwiseAbs()).maxCoeff();
    EXPECT_LT((A * sol - b).cwiseAbs().maxCoeff() / scale, 1e-11) << grid << " grid points";
  }
}

// The same problems solved through Ipopt with MUMPS and with colloco's factorization (the
// default) reach the same optimum; with the exact Hessian too (indefinite KKT matrices).
TEST(SparseLdl, IpoptWithTheNativeSolverMatchesMumps) {
  for (HessianOption hessian : {HessianOption::LimitedMemory, HessianOption::JacobianDifferences}) {
    auto solveWith = [&](const char* linearSolver) {
      auto problem = test::brachistochrone(2.0, 1.0, 31);
      CollocationOptions opts;
      opts.hessian = hessian;
      opts.solver.set("tol", 1e-10);
      if (linearSolver) opts.solver.set("linear_solver", linearSolver);
      return solveCollocation(problem, opts);
    };
    const auto mumps = solveWith("mumps");
    const auto native = solveWith(nullptr);
    ASSERT_EQ(mumps.report.status, "optimal");
    ASSERT_EQ(native.report.status, "optimal");
    EXPECT_EQ(mumps.report.linearSolver, "mumps");
    EXPECT_EQ(native.report.linearSolver, "colloco");  // no fallback needed here
    EXPECT_TRUE(native.report.linearSolverNote.empty());
    EXPECT_NEAR(native.report.objective, mumps.report.objective,
                1e-7 * std::abs(mumps.report.objective));
  }
}

}  // namespace
}  // namespace colloco
