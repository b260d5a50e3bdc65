#include "likelihood/likelihood.h"

#include "util/error.h"

namespace tclvm::likelihood {

Likelihood::Likelihood(Backend& backend, Eigen::MatrixXd Y) : backend_(backend), Y_(std::move(Y)) {
  if (Y_.rows() == 0 || Y_.cols() == 0)
    throw Error("likelihood: data Y is empty (" + std::to_string(Y_.rows()) + "x" +
                std::to_string(Y_.cols()) + ")");
  if (!Y_.allFinite()) throw Error("likelihood: data Y contains NaN or infinite values");
  Yd_ = backend_.upload(Y_);
  yy_ = Y_.rowwise().squaredNorm();
}

}  // namespace tclvm::likelihood
