// Eigen's dense decompositions of a real matrix behind plain functions,
// instantiated once (linalg.cpp) instead of in every file that needs one.
// Each returns exactly what the Eigen call it wraps returns.
#pragma once

#include <Eigen/Core>

namespace tfgen::linalg {

// The eigenvalues of a general real square matrix (Eigen::EigenSolver, no
// eigenvectors), in the solver's order.
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& A);

// The eigenvalues (ascending) and orthonormal eigenvectors of a symmetric
// matrix (Eigen::SelfAdjointEigenSolver; only the lower triangle is read).
struct SymmetricEigen {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};
SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& S);
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& S);

// The largest singular value, ||A||_2 (Eigen::JacobiSVD, no vectors).
double largest_singular_value(const Eigen::MatrixXd& A);

}  // namespace tfgen::linalg
