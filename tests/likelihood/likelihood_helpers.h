#pragma once
// Packs (X, Z, covariance parameters, log beta) into one vector so the finite-difference
// checker can walk every parameter group of a likelihood.
#include <memory>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/rbf.h"
#include "covariance/composite.h"
#include "covariance/white.h"
#include "likelihood/likelihood.h"
#include "util/gradient_check.h"

namespace tclvm::test {

inline std::unique_ptr<covariance::Covariance> rbf_bias_white(int q, double iw = 1.0, double var = 1.0,
                                                              double bias = 0.1, double white = 1e-2) {
  covariance::Rbf r(q, iw, var);
  covariance::Bias bi(q, bias);
  covariance::White w(q, white);
  return covariance::make_sum({&r, &bi, &w});
}

struct LikelihoodProblem {
  compute::Backend* backend;
  likelihood::Likelihood* lik;
  covariance::Covariance* k;
  Eigen::Index N, M, q;
  bool with_Z;

  Eigen::VectorXd pack(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z, double log_beta) const {
    Eigen::VectorXd t(N * q + (with_Z ? M * q : 0) + k->num_params() + 1);
    Eigen::Index o = 0;
    t.segment(o, N * q) = Eigen::Map<const Eigen::VectorXd>(X.data(), N * q);
    o += N * q;
    if (with_Z) {
      t.segment(o, M * q) = Eigen::Map<const Eigen::VectorXd>(Z.data(), M * q);
      o += M * q;
    }
    t.segment(o, k->num_params()) = k->params();
    o += k->num_params();
    t[o] = log_beta;
    return t;
  }

  double operator()(const Eigen::VectorXd& t, Eigen::VectorXd* grad) const {
    Eigen::Index o = 0;
    Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(t.data(), N, q);
    o += N * q;
    Eigen::MatrixXd Z;
    if (with_Z) {
      Z = Eigen::Map<const Eigen::MatrixXd>(t.data() + o, M, q);
      o += M * q;
    }
    k->set_params(t.segment(o, k->num_params()));
    o += k->num_params();
    const double log_beta = t[o];
    compute::Backend& b = *backend;
    compute::DeviceMatrix Xd = b.upload(X), Zd, dX = b.allocate(N, q), dZ;
    if (with_Z) {
      Zd = b.upload(Z);
      dZ = b.allocate(M, q);
      b.fill(0, dZ);
    }
    b.fill(0, dX);
    likelihood::LikelihoodGradient g;
    g.dX = &dX;
    g.dZ = with_Z ? &dZ : nullptr;
    const double v = lik->evaluate(Xd, with_Z ? &Zd : nullptr, *k, log_beta, grad ? &g : nullptr);
    if (grad) {
      grad->resize(t.size());
      Eigen::Index p = 0;
      Eigen::MatrixXd h = b.download(dX);
      grad->segment(p, N * q) = Eigen::Map<Eigen::VectorXd>(h.data(), N * q);
      p += N * q;
      if (with_Z) {
        h = b.download(dZ);
        grad->segment(p, M * q) = Eigen::Map<Eigen::VectorXd>(h.data(), M * q);
        p += M * q;
      }
      grad->segment(p, k->num_params()) = g.dparams;
      p += k->num_params();
      (*grad)[p] = g.dlog_beta;
    }
    return v;
  }
};

// Smooth data on random latent points: Y = f(X) + noise, D outputs.
inline void make_data(Eigen::Index N, Eigen::Index q, Eigen::Index D, unsigned seed,
                      Eigen::MatrixXd& X, Eigen::MatrixXd& Y) {
  std::srand(seed);
  X = Eigen::MatrixXd::Random(N, q);
  Eigen::MatrixXd W = Eigen::MatrixXd::Random(q, D);
  Y = (X * W).array().sin().matrix() + 0.05 * Eigen::MatrixXd::Random(N, D);
  Y.rowwise() -= Y.colwise().mean();
}

}  // namespace tclvm::test
