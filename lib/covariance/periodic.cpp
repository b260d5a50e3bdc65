#include "covariance/periodic.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

Periodic::Periodic(Embedding embedding, double inverse_width, double variance)
    : embedding_(embedding),
      rbf_(embedding == Embedding::Circle ? 2 : 1,
           require_positive("periodic", "inverse_width", inverse_width),
           require_positive("periodic", "variance", variance)) {}

std::string Periodic::name() const {
  return embedding_ == Embedding::Circle ? "periodic" : embedding_ == Embedding::Cos ? "periodic_cos" : "periodic_sin";
}

void Periodic::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, 2);
  positive_from_log(name(), "inverse_width", p[0]);
  positive_from_log(name(), "variance", p[1]);
  rbf_.set_params(p);
}

void Periodic::save(RecordWriter& w, const std::string& prefix) const {
  w.put(prefix + "kind", std::string("periodic"));
  w.put(prefix + "params", Eigen::MatrixXd(params()));
  w.put(prefix + "embedding", std::int64_t(embedding_));
}

std::vector<std::string> Periodic::param_names() const {
  return {name() + ".inverse_width", name() + ".variance"};
}

// The embedding runs on the host: phi is n x 1 and the round trip is O(n), small beside
// the O(n m) blocks computed on the backend.
DeviceMatrix Periodic::embed(Backend& b, const DeviceMatrix& phi) const {
  const Eigen::ArrayXd p = b.download(phi).col(0).array();
  Eigen::MatrixXd U(p.size(), embedding_ == Embedding::Circle ? 2 : 1);
  if (embedding_ == Embedding::Circle) {
    U.col(0) = p.cos().matrix();
    U.col(1) = p.sin().matrix();
  } else {
    if (embedding_ == Embedding::Cos) U.col(0) = p.cos().matrix();
    else U.col(0) = p.sin().matrix();
  }
  return b.upload(U);
}

void Periodic::embed_gradient(Backend& b, const DeviceMatrix& phi, const DeviceMatrix& dU,
                              DeviceMatrix& dphi) const {
  const Eigen::ArrayXd p = b.download(phi).col(0).array();
  const Eigen::MatrixXd g = b.download(dU);
  Eigen::MatrixXd d(p.size(), 1);
  if (embedding_ == Embedding::Circle) d.col(0) = (-p.sin() * g.col(0).array() + p.cos() * g.col(1).array()).matrix();
  else if (embedding_ == Embedding::Cos) d.col(0) = (-p.sin() * g.col(0).array()).matrix();
  else d.col(0) = (p.cos() * g.col(0).array()).matrix();
  b.axpy(1, b.upload(d), dphi);
}

// dL/du for an input whose phi gradient is wanted (zeros), or none.
static DeviceMatrix zero_like(Backend& b, const DeviceMatrix& U, const DeviceMatrix* wanted) {
  DeviceMatrix d;
  if (!wanted) return d;
  d = b.allocate(U.rows(), U.cols());
  b.fill(0, d);
  return d;
}

void Periodic::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  part_cross(rbf_, b, embed(b, X), embed(b, Z), K);
}

void Periodic::do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  part_diag(rbf_, b, embed(b, X), d);
}

void Periodic::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  const DeviceMatrix U = embed(b, X), V = embed(b, Z);
  DeviceMatrix dU = zero_like(b, U, c.dX), dV = zero_like(b, V, c.dZ);
  part_cross_gradient(rbf_, b, U, V, {c.G, c.dX ? &dU : nullptr, c.dZ ? &dV : nullptr, c.dparams});
  if (c.dX) embed_gradient(b, X, dU, *c.dX);
  if (c.dZ) embed_gradient(b, Z, dV, *c.dZ);
}

void Periodic::do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  const DeviceMatrix U = embed(b, X);
  DeviceMatrix dU = zero_like(b, U, c.dX);
  part_square_gradient(rbf_, b, U, {c.G, c.dX ? &dU : nullptr, nullptr, c.dparams});
  if (c.dX) embed_gradient(b, X, dU, *c.dX);
}

void Periodic::do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  // k(phi, phi) = variance: nothing depends on phi.
  part_diag_gradient(rbf_, b, embed(b, X), {c.G, nullptr, nullptr, c.dparams});
}

}  // namespace tclvm::covariance
