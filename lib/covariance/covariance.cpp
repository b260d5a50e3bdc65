#include "covariance/covariance.h"

namespace tclvm::covariance {

void Covariance::save(RecordWriter& w, const std::string& prefix) const {
  w.put(prefix + "kind", name());
  w.put(prefix + "params", Eigen::MatrixXd(params()));
}

}  // namespace tclvm::covariance
