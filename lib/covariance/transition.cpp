#include "covariance/transition.h"

#include <cmath>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {
using compute::Transpose;

TransitionSimilarity::TransitionSimilarity(std::vector<std::vector<double>> sets,
                                           double inverse_width, double variance) {
  if (sets.empty()) throw Error("transition: needs at least one transition set");
  Index c = 0;
  for (std::size_t s = 0; s < sets.size(); ++s) {
    if (sets[s].empty()) throw Error("transition: transition set " + std::to_string(s) + " is empty");
    for (double t : sets[s])
      if (!std::isfinite(t))
        throw Error("transition: transition set " + std::to_string(s) + " has a non-finite frame index");
    c += static_cast<Index>(sets[s].size());
  }
  centres_.resize(c, 1);
  membership_ = Eigen::MatrixXd::Zero(c, static_cast<Index>(sets.size()));
  Index k = 0;
  for (std::size_t s = 0; s < sets.size(); ++s)
    for (double t : sets[s]) {
      centres_(k, 0) = t;
      membership_(k++, static_cast<Index>(s)) = 1;
    }
  inverse_width_ = require_positive("transition", "inverse_width", inverse_width);
  variance_ = require_positive("transition", "variance", variance);
}

void TransitionSimilarity::save(RecordWriter& w, const std::string& prefix) const {
  Covariance::save(w, prefix);
  const auto s = sets();
  w.put(prefix + "sets", std::int64_t(s.size()));
  for (std::size_t k = 0; k < s.size(); ++k)
    w.put(prefix + "set" + std::to_string(k),
          Eigen::MatrixXd(Eigen::Map<const Eigen::VectorXd>(s[k].data(), static_cast<Index>(s[k].size()))));
}

Eigen::VectorXd TransitionSimilarity::params() const {
  return Eigen::Vector2d(std::log(inverse_width_), std::log(variance_));
}

void TransitionSimilarity::set_params(const Eigen::VectorXd& p) {
  check_param_count("transition", p, 2);
  const double iw = positive_from_log("transition", "inverse_width", p[0]);
  const double v = positive_from_log("transition", "variance", p[1]);
  inverse_width_ = iw;
  variance_ = v;
}

Eigen::VectorXd TransitionSimilarity::gate(const Eigen::MatrixXd& t) const {
  if (t.cols() != 1) throw Error("transition: gate: the frame index is one column, got " + std::to_string(t.cols()));
  Eigen::VectorXd g = Eigen::VectorXd::Ones(t.rows());
  for (Index m = 0; m < centres_.rows(); ++m)
    g.array() *= 1.0 - (-0.5 * inverse_width_ * (t.col(0).array() - centres_(m, 0)).square()).exp();
  return g;
}

DeviceMatrix TransitionSimilarity::features(Backend& b, const DeviceMatrix& t) const {
  const DeviceMatrix C = b.upload(centres_), A = b.upload(membership_);
  DeviceMatrix F = b.allocate(t.rows(), C.rows());
  b.sqexp_cross(t, C, Eigen::VectorXd::Constant(1, inverse_width_), 1.0, F);
  DeviceMatrix Phi = b.allocate(t.rows(), A.cols());
  b.gemm(Transpose::No, Transpose::No, 1, F, A, 0, Phi);
  return Phi;
}

void TransitionSimilarity::features_gradient(Backend& b, const DeviceMatrix& t,
                                             const DeviceMatrix& dPhi, DeviceMatrix* dt,
                                             Eigen::Ref<Eigen::VectorXd> dparams) const {
  const DeviceMatrix C = b.upload(centres_), A = b.upload(membership_);
  DeviceMatrix dF = b.allocate(t.rows(), C.rows());  // dL/dF = dL/dPhi A^T
  b.gemm(Transpose::No, Transpose::Yes, 1, dPhi, A, 0, dF);
  Eigen::VectorXd dw = Eigen::VectorXd::Zero(1);
  b.sqexp_contract(t, C, Eigen::VectorXd::Constant(1, inverse_width_), 1.0, dF, dt, nullptr, &dw,
                   nullptr);
  dparams[0] += inverse_width_ * dw[0];
}

void TransitionSimilarity::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                                 DeviceMatrix& K) const {
  b.gemm(Transpose::No, Transpose::Yes, variance_, features(b, X), features(b, Z), 0, K);
}

void TransitionSimilarity::do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  b.syrk(Transpose::No, variance_, features(b, X), 0, K);
}

void TransitionSimilarity::do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  scaled_row_norms(b, features(b, X), variance_, d);
}

void TransitionSimilarity::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                                             Contraction c) const {
  const DeviceMatrix PX = features(b, X), PZ = features(b, Z);
  DeviceMatrix dPX = b.allocate(PX.rows(), PX.cols()), dPZ = b.allocate(PZ.rows(), PZ.cols());
  b.gemm(Transpose::No, Transpose::No, variance_, c.G, PZ, 0, dPX);   // dL/dPhi_X
  b.gemm(Transpose::Yes, Transpose::No, variance_, c.G, PX, 0, dPZ);  // dL/dPhi_Z
  c.dparams[1] += b.dot(PX, dPX);  // = variance dL/dvariance
  features_gradient(b, X, dPX, c.dX, c.dparams);
  features_gradient(b, Z, dPZ, c.dZ, c.dparams);
}

void TransitionSimilarity::do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  const DeviceMatrix P = features(b, X);
  DeviceMatrix dP = b.allocate(P.rows(), P.cols());
  b.gemm(Transpose::No, Transpose::No, variance_, c.G, P, 0, dP);  // (G + G^T) P variance
  b.gemm(Transpose::Yes, Transpose::No, variance_, c.G, P, 1, dP);
  c.dparams[1] += 0.5 * b.dot(P, dP);
  features_gradient(b, X, dP, c.dX, c.dparams);
}

void TransitionSimilarity::do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  const DeviceMatrix P = features(b, X);
  DeviceMatrix dP = b.allocate(P.rows(), P.cols());  // 2 variance diag(g) Phi
  b.copy(P, dP);
  b.scale_rows(c.G, dP);
  b.scale(2 * variance_, dP);
  c.dparams[1] += 0.5 * b.dot(P, dP);
  features_gradient(b, X, dP, c.dX, c.dparams);
}

}  // namespace tclvm::covariance
