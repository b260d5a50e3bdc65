#include "likelihood/jitter_cholesky.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "util/error.h"

namespace tclvm::likelihood {

bool jitter_cholesky(const Eigen::MatrixXd& K, double& jitter, Eigen::MatrixXd& L,
                     const std::string& what) {
  if (!K.allFinite())
    throw NumericalError(what + " contains NaN or infinite entries (parameters diverged?)");
  const double mean_diag = std::abs(K.diagonal().mean());
  const double first = 1e-10 * std::max(mean_diag, 1e-300);
  const double last = std::min(1e-2 * std::max(mean_diag, 1e-300), kMaxJitter);
  bool grew = false;
  double j = jitter;
  Eigen::MatrixXd A;
  Eigen::LLT<Eigen::MatrixXd> llt;
  for (;;) {
    A = K;
    if (j > 0) A.diagonal().array() += j;
    llt.compute(A);
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > 0) break;
    if (j >= last) {
      std::ostringstream s;
      s << what << " (" << K.rows() << "x" << K.cols() << ") is not positive definite even with jitter "
        << j << " (mean diagonal " << mean_diag << ")";
      throw NumericalError(s.str());
    }
    j = std::min(j < first ? first : j * 10, last);  // never past kMaxJitter
    grew = true;
  }
  L = llt.matrixL();
  jitter = j;
  return grew;
}

}  // namespace tclvm::likelihood
