#include "linalg/linalg.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace tfgen::linalg {

Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A) { return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues(); }

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& S) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  return {es.eigenvalues(), es.eigenvectors()};
}

Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S) { return symmetric_eigen(S).values; }

double largest_singular_value(const Eigen::MatrixXd& A) { return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0); }

}  // namespace tfgen::linalg
