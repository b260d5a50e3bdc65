#pragma once
// OpenClBackend: Backend on an OpenCL device with cl_khr_fp64 (PoCL's CPU device here).
// Dense linear algebra goes to CLBlast; element-wise ops, reductions and the fused
// squared-exponential kernels are tclvm's own (kernels/*.cl, built as ONE program per
// context, since PoCL compiles take seconds). The launches are in opencl_backend.cpp.
//
// Threads: each thread that calls the backend gets its own lane — command queue, kernel
// objects (whose arguments are per object), scratch and weights buffers — so that the
// objective's terms can run at once (util/concurrent_tasks.h) on distinct matrices. Work a
// thread queued is ordered only within its lane: a matrix handed to another thread must be
// finished first (finish(), on the thread that queued the work).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "compute/backend.h"
#include "compute/opencl/cl_util.h"
#include "compute/opencl/tuning.h"

namespace tclvm::compute {

class OpenClBackend final : public Backend {
 public:
  // Device `device` of platform `platform`; (-1, -1): the first device with cl_khr_fp64.
  // Throws tclvm::Error listing the devices when there is no such (usable) device.
  OpenClBackend(int platform = -1, int device = -1);
  ~OpenClBackend() override;
  OpenClBackend(const OpenClBackend&) = delete;
  OpenClBackend& operator=(const OpenClBackend&) = delete;

  std::string name() const override;
  std::string description() const override { return description_; }

  DeviceMatrix allocate(Index rows, Index cols) override;
  DeviceMatrix upload(const Eigen::Ref<const Eigen::MatrixXd>& host) override;
  void download(const DeviceMatrix& m, Eigen::MatrixXd& host) override;
  using Backend::download;
  void write(const Eigen::Ref<const Eigen::MatrixXd>& host, DeviceMatrix& m) override;
  void copy(const DeviceMatrix& src, DeviceMatrix& dst) override;
  void fill(double value, DeviceMatrix& m) override;
  void finish() override;
  std::unique_ptr<FitcPasses> make_fitc_passes(const Eigen::MatrixXd& Y, Index M, Index q) override;
  const FitcTuning& fitc_tuning() const { return fitc_tuning_; }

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
  std::vector<bool> all_finite_each(const std::vector<const DeviceMatrix*>& As) override;
  std::unique_ptr<FiniteCheck> all_finite_each_later(const std::vector<const DeviceMatrix*>& As) override;
  std::unique_ptr<PendingReductions> sum_and_trace_later(const DeviceMatrix& A, bool sum, bool trace) override;
  // sum(A)'s partials enqueued into out[first, first + the count returned), no wait (the
  // fused FITC passes read them with their own results); add_partials adds them in the
  // order that gives sum()'s bits. At most kMaxPartials.
  static constexpr std::size_t kMaxPartials = 64;
  // Work-group size of tclvm's kernels (a power of two), and the lanes of the barrier-free
  // sums (kernels/reduce.cl, sqexp.cl: TCLVM_LANES, passed to the compiler from here): the
  // lanes' tree decides a sum's bits.
  static constexpr std::size_t kLanes = 64;
  std::size_t enqueue_sum(const DeviceMatrix& A, cl_mem out, std::size_t first);
  static double add_partials(const double* partials, std::size_t n);
  // Reductions queued with their read, answered later (opencl_backend.cpp).
  class QueuedSums;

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

  cl_context context() const { return context_; }
  cl_device_id device() const { return device_; }
  cl_command_queue queue() { return lane().queue; }  // the calling thread's
  // The device buffer of a matrix of this backend.
  cl_mem buffer(const DeviceMatrix& m, const char* op, const char* arg) const;
  // Seconds the program build took (PoCL: seconds cold, fast from its kernel cache).
  double build_seconds() const { return build_seconds_; }
  Index compute_units() const;
  // For the launchers beside this file (fitc_passes.cpp): a kernel of the program, and its
  // launch (counted; a zero global size launches nothing).
  cl_kernel kernel(const char* name);
  void launch(cl_kernel k, std::size_t dims, const std::size_t* global, const std::size_t* local);
  // One work item per entry (or row), in work-groups of the element-wise kernels' size.
  void launch_1d(cl_kernel k, Index items);

 private:
  void create_context_and_program();  // the constructor's steps after choosing the device
  void release();                     // every OpenCL object made so far (destructor, failed constructor)
  cl_mem weights(const Eigen::VectorXd& w);  // w in the backend's one small weights buffer
  // tclvm_reduce (kernels/reduce.cl) of each job, launched one after another into one
  // scratch buffer and read with one wait; each job's partials added in a fixed order.
  struct ReduceJob {
    long count, stride;
    int mode;
    cl_mem A, B;
    std::size_t max_groups = 0;  // 0: kMaxGroups; the partials' split decides a sum's bits
  };
  std::vector<double> reduce(const std::vector<ReduceJob>& jobs);
  static std::size_t partials_of(const ReduceJob& j);  // how many partials the job's sum has
  std::size_t enqueue_reduce(const ReduceJob& j, cl_mem out, std::size_t first);  // no wait
  double reduce(long count, long stride, int mode, cl_mem A, cl_mem B) {
    return reduce(std::vector<ReduceJob>{{count, stride, mode, A, B}})[0];
  }
  // The jobs enqueued into the scratch buffer and its read queued without a wait: their
  // sums when the read is done (QueuedSums).
  std::unique_ptr<QueuedSums> reduce_later(const std::vector<ReduceJob>& jobs);
  // scale_columns / scale_rows: A's entries times v's (length entries) through kernel_name.
  void scale_by(const DeviceMatrix& v, Index length, DeviceMatrix& A, const char* op, const char* kernel_name);
  cl_mem scratch(std::size_t doubles);  // a reused device buffer of at least that size
  // sqexp_cross and profile_cross: the checks, then kernel_name on (n, m, q, X, Z, w, variance,
  // extra..., K) over (n / rows_per_item) x m work items.
  template <class... Extra>
  void cross_block(const char* op, const char* kernel_name, std::size_t rows_per_item, const DeviceMatrix& X,
                   const DeviceMatrix& Z, const Eigen::VectorXd& w, double variance, DeviceMatrix& K, Extra... extra);

  // What one thread's calls use (above); made on the thread's first call, kept until the
  // backend goes (the threads that call it are few: the constructing one and the process's
  // task workers).
  struct Lane {
    cl_command_queue queue = nullptr;
    std::map<std::string, cl_kernel> kernels;
    cl_mem scratch = nullptr;
    std::size_t scratch_size = 0;
    cl_mem weights = nullptr;
    std::size_t weights_size = 0;
    // Host copies of the small writes in flight (enqueue_write): each must live until its
    // write has run, which every blocking call on the (in-order) queue guarantees.
    std::vector<std::vector<double>> staged;
    std::size_t staged_bytes = 0;
  };
  Lane& lane();  // the calling thread's
  // Writes n doubles from host to b without waiting: a small write (<= kStageBytes) goes from
  // a copy kept in the lane, so that the caller's memory may change at once and the host
  // need not wait for the kernels queued before it (each wait on PoCL costs ~50 us); a large
  // one blocks, as a copy would double its memory.
  void enqueue_write(cl_mem b, const double* host, std::size_t n, const char* what);
  // Reads n doubles from b at offset (in doubles) into host, waiting for the queue (counted as
  // a download): the one way this backend reads, so that the staged writes are released.
  void read_blocking(cl_mem b, std::size_t offset, std::size_t n, double* host, const char* what);
  // After a blocking call on the lane's queue: every write queued before it has run.
  static void release_staged(Lane& l);

  int platform_index_ = -1, device_index_ = -1;
  cl_context context_ = nullptr;
  cl_device_id device_ = nullptr;
  Index compute_units_ = 1;  // CL_DEVICE_MAX_COMPUTE_UNITS, asked once (launch geometry)
  cl_program program_ = nullptr;
  std::mutex lanes_mutex_;
  std::map<std::thread::id, std::unique_ptr<Lane>> lanes_;
  FitcTuning fitc_tuning_;
  std::string description_;
  double build_seconds_ = 0;
};

}  // namespace tclvm::compute
