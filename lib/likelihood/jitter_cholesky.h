#pragma once
// Cholesky of a small symmetric matrix on the host with growing jitter: when K + jitter I
// is not numerically positive definite, the jitter grows (from 1e-10 of the mean diagonal,
// x10 each time, up to 1e-2 of it, and never past kMaxJitter). Fails with a NumericalError
// naming the matrix.
#include <Eigen/Dense>
#include <string>

namespace tclvm::likelihood {

// The most jitter any covariance gets, also the most a model file may record (a loaded
// model's jitter is refused past it): hyperparameters that diverged (a dynamics variance of
// 1e16 took 3e14) fail here, instead of writing a model file that cannot be read back.
inline constexpr double kMaxJitter = 1e6;

// Factorises K + jitter I into L (lower). jitter is in/out: the value tried first, and the
// value that worked. Returns true when the jitter had to grow.
bool jitter_cholesky(const Eigen::MatrixXd& K, double& jitter, Eigen::MatrixXd& L,
                     const std::string& what);

}  // namespace tclvm::likelihood
