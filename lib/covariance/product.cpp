#include "covariance/product.h"

#include <functional>

#include "covariance/checks.h"

namespace tclvm::covariance {
namespace {
// Each part's block, computed by `block(i, out)`.
std::vector<DeviceMatrix> part_blocks(Backend& b, std::size_t parts, Index rows, Index cols,
                                      const std::function<void(std::size_t, DeviceMatrix&)>& block) {
  std::vector<DeviceMatrix> Ks;
  for (std::size_t i = 0; i < parts; ++i) {
    Ks.push_back(b.allocate(rows, cols));
    block(i, Ks.back());
  }
  return Ks;
}
// out = G .* prod_{j != i} Ks[j]
void weighted_others(Backend& b, const DeviceMatrix& G, const std::vector<DeviceMatrix>& Ks,
                     std::size_t i, DeviceMatrix& out) {
  b.copy(G, out);
  for (std::size_t j = 0; j < Ks.size(); ++j)
    if (j != i) b.hadamard(Ks[j], out);
}
}  // namespace

Product::Product(std::vector<std::unique_ptr<Covariance>> parts)
    : Composite("product", std::move(parts)) {}

std::unique_ptr<Covariance> make_product(std::initializer_list<const Covariance*> parts) {
  std::vector<std::unique_ptr<Covariance>> v;
  for (const Covariance* p : parts) v.push_back(p ? p->clone() : nullptr);
  return std::make_unique<Product>(std::move(v));
}

void Product::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                    DeviceMatrix& K) const {
  check_block(name() + ".cross", "K", K, X.rows(), Z.rows());
  parts_[0]->cross(b, X, Z, K);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->cross(b, X, Z, T);
    b.hadamard(T, K);
  }
}

void Product::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  check_block(name() + ".square", "K", K, X.rows(), X.rows());
  parts_[0]->square(b, X, K);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->square(b, X, T);
    b.hadamard(T, K);
  }
}

void Product::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  check_block(name() + ".diag", "d", d, X.rows(), 1);
  parts_[0]->diag(b, X, d);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(d.rows(), 1);
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    parts_[i]->diag(b, X, T);
    b.hadamard(T, d);
  }
}

void Product::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                             const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                             Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".cross_gradient";
  check_block(who, "G", G, X.rows(), Z.rows());
  check_dparams(who, dparams, num_params());
  auto Ks = part_blocks(b, parts_.size(), X.rows(), Z.rows(),
                        [&](std::size_t i, DeviceMatrix& K) { parts_[i]->cross(b, X, Z, K); });
  DeviceMatrix Gi = b.allocate(X.rows(), Z.rows());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    weighted_others(b, G, Ks, i, Gi);
    parts_[i]->cross_gradient(b, X, Z, Gi, dX, dZ,
                              dparams.segment(offset(i), parts_[i]->num_params()));
  }
}

void Product::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                              DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".square_gradient";
  check_block(who, "G", G, X.rows(), X.rows());
  check_dparams(who, dparams, num_params());
  auto Ks = part_blocks(b, parts_.size(), X.rows(), X.rows(),
                        [&](std::size_t i, DeviceMatrix& K) { parts_[i]->square(b, X, K); });
  DeviceMatrix Gi = b.allocate(X.rows(), X.rows());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    weighted_others(b, G, Ks, i, Gi);
    parts_[i]->square_gradient(b, X, Gi, dX, dparams.segment(offset(i), parts_[i]->num_params()));
  }
}

void Product::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                            DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".diag_gradient";
  check_block(who, "g", g, X.rows(), 1);
  check_dparams(who, dparams, num_params());
  auto ds = part_blocks(b, parts_.size(), X.rows(), 1,
                        [&](std::size_t i, DeviceMatrix& d) { parts_[i]->diag(b, X, d); });
  DeviceMatrix gi = b.allocate(X.rows(), 1);
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    weighted_others(b, g, ds, i, gi);
    parts_[i]->diag_gradient(b, X, gi, dX, dparams.segment(offset(i), parts_[i]->num_params()));
  }
}

}  // namespace tclvm::covariance
