#pragma once
// The squared-exponential cross block and its contraction one column (one inducing point j)
// at a time, over the rows of x: the single CPU copy of the formulas of kernels/sqexp.cl
// (tclvm_sqexp8 and the contractions) and of fitc_common.cl's fitc_cross8, shared by
// CpuBackend::sqexp_cross / sqexp_contract (all N rows) and the CPU FITC passes (a block
// of rows, cpu/fitc_passes.cpp).
//   K(i, j) = variance exp(-0.5 sum_d w[d] (x(i, d) - z(j, d))^2)
#include <Eigen/Dense>

namespace tclvm::compute::cpu_sqexp {

using Eigen::Index;

// k = column j of K (the rows of x against row j of z), e.g. K.col(j); r2 is scratch.
template <class X, class Zm, class Out>
inline void cross_column(const X& x, const Zm& z, Index j, const Eigen::VectorXd& w, double variance,
                         Eigen::ArrayXd& r2, Out&& k) {
  r2.setZero(x.rows());
  for (Index d = 0; d < x.cols(); ++d) r2 += w[d] * (x.col(d).array() - z(j, d)).square();
  k.array() = variance * (-0.5 * r2).exp();
}

// With t = column j of G .* K: gx(i, d) -= w[d] t_i diff_id, gz(j, d) += w[d] sum_i t_i diff_id,
// gw[d] -= 1/2 sum_i t_i diff_id^2, diff_id = x(i, d) - z(j, d) (each output optional).
template <class X, class Zm>
inline void contract_column(const X& x, const Zm& z, Index j, const Eigen::VectorXd& w, const Eigen::ArrayXd& t,
                            Eigen::ArrayXd& diff, Eigen::MatrixXd* gx, Eigen::MatrixXd* gz, Eigen::VectorXd* gw) {
  for (Index d = 0; d < x.cols(); ++d) {
    diff = x.col(d).array() - z(j, d);
    if (gx) gx->col(d).array() -= w[d] * t * diff;
    if (gz) (*gz)(j, d) += w[d] * (t * diff).sum();
    if (gw) (*gw)[d] -= 0.5 * (t * diff.square()).sum();
  }
}

}  // namespace tclvm::compute::cpu_sqexp
