#include "compute/cpu/cpu_backend.h"
#include "compute/cpu/fitc_passes.h"
#include "compute/cpu/profile_formulas.h"
#include "compute/cpu/sqexp_columns.h"

#include <cmath>

#include "compute/checks.h"

namespace tclvm::compute {
namespace {
struct CpuStorage final : DeviceMatrix::Storage {
  Eigen::MatrixXd m;
};
using Eigen::MatrixXd;
}  // namespace

std::string CpuBackend::description() const {
  return "cpu: Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
         std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) +
         ", single thread (the reference backend)";
}

CpuFitcOptions CpuFitcOptions::from_environment() {
  const FitcTuningWords words = fitc_tuning_words();
  CpuFitcOptions o;
  o.passes = words.fused.value_or(o.passes);
  o.rows = words.rows.value_or(static_cast<int>(o.rows));
  return o;
}

std::unique_ptr<FitcPasses> CpuBackend::make_fitc_passes(const Eigen::MatrixXd& Y, Index M, Index q) {
  if (!fitc_.passes) return nullptr;
  return std::make_unique<CpuFitcPasses>(*this, Y, M, q, fitc_.rows);
}

MatrixXd& CpuBackend::host(const DeviceMatrix& m, const char* op, const char* arg) {
  require_on(this, op, arg, m);
  return static_cast<CpuStorage*>(m.storage())->m;
}

DeviceMatrix CpuBackend::allocate(Index rows, Index cols) {
  if (rows < 0 || cols < 0)
    shape_error("allocate", "negative shape " + shape_str(rows, cols));
  auto s = std::make_shared<CpuStorage>();
  s->m.resize(rows, cols);
  ++counts_.allocations;
  return DeviceMatrix(this, rows, cols, std::move(s));
}

DeviceMatrix CpuBackend::upload(const Eigen::Ref<const MatrixXd>& h) {
  auto s = std::make_shared<CpuStorage>();
  s->m = h;
  ++counts_.allocations;
  ++counts_.uploads;
  counts_.bytes_up += static_cast<long>(h.size() * sizeof(double));
  return DeviceMatrix(this, h.rows(), h.cols(), std::move(s));
}

void CpuBackend::download(const DeviceMatrix& m, MatrixXd& h) {
  h = host(m, "download", "m");
  ++counts_.downloads;
  counts_.bytes_down += static_cast<long>(h.size() * sizeof(double));
}

void CpuBackend::write(const Eigen::Ref<const MatrixXd>& h, DeviceMatrix& m) {
  MatrixXd& d = host(m, "write", "m");
  ++counts_.uploads;
  counts_.bytes_up += static_cast<long>(h.size() * sizeof(double));
  if (h.rows() != m.rows() || h.cols() != m.cols())
    shape_error("write", "host matrix is " + shape_str(h.rows(), h.cols()) +
                             ", device matrix m is " + shape_str(m));
  d = h;
}

void CpuBackend::copy(const DeviceMatrix& src, DeviceMatrix& dst) {
  const MatrixXd& s = host(src, "copy", "src");
  MatrixXd& d = host(dst, "copy", "dst");
  require_same_shape("copy", "src", src, "dst", dst);
  d = s;
}

void CpuBackend::fill(double value, DeviceMatrix& m) { host(m, "fill", "m").setConstant(value); }

// Nothing is ever queued: every call above has finished when it returns.
void CpuBackend::finish() {}

// ---- dense linear algebra -----------------------------------------------------------

void CpuBackend::gemm(Transpose ta, Transpose tb, double alpha, const DeviceMatrix& A,
                      const DeviceMatrix& B, double beta, DeviceMatrix& C) {
  const MatrixXd& a = host(A, "gemm", "A");
  const MatrixXd& b = host(B, "gemm", "B");
  MatrixXd& c = host(C, "gemm", "C");
  check_gemm("gemm", ta, tb, A, B, C);
  if (beta == 0) c.setZero(); else if (beta != 1) c *= beta;
  const bool nA = ta == Transpose::No, nB = tb == Transpose::No;
  if (nA && nB) c.noalias() += alpha * a * b;
  else if (nA) c.noalias() += alpha * a * b.transpose();
  else if (nB) c.noalias() += alpha * a.transpose() * b;
  else c.noalias() += alpha * a.transpose() * b.transpose();
}

void CpuBackend::syrk(Transpose t, double alpha, const DeviceMatrix& A, double beta,
                      DeviceMatrix& C) {
  const MatrixXd& a = host(A, "syrk", "A");
  MatrixXd& c = host(C, "syrk", "C");
  const Index n = op_rows(t, A);
  require_shape("syrk", "C", C, n, n);
  if (beta == 0) c.setZero(); else if (beta != 1) c *= beta;
  if (t == Transpose::No) c.selfadjointView<Eigen::Lower>().rankUpdate(a, alpha);
  else c.selfadjointView<Eigen::Lower>().rankUpdate(a.transpose(), alpha);
  c.triangularView<Eigen::StrictlyUpper>() = c.transpose();
}

void CpuBackend::gemv(Transpose t, double alpha, const DeviceMatrix& A, const DeviceMatrix& x,
                      double beta, DeviceMatrix& y) {
  const MatrixXd& a = host(A, "gemv", "A");
  const MatrixXd& xv = host(x, "gemv", "x");
  MatrixXd& yv = host(y, "gemv", "y");
  require_vector("gemv", "x", x, op_cols(t, A));
  require_vector("gemv", "y", y, op_rows(t, A));
  auto xr = xv.reshaped();
  auto yr = yv.reshaped();
  if (beta == 0) yr.setZero(); else if (beta != 1) yr *= beta;
  if (t == Transpose::No) yr.noalias() += alpha * a * xr;
  else yr.noalias() += alpha * a.transpose() * xr;
}

void CpuBackend::trsm_lower(Transpose t, const DeviceMatrix& L, DeviceMatrix& B) {
  const MatrixXd& l = host(L, "trsm_lower", "L");
  MatrixXd& b = host(B, "trsm_lower", "B");
  if (L.rows() != L.cols()) shape_error("trsm_lower", "L is " + shape_str(L) + ", not square");
  if (B.rows() != L.rows())
    shape_error("trsm_lower", "B is " + shape_str(B) + ", expected " +
                                  std::to_string(L.rows()) + " rows (L is " + shape_str(L) + ")");
  if (t == Transpose::No) l.triangularView<Eigen::Lower>().solveInPlace(b);
  else l.transpose().triangularView<Eigen::Upper>().solveInPlace(b);
}

// ---- element-wise and reductions ---------------------------------------------------

void CpuBackend::axpy(double alpha, const DeviceMatrix& X, DeviceMatrix& Y) {
  const MatrixXd& x = host(X, "axpy", "X");
  MatrixXd& y = host(Y, "axpy", "Y");
  require_same_shape("axpy", "X", X, "Y", Y);
  y += alpha * x;
}

void CpuBackend::scale(double alpha, DeviceMatrix& X) { host(X, "scale", "X") *= alpha; }

void CpuBackend::hadamard(const DeviceMatrix& A, DeviceMatrix& B) {
  const MatrixXd& a = host(A, "hadamard", "A");
  MatrixXd& b = host(B, "hadamard", "B");
  require_same_shape("hadamard", "A", A, "B", B);
  b.array() *= a.array();
}

void CpuBackend::scale_columns(const DeviceMatrix& v, DeviceMatrix& A) {
  const MatrixXd& vv = host(v, "scale_columns", "v");
  MatrixXd& a = host(A, "scale_columns", "A");
  require_vector("scale_columns", "v", v, A.cols());
  a = a * vv.reshaped().asDiagonal();
}

void CpuBackend::scale_rows(const DeviceMatrix& v, DeviceMatrix& A) {
  const MatrixXd& vv = host(v, "scale_rows", "v");
  MatrixXd& a = host(A, "scale_rows", "A");
  require_vector("scale_rows", "v", v, A.rows());
  a = vv.reshaped().asDiagonal() * a;
}

void CpuBackend::column_dots(const DeviceMatrix& A, const DeviceMatrix& B, DeviceMatrix& out) {
  const MatrixXd& a = host(A, "column_dots", "A");
  const MatrixXd& b = host(B, "column_dots", "B");
  MatrixXd& o = host(out, "column_dots", "out");
  require_same_shape("column_dots", "A", A, "B", B);
  require_vector("column_dots", "out", out, A.cols());
  o.reshaped() = (a.array() * b.array()).colwise().sum().transpose();
}

double CpuBackend::sum(const DeviceMatrix& A) { return host(A, "sum", "A").sum(); }

double CpuBackend::dot(const DeviceMatrix& A, const DeviceMatrix& B) {
  const MatrixXd& a = host(A, "dot", "A");
  const MatrixXd& b = host(B, "dot", "B");
  require_same_shape("dot", "A", A, "B", B);
  return (a.array() * b.array()).sum();
}

void CpuBackend::add_diagonal(double alpha, DeviceMatrix& A) {
  MatrixXd& a = host(A, "add_diagonal", "A");
  if (A.rows() != A.cols()) shape_error("add_diagonal", "A is " + shape_str(A) + ", not square");
  a.diagonal().array() += alpha;
}

double CpuBackend::trace(const DeviceMatrix& A) {
  const MatrixXd& a = host(A, "trace", "A");
  if (A.rows() != A.cols()) shape_error("trace", "A is " + shape_str(A) + ", not square");
  return a.trace();
}

bool CpuBackend::all_finite(const DeviceMatrix& A) { return host(A, "all_finite", "A").allFinite(); }

// ---- covariance primitives ------------------------------------------------------------
// Column by column: K(:, j) needs only X and Z(j, :), so nothing n x m x q is formed and
// the inner loops are Eigen array expressions (vectorised exp).

void CpuBackend::sqexp_cross(const DeviceMatrix& X, const DeviceMatrix& Z,
                             const Eigen::VectorXd& w, double variance, DeviceMatrix& K) {
  const MatrixXd& x = host(X, "sqexp_cross", "X");
  const MatrixXd& z = host(Z, "sqexp_cross", "Z");
  MatrixXd& k = host(K, "sqexp_cross", "K");
  check_cross("sqexp_cross", X, Z, w, variance, K);
  Eigen::ArrayXd r2;
  for (Index j = 0; j < z.rows(); ++j) cpu_sqexp::cross_column(x, z, j, w, variance, r2, k.col(j));
}

void CpuBackend::sqexp_contract(const DeviceMatrix& X, const DeviceMatrix& Z,
                                const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw,
                                double* dvariance) {
  const MatrixXd& x = host(X, "sqexp_contract", "X");
  const MatrixXd& z = host(Z, "sqexp_contract", "Z");
  const MatrixXd& g = host(G, "sqexp_contract", "G");
  check_contract("sqexp_contract", X, Z, w, variance, G, dX, dZ, dw);
  const Index n = x.rows(), m = z.rows(), q = x.cols();
  // Accumulate into local sums first: dX and dZ may be the same matrix.
  MatrixXd gx = MatrixXd::Zero(dX ? n : 0, q), gz = MatrixXd::Zero(dZ ? m : 0, q);
  Eigen::VectorXd gw = Eigen::VectorXd::Zero(q);
  double gv = 0;
  Eigen::ArrayXd r2, t(n), diff(n);
  for (Index j = 0; j < m; ++j) {
    cpu_sqexp::cross_column(x, z, j, w, 1.0, r2, t);
    t = g.col(j).array() * variance * t;  // G .* K, column j (in this order: training paths depend on the last bit)
    if (dvariance) gv += t.sum();
    cpu_sqexp::contract_column(x, z, j, w, t, diff, dX ? &gx : nullptr, dZ ? &gz : nullptr, dw ? &gw : nullptr);
  }
  if (dX) host(*dX, "sqexp_contract", "dX") += gx;
  if (dZ) host(*dZ, "sqexp_contract", "dZ") += gz;
  if (dw) *dw += gw;
  if (dvariance) *dvariance += gv / variance;
}

// ---- stationary profiles other than the squared exponential ---------------------------
// Entry by entry through kernels/profile.cl's tclvm_profile (the reference for stationary.cl).

namespace {
double scaled_r2(const MatrixXd& x, const MatrixXd& z, const Eigen::VectorXd& w, Index i, Index j) {
  double r2 = 0;
  for (Index d = 0; d < x.cols(); ++d) r2 += w[d] * (x(i, d) - z(j, d)) * (x(i, d) - z(j, d));
  return r2;
}
}  // namespace

void CpuBackend::profile_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                               const Eigen::VectorXd& w, double variance, DeviceMatrix& K) {
  const MatrixXd& x = host(X, "stationary_cross", "X");
  const MatrixXd& z = host(Z, "stationary_cross", "Z");
  MatrixXd& k = host(K, "stationary_cross", "K");
  check_cross("stationary_cross", X, Z, w, variance, K);
  double f, df, dfa;
  for (Index j = 0; j < z.rows(); ++j)
    for (Index i = 0; i < x.rows(); ++i) {
      profile_cl::tclvm_profile(static_cast<int>(p.kind), p.alpha, scaled_r2(x, z, w, i, j), &f, &df, &dfa);
      k(i, j) = variance * f;
    }
}

void CpuBackend::profile_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                                  const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                  DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance,
                                  double* dalpha) {
  const char* op = "stationary_contract";
  const MatrixXd& x = host(X, op, "X");
  const MatrixXd& z = host(Z, op, "Z");
  const MatrixXd& g = host(G, op, "G");
  check_contract(op, X, Z, w, variance, G, dX, dZ, dw);
  const Index n = x.rows(), m = z.rows(), q = x.cols();
  // Local sums first: dX and dZ may be the same matrix.
  MatrixXd gx = MatrixXd::Zero(n, q), gz = MatrixXd::Zero(m, q);
  Eigen::VectorXd gw = Eigen::VectorXd::Zero(q);
  double gv = 0, ga = 0, f, df, dfa;
  for (Index j = 0; j < m; ++j)
    for (Index i = 0; i < n; ++i) {
      profile_cl::tclvm_profile(static_cast<int>(p.kind), p.alpha, scaled_r2(x, z, w, i, j), &f, &df, &dfa);
      const double t = g(i, j) * variance * df;
      gv += g(i, j) * f;
      ga += g(i, j) * variance * dfa;
      for (Index d = 0; d < q; ++d) {
        const double diff = x(i, d) - z(j, d);
        gx(i, d) += 2 * w[d] * t * diff;
        gz(j, d) -= 2 * w[d] * t * diff;
        gw[d] += t * diff * diff;
      }
    }
  if (dX) host(*dX, op, "dX") += gx;
  if (dZ) host(*dZ, op, "dZ") += gz;
  if (dw) *dw += gw;
  if (dvariance) *dvariance += gv;
  if (dalpha) *dalpha += ga;
}

}  // namespace tclvm::compute
