#pragma once
// Shape and argument checks shared by both backends, so CpuBackend and OpenClBackend
// reject the same inputs with the same messages.
#include <cmath>
#include <string>

#include "compute/backend.h"
#include "util/error.h"

namespace tclvm::compute {

inline std::string shape_str(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}
inline std::string shape_str(const DeviceMatrix& m) { return shape_str(m.rows(), m.cols()); }

[[noreturn]] inline void shape_error(const char* op, const std::string& what) {
  throw Error(std::string("compute::") + op + ": " + what);
}

// The argument was allocated on this backend and is not empty.
inline void require_on(const Backend* self, const char* op, const char* arg,
                       const DeviceMatrix& m) {
  if (m.empty()) shape_error(op, std::string("argument ") + arg + " is an empty (unallocated) matrix");
  if (m.backend() != self)
    shape_error(op, std::string("argument ") + arg + " belongs to another backend (" +
                        (m.backend() ? m.backend()->name() : std::string("none")) + ")");
}

inline void require_shape(const char* op, const char* arg, const DeviceMatrix& m, Index rows,
                          Index cols) {
  if (m.rows() != rows || m.cols() != cols)
    shape_error(op, std::string("argument ") + arg + " is " + shape_str(m) + ", expected " +
                        shape_str(rows, cols));
}

inline void require_same_shape(const char* op, const char* a, const DeviceMatrix& A,
                               const char* b, const DeviceMatrix& B) {
  if (A.rows() != B.rows() || A.cols() != B.cols())
    shape_error(op, std::string("arguments ") + a + " (" + shape_str(A) + ") and " + b + " (" +
                        shape_str(B) + ") must have the same shape");
}

inline void require_vector(const char* op, const char* arg, const DeviceMatrix& v, Index n) {
  if (v.rows() * v.cols() != n || (v.rows() != 1 && v.cols() != 1) )
    shape_error(op, std::string("argument ") + arg + " is " + shape_str(v) +
                        ", expected a vector of length " + std::to_string(n));
}

inline Index op_rows(Transpose t, const DeviceMatrix& A) {
  return t == Transpose::No ? A.rows() : A.cols();
}
inline Index op_cols(Transpose t, const DeviceMatrix& A) {
  return t == Transpose::No ? A.cols() : A.rows();
}

inline void check_gemm(const char* op, Transpose ta, Transpose tb, const DeviceMatrix& A,
                       const DeviceMatrix& B, const DeviceMatrix& C) {
  const Index m = op_rows(ta, A), k = op_cols(ta, A), kb = op_rows(tb, B), n = op_cols(tb, B);
  if (k != kb)
    shape_error(op, "inner dimensions differ: op(A) is " + shape_str(m, k) + ", op(B) is " +
                        shape_str(kb, n));
  require_shape(op, "C", C, m, n);
}

inline void check_sqexp(const char* op, const DeviceMatrix& X, const DeviceMatrix& Z,
                        const Eigen::VectorXd& w, double variance) {
  if (X.cols() != Z.cols())
    shape_error(op, "X (" + shape_str(X) + ") and Z (" + shape_str(Z) +
                        ") must have the same number of columns");
  if (w.size() != X.cols())
    shape_error(op, "w has " + std::to_string(w.size()) + " entries, expected " +
                        std::to_string(X.cols()) + " (the columns of X)");
  if (!std::isfinite(variance) || variance <= 0)
    shape_error(op, "variance must be positive and finite, got " + std::to_string(variance));
  for (Index d = 0; d < w.size(); ++d)
    if (!std::isfinite(w[d]) || w[d] < 0)
      shape_error(op, "w[" + std::to_string(d) + "] must be non-negative and finite, got " +
                          std::to_string(w[d]));
}

// A stationary cross block K (n x m) of X (n x q) and Z (m x q): sqexp_cross and the
// profiles' stationary_cross, on either backend.
inline void check_cross(const char* op, const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                        double variance, const DeviceMatrix& K) {
  check_sqexp(op, X, Z, w, variance);
  require_shape(op, "K", K, X.rows(), Z.rows());
}

// Its contraction with G (n x m) into the outputs asked for: dX (n x q), dZ (m x q), dw (q).
inline void check_contract(const char* op, const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                           double variance, const DeviceMatrix& G, const DeviceMatrix* dX, const DeviceMatrix* dZ,
                           const Eigen::VectorXd* dw) {
  check_sqexp(op, X, Z, w, variance);
  require_shape(op, "G", G, X.rows(), Z.rows());
  const Index n = X.rows(), m = Z.rows(), q = X.cols();
  if (dX) require_shape(op, "dX", *dX, n, q);
  if (dZ) require_shape(op, "dZ", *dZ, m, q);
  if (dw && dw->size() != q)
    shape_error(op, "dw has " + std::to_string(dw->size()) + " entries, expected " + std::to_string(q));
}

}  // namespace tclvm::compute
