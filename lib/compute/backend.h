#pragma once
// The compute backend: device matrices and the operations the models need, with two
// implementations, CpuBackend (Eigen: the reference and the fallback) and OpenClBackend
// (PoCL + CLBlast + kernels/*.cl). This header includes neither OpenCL nor CLBlast.
//
// Conventions: every matrix is dense, column-major, double. Vectors are n x 1 matrices.
// Shapes are checked on every call; a mismatch throws tclvm::Error naming the operation,
// the argument and both shapes.
//
// Threads: a backend may be called from several threads at once, each on its own matrices
// (the objective's terms at once, model/objective_term.h). The CPU backend keeps no state
// between calls; OpenClBackend gives each thread its own queue (opencl_backend.h), so a
// thread finishes its work (finish()) before another thread reads what it wrote.
#include <Eigen/Dense>
#include <atomic>
#include <memory>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include "compute/fitc_passes.h"
#include "compute/profile.h"
#include "util/eigen_blocking.h"

namespace tclvm::compute {

using Index = Eigen::Index;
enum class Transpose { No, Yes };

class Backend;

// What a backend did since reset_counts(): host <-> device transfers, buffers made and
// work launched (the device-residency test reads them; a counting hook, not a profiler).
struct BackendCounts {
  long uploads = 0, downloads = 0;     // write() / upload() calls; reads the host waits for
  long bytes_up = 0, bytes_down = 0;
  long allocations = 0;                // buffers created: allocate(), upload() and internal ones
  long launches = 0;                   // device kernels and BLAS routines enqueued (0 on the CPU)
};

// The backend's own tally of the same: atomic, because the objective's terms may run on
// several threads at once (util/concurrent_tasks.h).
struct BackendCounters {
  std::atomic<long> uploads{0}, downloads{0}, bytes_up{0}, bytes_down{0}, allocations{0}, launches{0};
  BackendCounts snapshot() const {
    return {uploads.load(), downloads.load(), bytes_up.load(), bytes_down.load(), allocations.load(), launches.load()};
  }
  void reset() {
    for (std::atomic<long>* c : {&uploads, &downloads, &bytes_up, &bytes_down, &allocations, &launches}) c->store(0);
  }
};

// A matrix living on a backend (device memory for OpenCL, host memory for the CPU).
// Copies share storage (a handle); Backend::copy makes a deep copy.
class DeviceMatrix {
 public:
  struct Storage {
    virtual ~Storage() = default;
  };
  DeviceMatrix() = default;
  DeviceMatrix(Backend* backend, Index rows, Index cols, std::shared_ptr<Storage> storage)
      : backend_(backend), rows_(rows), cols_(cols), storage_(std::move(storage)) {}

  Index rows() const { return rows_; }
  Index cols() const { return cols_; }
  Index size() const { return rows_ * cols_; }
  bool empty() const { return storage_ == nullptr; }
  Backend* backend() const { return backend_; }
  Storage* storage() const { return storage_.get(); }

 private:
  Backend* backend_ = nullptr;
  Index rows_ = 0, cols_ = 0;
  std::shared_ptr<Storage> storage_;
};

class Backend {
 public:
  Backend() { util::fix_eigen_blocking(); }  // the host's products sum alike on every CPU
  virtual ~Backend() = default;
  // "cpu" or "opencl:PLATFORM:DEVICE"
  virtual std::string name() const = 0;
  // One line for a person: device name, compute units, memory.
  virtual std::string description() const = 0;

  // --- memory -------------------------------------------------------------------
  virtual DeviceMatrix allocate(Index rows, Index cols) = 0;  // contents undefined
  virtual DeviceMatrix upload(const Eigen::Ref<const Eigen::MatrixXd>& host) = 0;
  virtual void download(const DeviceMatrix& m, Eigen::MatrixXd& host) = 0;
  // Overwrites m (same shape) without reallocating: the optimiser's per-iteration upload.
  virtual void write(const Eigen::Ref<const Eigen::MatrixXd>& host, DeviceMatrix& m) = 0;
  virtual void copy(const DeviceMatrix& src, DeviceMatrix& dst) = 0;  // same shape
  virtual void fill(double value, DeviceMatrix& m) = 0;
  Eigen::MatrixXd download(const DeviceMatrix& m) {
    Eigen::MatrixXd h;
    download(m, h);
    return h;
  }
  // Waits for queued work; used by benchmarks.
  virtual void finish() = 0;
  BackendCounts counts() const { return counts_.snapshot(); }
  void reset_counts() { counts_.reset(); }

  // Fused FITC row passes (compute/fitc_passes.h) for outputs Y (N x D), M inducing points
  // in q dimensions; null where the backend has none (the CPU: its unfused products are
  // the reference) or they are switched off.
  virtual std::unique_ptr<FitcPasses> make_fitc_passes(const Eigen::MatrixXd& /*Y*/, Index /*M*/, Index /*q*/) {
    return nullptr;
  }

  // --- dense linear algebra ------------------------------------------------------
  // BLAS semantics throughout: beta == 0 ignores the previous contents of the output.
  // Outputs must not alias inputs unless an operation says so.
  // C = alpha op(A) op(B) + beta C
  virtual void gemm(Transpose ta, Transpose tb, double alpha, const DeviceMatrix& A,
                    const DeviceMatrix& B, double beta, DeviceMatrix& C) = 0;
  // C = alpha op(A) op(A)^T + beta C, C symmetric: both triangles are written.
  virtual void syrk(Transpose t, double alpha, const DeviceMatrix& A, double beta,
                    DeviceMatrix& C) = 0;
  // y = alpha op(A) x + beta y
  virtual void gemv(Transpose t, double alpha, const DeviceMatrix& A, const DeviceMatrix& x,
                    double beta, DeviceMatrix& y) = 0;
  // B <- op(L)^-1 B, L lower triangular (m x m), B (m x n).
  virtual void trsm_lower(Transpose t, const DeviceMatrix& L, DeviceMatrix& B) = 0;

  // --- element-wise and reductions ----------------------------------------------
  virtual void axpy(double alpha, const DeviceMatrix& X, DeviceMatrix& Y) = 0;  // Y += alpha X
  virtual void scale(double alpha, DeviceMatrix& X) = 0;                         // X *= alpha
  virtual void hadamard(const DeviceMatrix& A, DeviceMatrix& B) = 0;             // B = A .* B
  virtual void scale_columns(const DeviceMatrix& v, DeviceMatrix& A) = 0;  // A(:,j) *= v[j]
  virtual void scale_rows(const DeviceMatrix& v, DeviceMatrix& A) = 0;     // A(i,:) *= v[i]
  // out[j] = sum_i A(i,j) B(i,j)   (out: cols x 1)
  virtual void column_dots(const DeviceMatrix& A, const DeviceMatrix& B, DeviceMatrix& out) = 0;
  virtual double sum(const DeviceMatrix& A) = 0;
  virtual double dot(const DeviceMatrix& A, const DeviceMatrix& B) = 0;  // sum A .* B
  // A(i,i) += alpha, A square (white noise, jitter).
  virtual void add_diagonal(double alpha, DeviceMatrix& A) = 0;
  virtual double trace(const DeviceMatrix& A) = 0;  // A square
  // sum(A) and trace(A) (A square; each when asked) begun now and answered later, the same
  // values as sum() and trace(): OpenCL queues both and their read without waiting, so that
  // the answer comes with the next wait on this thread (the K_uu gradient's contraction
  // read, when a sum kernel's bias and white take them) instead of a round trip of its own;
  // the CPU backend answers at once. A must not change before answer(); destroying an
  // unanswered one waits for its read.
  class PendingReductions {
   public:
    virtual ~PendingReductions() = default;
    virtual std::pair<std::optional<double>, std::optional<double>> answer() = 0;  // {sum, trace}
  };
  virtual std::unique_ptr<PendingReductions> sum_and_trace_later(const DeviceMatrix& A, bool sum, bool trace);
  // False when any entry is NaN or +-inf (the covariances' input check).
  virtual bool all_finite(const DeviceMatrix& A) = 0;
  // all_finite of each matrix, in order; OpenCL waits once for all of them.
  virtual std::vector<bool> all_finite_each(const std::vector<const DeviceMatrix*>& As) {
    std::vector<bool> r;
    for (const DeviceMatrix* A : As) r.push_back(all_finite(*A));
    return r;
  }
  // all_finite_each begun now and answered later: OpenCL queues the counts and their read
  // without waiting, so that the answer comes with the next wait on this thread (a download
  // the caller makes anyway) instead of a round trip of its own; the CPU backend answers at
  // once. The matrices must not change before answer(); destroying an unanswered check
  // waits for its read.
  class FiniteCheck {
   public:
    virtual ~FiniteCheck() = default;
    virtual std::vector<bool> answer() = 0;
  };
  virtual std::unique_ptr<FiniteCheck> all_finite_each_later(const std::vector<const DeviceMatrix*>& As);

  // --- covariance primitives (fused device kernels) -------------------------------
  // Squared-exponential cross block, X (n x q), Z (m x q), K (n x m):
  //   K(i,j) = variance * exp(-0.5 * sum_d w[d] (X(i,d) - Z(j,d))^2)
  virtual void sqexp_cross(const DeviceMatrix& X, const DeviceMatrix& Z,
                           const Eigen::VectorXd& w, double variance, DeviceMatrix& K) = 0;
  // Contractions with G = dL/dK (n x m), recomputing K on the fly (no n x m x q tensor).
  // Each output that is non-null is ACCUMULATED into (+=):
  //   dX(i,d) += -sum_j G(i,j) K(i,j) w[d] (X(i,d) - Z(j,d))
  //   dZ(j,d) += +sum_i G(i,j) K(i,j) w[d] (X(i,d) - Z(j,d))
  //   dw[d]   += -0.5 sum_ij G(i,j) K(i,j) (X(i,d) - Z(j,d))^2
  //   *dvariance += sum_ij G(i,j) K(i,j) / variance
  // dX and dZ may be the same matrix (the square block K(X, X), where X is both arguments).
  virtual void sqexp_contract(const DeviceMatrix& X, const DeviceMatrix& Z,
                              const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                              DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw,
                              double* dvariance) = 0;

  // --- stationary profiles (compute/profile.h) --------------------------------------
  // K(i,j) = variance * f(r2), r2 = sum_d w[d] (X(i,d) - Z(j,d))^2, for the profile f.
  // The squared exponential runs sqexp_cross itself (bit for bit); the others profile_cross.
  void stationary_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                        const Eigen::VectorXd& w, double variance, DeviceMatrix& K);
  // sqexp_contract's contractions for any profile (with t = G(i,j) variance f'(r2)):
  //   dX(i,d) += 2 w[d] sum_j t (X(i,d) - Z(j,d)),  dZ(j,d) -= 2 w[d] sum_i t (X(i,d) - Z(j,d))
  //   dw[d] += sum_ij t (X(i,d) - Z(j,d))^2,  *dvariance += sum_ij G(i,j) f(r2)
  //   *dalpha += sum_ij G(i,j) variance df/dalpha  (the rational quadratic's shape)
  // each accumulated when non-null; dX and dZ may be the same matrix.
  void stationary_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                           const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                           DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance,
                           double* dalpha);

 protected:
  BackendCounters counts_;
  // The profiles other than the squared exponential (p is checked; the rest is not yet).
  virtual void profile_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                             const Eigen::VectorXd& w, double variance, DeviceMatrix& K) = 0;
  virtual void profile_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                                const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance,
                                double* dalpha) = 0;
};

inline std::unique_ptr<Backend::PendingReductions> Backend::sum_and_trace_later(const DeviceMatrix& A, bool s,
                                                                              bool t) {
  struct Answered final : PendingReductions {
    std::pair<std::optional<double>, std::optional<double>> values;
    std::pair<std::optional<double>, std::optional<double>> answer() override { return values; }
  };
  auto r = std::make_unique<Answered>();
  if (s) r->values.first = sum(A);
  if (t) r->values.second = trace(A);
  return r;
}

inline std::unique_ptr<Backend::FiniteCheck> Backend::all_finite_each_later(
    const std::vector<const DeviceMatrix*>& As) {
  struct Answered final : FiniteCheck {
    std::vector<bool> finite;
    std::vector<bool> answer() override { return finite; }
  };
  auto check = std::make_unique<Answered>();
  check->finite = all_finite_each(As);
  return check;
}

}  // namespace tclvm::compute
