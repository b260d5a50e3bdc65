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
DeviceMatrix Periodic::embed(Backend& b, const DeviceMatrix& phi, const char* who) const {
  check_input(b, name() + "." + who, "phi", phi, 1);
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

void Periodic::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  rbf_.cross(b, embed(b, X, "cross"), embed(b, Z, "cross"), K);
}

void Periodic::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  rbf_.square(b, embed(b, X, "square"), K);
}

void Periodic::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  rbf_.diag(b, embed(b, X, "diag"), d);
}

void Periodic::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                              const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                              Eigen::Ref<Eigen::VectorXd> dparams) const {
  const std::string who = name() + ".cross_gradient";
  if (dX) check_block(who, "dX", *dX, X.rows(), 1);
  if (dZ) check_block(who, "dZ", *dZ, Z.rows(), 1);
  const DeviceMatrix U = embed(b, X, "cross_gradient"), V = embed(b, Z, "cross_gradient");
  DeviceMatrix dU, dV;
  if (dX) {
    dU = b.allocate(U.rows(), U.cols());
    b.fill(0, dU);
  }
  if (dZ) {
    dV = b.allocate(V.rows(), V.cols());
    b.fill(0, dV);
  }
  rbf_.cross_gradient(b, U, V, G, dX ? &dU : nullptr, dZ ? &dV : nullptr, dparams);
  if (dX) embed_gradient(b, X, dU, *dX);
  if (dZ) embed_gradient(b, Z, dV, *dZ);
}

void Periodic::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                               DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  if (dX) check_block(name() + ".square_gradient", "dX", *dX, X.rows(), 1);
  const DeviceMatrix U = embed(b, X, "square_gradient");
  DeviceMatrix dU;
  if (dX) {
    dU = b.allocate(U.rows(), U.cols());
    b.fill(0, dU);
  }
  rbf_.square_gradient(b, U, G, dX ? &dU : nullptr, dparams);
  if (dX) embed_gradient(b, X, dU, *dX);
}

void Periodic::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                             DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  if (dX) check_block(name() + ".diag_gradient", "dX", *dX, X.rows(), 1);
  // k(phi, phi) = variance: nothing depends on phi.
  rbf_.diag_gradient(b, embed(b, X, "diag_gradient"), g, nullptr, dparams);
}

}  // namespace tclvm::covariance
