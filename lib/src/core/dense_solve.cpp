#include "dissel/core/dense_solve.h"

#include <climits>
#include <cstddef>
#include <stdexcept>
#include <vector>

// LAPACK's Fortran interface (the trailing argument is the hidden length of the character
// argument, as gfortran passes it).
extern "C" {
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info, std::size_t trans_length);
}

namespace dissel {

Eigen::MatrixXd solve_dense(Eigen::MatrixXd a, const Eigen::MatrixXd& b, const std::string& what) {
  if (a.rows() != a.cols() || b.rows() != a.rows())
    throw std::runtime_error(what + ": a square system with as many right-hand-side rows as unknowns, found " +
                             std::to_string(a.rows()) + " x " + std::to_string(a.cols()) + " with " +
                             std::to_string(b.rows()) + " rows");
  if (a.rows() > INT_MAX / 2 || b.cols() > INT_MAX)
    throw std::runtime_error(what + ": a system too large for LAPACK's 32-bit indices");
  const int n = int(a.rows()), nrhs = int(b.cols());
  Eigen::MatrixXd x = b;
  if (n == 0 || nrhs == 0) return x;
  std::vector<int> pivots(std::size_t(n), 0);
  int info = 0;
  dgetrf_(&n, &n, a.data(), &n, pivots.data(), &info);
  if (info > 0)
    throw std::runtime_error(what + ": the influence matrix is singular (zero pivot in column " +
                             std::to_string(info) + " of " + std::to_string(n) + ")");
  if (info < 0) throw std::runtime_error(what + ": LAPACK dgetrf refused argument " + std::to_string(-info));
  const char trans = 'N';
  dgetrs_(&trans, &n, &nrhs, a.data(), &n, pivots.data(), x.data(), &n, &info, 1);
  if (info < 0) throw std::runtime_error(what + ": LAPACK dgetrs refused argument " + std::to_string(-info));
  return x;
}

}  // namespace dissel
