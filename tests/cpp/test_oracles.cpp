// The tests' dense oracles (test_oracles.hpp), instantiated once.
#include "test_oracles.hpp"

#include <Eigen/Dense>

namespace cgakin::test {

Eigen::VectorXd lu_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return A.fullPivLu().solve(b); }
Eigen::VectorXd ldlt_solve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) { return A.ldlt().solve(b); }
Eigen::MatrixXd pinv(const Eigen::MatrixXd& A) { return A.completeOrthogonalDecomposition().pseudoInverse(); }
Eigen::VectorXd lstsq(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  return A.completeOrthogonalDecomposition().solve(b);
}
Eigen::VectorXd singular_values(const Eigen::MatrixXd& A) { return A.jacobiSvd().singularValues(); }

}  // namespace cgakin::test
