#pragma once
// CpuBackend: every Backend operation in plain single-threaded Eigen. It is the reference
// the OpenCL backend is tested against, and the fallback where no OpenCL device exists.
#include "compute/backend.h"

namespace tclvm::compute {

// The CPU backend's FITC row passes (cpu/fitc_passes.h): on by default, 256 rows a block
// (a block's V, K and two scratch matrices stay in L2 at the Table 1 M = 100);
// $TCLVM_FITC_TUNING's fused and rows words apply over these.
struct CpuFitcOptions {
  bool passes = true;
  Index rows = 256;
  static CpuFitcOptions from_environment();
};

class CpuBackend final : public Backend {
 public:
  CpuBackend() : CpuBackend(CpuFitcOptions::from_environment()) {}
  explicit CpuBackend(CpuFitcOptions fitc) : fitc_(fitc) {}
  std::string name() const override { return "cpu"; }
  std::string description() const override;
  // Null when the options switch the passes off: the likelihood's unfused stages (the reference).
  std::unique_ptr<FitcPasses> make_fitc_passes(const Eigen::MatrixXd& Y, Index M, Index q) override;

  DeviceMatrix allocate(Index rows, Index cols) override;
  DeviceMatrix upload(const Eigen::Ref<const Eigen::MatrixXd>& host) override;
  void download(const DeviceMatrix& m, Eigen::MatrixXd& host) override;
  using Backend::download;
  void write(const Eigen::Ref<const Eigen::MatrixXd>& host, DeviceMatrix& m) override;
  void copy(const DeviceMatrix& src, DeviceMatrix& dst) override;
  void fill(double value, DeviceMatrix& m) override;
  void finish() override;

  void gemm(Transpose ta, Transpose tb, double alpha, const DeviceMatrix& A,
            const DeviceMatrix& B, double beta, DeviceMatrix& C) override;
  void syrk(Transpose t, double alpha, const DeviceMatrix& A, double beta,
            DeviceMatrix& C) override;
  void gemv(Transpose t, double alpha, const DeviceMatrix& A, const DeviceMatrix& x,
            double beta, DeviceMatrix& y) override;
  void trsm_lower(Transpose t, const DeviceMatrix& L, DeviceMatrix& B) override;

  void axpy(double alpha, const DeviceMatrix& X, DeviceMatrix& Y) override;
  void scale(double alpha, DeviceMatrix& X) override;
  void hadamard(const DeviceMatrix& A, DeviceMatrix& B) override;
  void scale_columns(const DeviceMatrix& v, DeviceMatrix& A) override;
  void scale_rows(const DeviceMatrix& v, DeviceMatrix& A) override;
  void column_dots(const DeviceMatrix& A, const DeviceMatrix& B, DeviceMatrix& out) override;
  double sum(const DeviceMatrix& A) override;
  double dot(const DeviceMatrix& A, const DeviceMatrix& B) override;
  void add_diagonal(double alpha, DeviceMatrix& A) override;
  double trace(const DeviceMatrix& A) override;
  bool all_finite(const DeviceMatrix& A) override;

  void sqexp_cross(const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                   double variance, DeviceMatrix& K) override;
  void sqexp_contract(const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                      double variance, const DeviceMatrix& G, DeviceMatrix* dX,
                      DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance) override;

 protected:
  void profile_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                     double variance, DeviceMatrix& K) override;
  void profile_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                        double variance, const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                        Eigen::VectorXd* dw, double* dvariance, double* dalpha) override;

 public:

  // Host access to a matrix of this backend (no copy).
  Eigen::MatrixXd& host(const DeviceMatrix& m, const char* op, const char* arg);

 private:
  CpuFitcOptions fitc_;
};

}  // namespace tclvm::compute
