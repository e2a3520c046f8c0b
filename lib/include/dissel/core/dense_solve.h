// Dense square linear systems A X = B, solved by LU with partial pivoting through LAPACK
// (dgetrf/dgetrs; Debian's OpenBLAS, which picks its kernels for the processor at run time
// and runs them on every core). Used for the panel methods' influence systems, whose size
// (a few thousand unknowns) makes the factorisation the largest single cost of the
// potential-flow hull's precompute (docs/performance.md).
#pragma once

#include <Eigen/Core>
#include <string>

namespace dissel {

// X with A X = B. A is taken by value (it is overwritten by its factors). Throws
// std::runtime_error naming `what` when A is exactly singular (a zero pivot) or not square,
// or when B has another number of rows.
Eigen::MatrixXd solve_dense(Eigen::MatrixXd a, const Eigen::MatrixXd& b, const std::string& what);

}  // namespace dissel
