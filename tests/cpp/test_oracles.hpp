// Eigen's dense decompositions as the tests' oracles, compiled once (tests/cpp/test_oracles.cpp) for
// dynamic sizes: each decomposition instantiated for each fixed size in every test source made those
// sources the slowest of the build (docs/build.md, "Build and test times").  Fixed-size arguments convert.
#pragma once

#include <Eigen/Core>

namespace cgakin::test {

/// A x = b by full-pivoting LU.
[[nodiscard]] Eigen::VectorXd lu_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
/// (A^T A + ...) x = b for a symmetric positive (semi-)definite A, by LDL^T.
[[nodiscard]] Eigen::VectorXd ldlt_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
/// The Moore-Penrose pseudo-inverse by the complete orthogonal decomposition.
[[nodiscard]] Eigen::MatrixXd pinv(const Eigen::MatrixXd& A);
/// The minimum-norm least-squares solution of A x = b (complete orthogonal decomposition).
[[nodiscard]] Eigen::VectorXd lstsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);
/// The singular values, largest first (Jacobi SVD).
[[nodiscard]] Eigen::VectorXd singular_values(const Eigen::MatrixXd& A);

}  // namespace cgakin::test
