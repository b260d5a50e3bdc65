#include "covariance/sum.h"

#include "covariance/checks.h"

namespace tclvm::covariance {

Sum::Sum(std::vector<std::unique_ptr<Covariance>> parts) : Composite("sum", std::move(parts)) {}

std::unique_ptr<Covariance> make_sum(std::initializer_list<const Covariance*> parts) {
  std::vector<std::unique_ptr<Covariance>> v;
  for (const Covariance* p : parts) v.push_back(p ? p->clone() : nullptr);
  return std::make_unique<Sum>(std::move(v));
}

void Sum::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  check_block(name() + ".cross", "K", K, X.rows(), Z.rows());
  parts_[0]->cross(b, X, Z, K);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->cross(b, X, Z, T);
    b.axpy(1, T, K);
  }
}

void Sum::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  check_block(name() + ".square", "K", K, X.rows(), X.rows());
  parts_[0]->square(b, X, K);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->square(b, X, T);
    b.axpy(1, T, K);
  }
}

void Sum::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  check_block(name() + ".diag", "d", d, X.rows(), 1);
  parts_[0]->diag(b, X, d);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(d.rows(), 1);
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->diag(b, X, T);
    b.axpy(1, T, d);
  }
}

void Sum::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                         const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                         Eigen::Ref<Eigen::VectorXd> dparams) const {
  check_dparams(name() + ".cross_gradient", dparams, num_params());
  for (std::size_t i = 0; i < parts_.size(); ++i)
    parts_[i]->cross_gradient(b, X, Z, G, dX, dZ,
                              dparams.segment(offset(i), parts_[i]->num_params()));
}

void Sum::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                          DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  check_dparams(name() + ".square_gradient", dparams, num_params());
  for (std::size_t i = 0; i < parts_.size(); ++i)
    parts_[i]->square_gradient(b, X, G, dX, dparams.segment(offset(i), parts_[i]->num_params()));
}

void Sum::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                        DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  check_dparams(name() + ".diag_gradient", dparams, num_params());
  for (std::size_t i = 0; i < parts_.size(); ++i)
    parts_[i]->diag_gradient(b, X, g, dX, dparams.segment(offset(i), parts_[i]->num_params()));
}

}  // namespace tclvm::covariance
