#include "compute/opencl/opencl_backend.h"

#include <clblast.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "compute/checks.h"
#include "compute/devices.h"
#include "compute/embedded_kernels.h"
#include "compute/opencl/fitc_passes.h"
#include "compute/opencl/tuning.h"

namespace tclvm::compute {
namespace {

constexpr std::size_t kLocal = OpenClBackend::kLanes;  // work-group size of tclvm's kernels
constexpr int kQChunk = 4;             // TCLVM_QCHUNK of sqexp.cl
constexpr std::size_t kRows = 8;       // rows per work-item of sqexp.cl (double8)
constexpr std::size_t kMaxGroups = OpenClBackend::kMaxPartials;  // partial sums per reduction
constexpr std::size_t kStageBytes = 1 << 20;      // writes up to this size do not wait (enqueue_write)
constexpr std::size_t kStagedBytesMax = 16 << 20;  // ... nor do they while their copies stay below this
constexpr std::size_t kMaxGemmSlices = 16;   // k-slices of a gemm with a long inner dimension
constexpr std::size_t kGemmSliceFactor = 8;  // ... when k >= 8 max(m, n) per slice

struct ClStorage final : DeviceMatrix::Storage {
  cl_mem mem = nullptr;
  ~ClStorage() override {
    if (mem) clReleaseMemObject(mem);
  }
};

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

using cl::LocalBytes;
using cl::set_args;

void check_clblast(BackendCounters& counts, clblast::StatusCode s, const char* routine) {
  ++counts.launches;
  if (s != clblast::StatusCode::kSuccess)
    throw Error(std::string("compute::") + routine + ": CLBlast failed with status " +
                std::to_string(static_cast<int>(s)));
}

clblast::Transpose to_clblast(Transpose t) {
  return t == Transpose::No ? clblast::Transpose::kNo : clblast::Transpose::kYes;
}

std::string available_devices() {
  const auto list = list_opencl_devices();
  if (list.empty()) return "no OpenCL platform or device exists on this machine";
  std::string s = "available:";
  for (const auto& d : list)
    s += " " + d.spec() + " (" + d.device_name + ", fp64 " + (d.fp64 ? "yes" : "no") + ")";
  return s;
}

}  // namespace

OpenClBackend::OpenClBackend(int platform, int device) {
  const auto platforms = cl::platforms();
  if (platforms.empty())
    throw Error("OpenCL: no OpenCL platform found (no ICD in /etc/OpenCL/vendors?); use --device cpu");
  if (platform < 0) {
    // The first device with double precision.
    for (std::size_t p = 0; p < platforms.size() && !device_; ++p) {
      const auto ds = cl::devices(platforms[p]);
      for (std::size_t d = 0; d < ds.size(); ++d)
        if (cl::has_fp64(ds[d])) {
          platform_index_ = static_cast<int>(p);
          device_index_ = static_cast<int>(d);
          device_ = ds[d];
          break;
        }
    }
    if (!device_)
      throw Error("OpenCL: no device with cl_khr_fp64 (double precision), which tclvm requires; " +
                  available_devices());
  } else {
    const std::string spec = "opencl:" + std::to_string(platform) + ":" + std::to_string(device);
    if (platform >= static_cast<int>(platforms.size()))
      throw Error("OpenCL device '" + spec + "' does not exist (platform " + std::to_string(platform) +
                  " out of range); " + available_devices());
    const auto ds = cl::devices(platforms[platform]);
    if (device < 0 || device >= static_cast<int>(ds.size()))
      throw Error("OpenCL device '" + spec + "' does not exist (device " + std::to_string(device) +
                  " out of range); " + available_devices());
    if (!cl::has_fp64(ds[device]))
      throw Error("OpenCL device '" + spec + "' (" + cl::device_string(ds[device], CL_DEVICE_NAME) +
                  ") lacks cl_khr_fp64 (double precision), which tclvm requires; " + available_devices());
    platform_index_ = platform;
    device_index_ = device;
    device_ = ds[device];
  }

  // The destructor does not run when the constructor throws: release what was made.
  try {
    create_context_and_program();
    const std::string dev_name = cl::device_string(device_, CL_DEVICE_NAME);
    const std::string tuning = apply_tuning(device_, dev_name);
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s: %s (%s), %u compute units, %.1f GiB, %s; %s", name().c_str(),
                  dev_name.c_str(), cl::platform_string(platforms[platform_index_], CL_PLATFORM_NAME).c_str(),
                  cl::device_value<cl_uint>(device_, CL_DEVICE_MAX_COMPUTE_UNITS),
                  cl::device_value<cl_ulong>(device_, CL_DEVICE_GLOBAL_MEM_SIZE) / 1073741824.0,
                  cl::device_string(device_, CL_DEVICE_VERSION).c_str(), tuning.c_str());
    description_ = buf;
  } catch (...) {
    release();
    throw;
  }
}

void OpenClBackend::create_context_and_program() {
  cl_int err = CL_SUCCESS;
  context_ = clCreateContext(nullptr, 1, &device_, nullptr, nullptr, &err);
  cl::check(err, "clCreateContext");
  compute_units_ = cl::device_value<cl_uint>(device_, CL_DEVICE_MAX_COMPUTE_UNITS);
  lane();  // the constructing thread's queue: a device that cannot make one fails here

  // One program from every embedded kernels/*.cl file, in file-name order; #line keeps
  // the compiler log's locations in terms of the original files.
  std::string source;
  for (const auto& [file, text] : embedded_kernel_sources())
    source += "#line 1 \"" + file + "\"\n" + text + "\n";
  const std::string dev_name = cl::device_string(device_, CL_DEVICE_NAME);
  fitc_tuning_ = compute::fitc_tuning(dev_name, cl::device_value<cl_device_type>(device_, CL_DEVICE_TYPE) & CL_DEVICE_TYPE_GPU);
  const std::string options = "-cl-std=CL1.2 -DTCLVM_LANES=" + std::to_string(kLocal) +
                              " -DTCLVM_QCHUNK=" + std::to_string(kQChunk) +
                              " -DTCLVM_FITC_ROWS=" + std::to_string(fitc_tuning_.rows);
  const auto t0 = std::chrono::steady_clock::now();
  program_ = cl::build_program(context_, device_, source, options);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

OpenClBackend::~OpenClBackend() { release(); }

void OpenClBackend::release() {
  for (auto& [id, l] : lanes_) {
    if (l->queue) clFinish(l->queue);
    for (auto& [n, k] : l->kernels) clReleaseKernel(k);
    if (l->scratch) clReleaseMemObject(l->scratch);
    if (l->weights) clReleaseMemObject(l->weights);
    if (l->queue) clReleaseCommandQueue(l->queue);
  }
  lanes_.clear();
  if (program_) clReleaseProgram(program_);
  if (context_) clReleaseContext(context_);
  program_ = nullptr;
  context_ = nullptr;
}

OpenClBackend::Lane& OpenClBackend::lane() {
  std::lock_guard<std::mutex> lock(lanes_mutex_);
  std::unique_ptr<Lane>& l = lanes_[std::this_thread::get_id()];
  if (!l) {
    auto made = std::make_unique<Lane>();
    cl_int err = CL_SUCCESS;
    made->queue = clCreateCommandQueue(context_, device_, 0, &err);
    if (err != CL_SUCCESS) lanes_.erase(std::this_thread::get_id());
    cl::check(err, "clCreateCommandQueue");
    l = std::move(made);
  }
  return *l;
}

std::string OpenClBackend::name() const {
  return "opencl:" + std::to_string(platform_index_) + ":" + std::to_string(device_index_);
}

cl_kernel OpenClBackend::kernel(const char* n) {
  Lane& l = lane();
  auto it = l.kernels.find(n);
  if (it != l.kernels.end()) return it->second;
  cl_int err = CL_SUCCESS;
  cl_kernel k = clCreateKernel(program_, n, &err);
  cl::check(err, (std::string("clCreateKernel ") + n).c_str());
  l.kernels[n] = k;
  return k;
}

void OpenClBackend::launch(cl_kernel k, std::size_t dims, const std::size_t* global,
                           const std::size_t* local) {
  for (std::size_t d = 0; d < dims; ++d)
    if (global[d] == 0) return;  // an empty matrix: nothing to do
  ++counts_.launches;
  cl::check(clEnqueueNDRangeKernel(lane().queue, k, static_cast<cl_uint>(dims), nullptr, global, local, 0,
                                   nullptr, nullptr),
            "clEnqueueNDRangeKernel");
}

void OpenClBackend::launch_1d(cl_kernel k, Index items) {
  const std::size_t g = round_up(items, kLocal);
  launch(k, 1, &g, &kLocal);
}

cl_mem OpenClBackend::scratch(std::size_t doubles) {
  Lane& l = lane();
  if (doubles > l.scratch_size) {
    if (l.scratch) {
      clFinish(l.queue);
      clReleaseMemObject(l.scratch);
      l.scratch = nullptr;
      l.scratch_size = 0;
    }
    cl_int err = CL_SUCCESS;
    const std::size_t size = std::max<std::size_t>(doubles, 1024);
    l.scratch = clCreateBuffer(context_, CL_MEM_READ_WRITE, size * sizeof(double), nullptr, &err);
    ++counts_.allocations;
    cl::check(err, "clCreateBuffer (scratch)");
    l.scratch_size = size;
  }
  return l.scratch;
}

cl_mem OpenClBackend::weights(const Eigen::VectorXd& w) {
  Lane& l = lane();
  const std::size_t n = static_cast<std::size_t>(std::max<Index>(1, w.size()));
  if (n > l.weights_size) {  // made once (per larger q), then rewritten: no buffer per call
    if (l.weights) {
      clFinish(l.queue);
      clReleaseMemObject(l.weights);
      l.weights = nullptr;
      l.weights_size = 0;
    }
    cl_int err = CL_SUCCESS;
    l.weights = clCreateBuffer(context_, CL_MEM_READ_ONLY, n * sizeof(double), nullptr, &err);
    cl::check(err, "clCreateBuffer (weights)");
    ++counts_.allocations;
    l.weights_size = n;
  }
  if (w.size() > 0) {
    // The in-order queue runs it after the kernels already queued that read the previous
    // weights (w itself is copied: it is the caller's temporary).
    enqueue_write(l.weights, w.data(), static_cast<std::size_t>(w.size()), "clEnqueueWriteBuffer (weights)");
    ++counts_.uploads;
    counts_.bytes_up += static_cast<long>(w.size() * sizeof(double));
  }
  return l.weights;
}

Index OpenClBackend::compute_units() const { return compute_units_; }

std::unique_ptr<FitcPasses> OpenClBackend::make_fitc_passes(const Eigen::MatrixXd& Y, Index M, Index q) {
  if (!fitc_tuning_.fused || q < 1 || q > 8) return nullptr;  // 8: TCLVM_FITC_QMAX
  return std::make_unique<OpenClFitcPasses>(*this, Y, M, q, fitc_tuning_);
}

cl_mem OpenClBackend::buffer(const DeviceMatrix& m, const char* op, const char* arg) const {
  require_on(this, op, arg, m);
  return static_cast<ClStorage*>(m.storage())->mem;
}

void OpenClBackend::finish() {
  Lane& l = lane();
  cl::check(clFinish(l.queue), "clFinish");
  release_staged(l);
}

// ---- memory --------------------------------------------------------------------------

DeviceMatrix OpenClBackend::allocate(Index rows, Index cols) {
  if (rows < 0 || cols < 0) shape_error("allocate", "negative shape " + shape_str(rows, cols));
  auto s = std::make_shared<ClStorage>();
  cl_int err = CL_SUCCESS;
  const std::size_t n = static_cast<std::size_t>(std::max<Index>(1, rows * cols));
  s->mem = clCreateBuffer(context_, CL_MEM_READ_WRITE, n * sizeof(double), nullptr, &err);
  ++counts_.allocations;
  if (err != CL_SUCCESS)
    throw Error("compute::allocate: cannot allocate " + shape_str(rows, cols) + " doubles on " +
                name() + ": " + cl::error_name(err));
  // Zeros rather than stale memory: a NaN left over cannot leak through a beta = 0 product.
  const double zero = 0;
  cl::check(clEnqueueFillBuffer(lane().queue, s->mem, &zero, sizeof zero, 0, n * sizeof(double), 0, nullptr, nullptr),
            "clEnqueueFillBuffer");
  return DeviceMatrix(this, rows, cols, std::move(s));
}

DeviceMatrix OpenClBackend::upload(const Eigen::Ref<const Eigen::MatrixXd>& host) {
  // Not allocate(): its zero fill would be a wasted pass over memory the write replaces.
  auto s = std::make_shared<ClStorage>();
  cl_int err = CL_SUCCESS;
  const std::size_t n = static_cast<std::size_t>(std::max<Index>(1, host.size()));
  s->mem = clCreateBuffer(context_, CL_MEM_READ_WRITE, n * sizeof(double), nullptr, &err);
  ++counts_.allocations;
  if (err != CL_SUCCESS)
    throw Error("compute::upload: cannot allocate " + shape_str(host.rows(), host.cols()) + " doubles on " +
                name() + ": " + cl::error_name(err));
  DeviceMatrix m(this, host.rows(), host.cols(), std::move(s));
  write(host, m);
  return m;
}

void OpenClBackend::write(const Eigen::Ref<const Eigen::MatrixXd>& host, DeviceMatrix& m) {
  cl_mem b = buffer(m, "write", "m");
  if (host.rows() != m.rows() || host.cols() != m.cols())
    shape_error("write", "host matrix is " + shape_str(host.rows(), host.cols()) +
                             ", device matrix m is " + shape_str(m));
  if (m.size() == 0) return;
  ++counts_.uploads;
  counts_.bytes_up += static_cast<long>(m.size() * sizeof(double));
  if (host.outerStride() == host.rows()) {
    enqueue_write(b, host.data(), static_cast<std::size_t>(m.size()), "clEnqueueWriteBuffer");
  } else {  // a block of a larger matrix: make it contiguous first
    const Eigen::MatrixXd packed = host;
    enqueue_write(b, packed.data(), static_cast<std::size_t>(m.size()), "clEnqueueWriteBuffer");
  }
}

void OpenClBackend::enqueue_write(cl_mem b, const double* host, std::size_t n, const char* what) {
  Lane& l = lane();
  const std::size_t bytes = n * sizeof(double);
  if (bytes > kStageBytes) {
    cl::check(clEnqueueWriteBuffer(l.queue, b, CL_TRUE, 0, bytes, host, 0, nullptr, nullptr), what);
    release_staged(l);
    return;
  }
  if (l.staged_bytes + bytes > kStagedBytesMax) {  // many writes and no wait between: wait once
    cl::check(clFinish(l.queue), "clFinish");
    release_staged(l);
  }
  l.staged.emplace_back(host, host + n);
  l.staged_bytes += bytes;
  cl::check(clEnqueueWriteBuffer(l.queue, b, CL_FALSE, 0, bytes, l.staged.back().data(), 0, nullptr, nullptr), what);
}

void OpenClBackend::release_staged(Lane& l) {
  l.staged.clear();
  l.staged_bytes = 0;
}

void OpenClBackend::download(const DeviceMatrix& m, Eigen::MatrixXd& host) {
  cl_mem b = buffer(m, "download", "m");
  host.resize(m.rows(), m.cols());
  if (m.size() == 0) return;
  read_blocking(b, 0, static_cast<std::size_t>(m.size()), host.data(), "clEnqueueReadBuffer");
}

void OpenClBackend::read_blocking(cl_mem b, std::size_t offset, std::size_t n, double* host, const char* what) {
  ++counts_.downloads;
  counts_.bytes_down += static_cast<long>(n * sizeof(double));
  Lane& l = lane();
  cl::check(clEnqueueReadBuffer(l.queue, b, CL_TRUE, offset * sizeof(double), n * sizeof(double), host, 0, nullptr,
                                nullptr),
            what);
  release_staged(l);
}

void OpenClBackend::copy(const DeviceMatrix& src, DeviceMatrix& dst) {
  cl_mem s = buffer(src, "copy", "src"), d = buffer(dst, "copy", "dst");
  require_same_shape("copy", "src", src, "dst", dst);
  if (src.size() == 0 || s == d) return;
  cl::check(clEnqueueCopyBuffer(lane().queue, s, d, 0, 0, src.size() * sizeof(double), 0, nullptr, nullptr),
            "clEnqueueCopyBuffer");
}

void OpenClBackend::fill(double value, DeviceMatrix& m) {
  cl_mem b = buffer(m, "fill", "m");
  if (m.size() == 0) return;
  cl::check(clEnqueueFillBuffer(lane().queue, b, &value, sizeof value, 0, m.size() * sizeof(double), 0, nullptr,
                                nullptr),
            "clEnqueueFillBuffer");
}

// ---- dense linear algebra (CLBlast) ---------------------------------------------------

void OpenClBackend::gemm(Transpose ta, Transpose tb, double alpha, const DeviceMatrix& A,
                         const DeviceMatrix& B, double beta, DeviceMatrix& C) {
  cl_mem a = buffer(A, "gemm", "A"), b = buffer(B, "gemm", "B"), c = buffer(C, "gemm", "C");
  check_gemm("gemm", ta, tb, A, B, C);
  const std::size_t m = C.rows(), n = C.cols(), k = op_cols(ta, A);
  if (m == 0 || n == 0) return;
  if (k == 0) {  // an empty product: C = beta C
    if (beta == 0) fill(0, C); else scale(beta, C);
    return;
  }
  // A long inner dimension with a small output (FITC's K_uf K_fu: M x M from M x N, N >> M)
  // gives CLBlast only a few work-groups. Split k into slices computed as one strided
  // batch into a scratch stack of partial products, then add the slices with a gemv.
  const std::size_t slices = std::min<std::size_t>(kMaxGemmSlices, k / (kGemmSliceFactor * std::max(m, n)));
  if (slices >= 2) {
    const std::size_t kp = k / slices, rest = k - slices * kp;
    // Slice s of op(A) (m x kp) starts kp columns of op(A) further on; likewise for op(B).
    const std::size_t a_stride = ta == Transpose::No ? kp * A.rows() : kp;
    const std::size_t b_stride = tb == Transpose::No ? kp : kp * B.rows();
    cl_int err = CL_SUCCESS;
    cl_mem stack = clCreateBuffer(context_, CL_MEM_READ_WRITE, sizeof(double) * m * n * slices, nullptr, &err);
    ++counts_.allocations;
    cl::check(err, "clCreateBuffer (gemm slices)");
    struct Release {
      cl_mem mem;
      ~Release() { clReleaseMemObject(mem); }
    } release{stack};
    check_clblast(counts_, clblast::GemmStridedBatched<double>(clblast::Layout::kColMajor, to_clblast(ta), to_clblast(tb), m,
                                                      n, kp, alpha, a, 0, A.rows(), a_stride, b, 0, B.rows(),
                                                      b_stride, 0.0, stack, 0, m, m * n, slices, &lane().queue, nullptr),
                  "gemm (sliced)");
    // C = beta C + [slice_0 ... slice_{S-1}] 1, the stack seen as an (m n) x S matrix.
    // CLBlast's gemv reads y even when beta = 0 (NaN * 0 = NaN): clear it first.
    if (beta == 0) fill(0, C);
    cl_mem ones = scratch(slices);
    const double one = 1;
    cl::check(clEnqueueFillBuffer(lane().queue, ones, &one, sizeof one, 0, slices * sizeof(double), 0, nullptr, nullptr),
              "clEnqueueFillBuffer");
    check_clblast(counts_, clblast::Gemv<double>(clblast::Layout::kColMajor, clblast::Transpose::kNo, m * n, slices, 1.0,
                                        stack, 0, m * n, ones, 0, 1, beta, c, 0, 1, &lane().queue, nullptr),
                  "gemm (slice sum)");
    if (rest > 0) {  // the last k - slices kp terms
      const std::size_t a_off = slices * a_stride, b_off = slices * b_stride;
      check_clblast(counts_, clblast::Gemm<double>(clblast::Layout::kColMajor, to_clblast(ta), to_clblast(tb), m, n, rest,
                                          alpha, a, a_off, A.rows(), b, b_off, B.rows(), 1.0, c, 0, C.rows(),
                                          &lane().queue, nullptr),
                    "gemm (slice rest)");
    }
    clFinish(lane().queue);  // the stack is released on return
    return;
  }
  check_clblast(counts_, clblast::Gemm<double>(clblast::Layout::kColMajor, to_clblast(ta), to_clblast(tb), m, n, k,
                                      alpha, a, 0, A.rows(), b, 0, B.rows(), beta, c, 0, C.rows(), &lane().queue,
                                      nullptr),
                "gemm");
}

void OpenClBackend::syrk(Transpose t, double alpha, const DeviceMatrix& A, double beta,
                         DeviceMatrix& C) {
  cl_mem a = buffer(A, "syrk", "A"), c = buffer(C, "syrk", "C");
  const std::size_t n = op_rows(t, A), k = op_cols(t, A);
  require_shape("syrk", "C", C, n, n);
  if (n == 0) return;
  if (k == 0) {
    if (beta == 0) fill(0, C); else scale(beta, C);
    return;
  }
  check_clblast(counts_, clblast::Syrk<double>(clblast::Layout::kColMajor, clblast::Triangle::kLower, to_clblast(t), n,
                                      k, alpha, a, 0, A.rows(), beta, c, 0, n, &lane().queue, nullptr),
                "syrk");
  // CLBlast writes the lower triangle only; the interface promises both.
  cl_kernel kr = kernel("tclvm_mirror_lower");
  set_args(kr, static_cast<cl_long>(n), c);
  const std::size_t global[2] = {round_up(n, kLocal), n}, local[2] = {kLocal, 1};
  launch(kr, 2, global, local);
}

void OpenClBackend::gemv(Transpose t, double alpha, const DeviceMatrix& A, const DeviceMatrix& x,
                         double beta, DeviceMatrix& y) {
  cl_mem a = buffer(A, "gemv", "A"), xb = buffer(x, "gemv", "x"), yb = buffer(y, "gemv", "y");
  require_vector("gemv", "x", x, op_cols(t, A));
  require_vector("gemv", "y", y, op_rows(t, A));
  if (y.size() == 0) return;
  if (x.size() == 0) {
    if (beta == 0) fill(0, y); else scale(beta, y);
    return;
  }
  if (beta == 0) fill(0, y);  // CLBlast's gemv reads y even when beta = 0 (NaN * 0 = NaN)
  check_clblast(counts_, clblast::Gemv<double>(clblast::Layout::kColMajor, to_clblast(t), A.rows(), A.cols(), alpha, a,
                                      0, A.rows(), xb, 0, 1, beta, yb, 0, 1, &lane().queue, nullptr),
                "gemv");
}

void OpenClBackend::trsm_lower(Transpose t, const DeviceMatrix& L, DeviceMatrix& B) {
  cl_mem l = buffer(L, "trsm_lower", "L"), b = buffer(B, "trsm_lower", "B");
  if (L.rows() != L.cols()) shape_error("trsm_lower", "L is " + shape_str(L) + ", not square");
  if (B.rows() != L.rows())
    shape_error("trsm_lower", "B is " + shape_str(B) + ", expected " + std::to_string(L.rows()) +
                                  " rows (L is " + shape_str(L) + ")");
  if (B.size() == 0) return;
  check_clblast(counts_, clblast::Trsm<double>(clblast::Layout::kColMajor, clblast::Side::kLeft, clblast::Triangle::kLower,
                                      to_clblast(t), clblast::Diagonal::kNonUnit, B.rows(), B.cols(), 1.0, l, 0,
                                      L.rows(), b, 0, B.rows(), &lane().queue, nullptr),
                "trsm_lower");
}

// ---- element-wise and reductions ---------------------------------------------------

void OpenClBackend::axpy(double alpha, const DeviceMatrix& X, DeviceMatrix& Y) {
  cl_mem x = buffer(X, "axpy", "X"), y = buffer(Y, "axpy", "Y");
  require_same_shape("axpy", "X", X, "Y", Y);
  cl_kernel k = kernel("tclvm_axpy");
  set_args(k, static_cast<cl_long>(X.size()), alpha, x, y);
  launch_1d(k, X.size());
}

void OpenClBackend::scale(double alpha, DeviceMatrix& X) {
  cl_mem x = buffer(X, "scale", "X");
  cl_kernel k = kernel("tclvm_scale");
  set_args(k, static_cast<cl_long>(X.size()), alpha, x);
  launch_1d(k, X.size());
}

void OpenClBackend::hadamard(const DeviceMatrix& A, DeviceMatrix& B) {
  cl_mem a = buffer(A, "hadamard", "A"), b = buffer(B, "hadamard", "B");
  require_same_shape("hadamard", "A", A, "B", B);
  cl_kernel k = kernel("tclvm_hadamard");
  set_args(k, static_cast<cl_long>(A.size()), a, b);
  launch_1d(k, A.size());
}

void OpenClBackend::scale_columns(const DeviceMatrix& v, DeviceMatrix& A) {
  scale_by(v, A.cols(), A, "scale_columns", "tclvm_scale_columns");
}

void OpenClBackend::scale_rows(const DeviceMatrix& v, DeviceMatrix& A) {
  scale_by(v, A.rows(), A, "scale_rows", "tclvm_scale_rows");
}

void OpenClBackend::scale_by(const DeviceMatrix& v, Index length, DeviceMatrix& A, const char* op,
                             const char* kernel_name) {
  cl_mem vb = buffer(v, op, "v"), a = buffer(A, op, "A");
  require_vector(op, "v", v, length);
  cl_kernel k = kernel(kernel_name);
  set_args(k, static_cast<cl_long>(A.rows()), static_cast<cl_long>(A.cols()), vb, a);
  launch_1d(k, A.size());
}

void OpenClBackend::column_dots(const DeviceMatrix& A, const DeviceMatrix& B, DeviceMatrix& out) {
  cl_mem a = buffer(A, "column_dots", "A"), b = buffer(B, "column_dots", "B"),
         o = buffer(out, "column_dots", "out");
  require_same_shape("column_dots", "A", A, "B", B);
  require_vector("column_dots", "out", out, A.cols());
  cl_kernel k = kernel("tclvm_column_dots");
  set_args(k, static_cast<cl_long>(A.rows()), a, b, o, LocalBytes{kLocal * sizeof(double)});
  const std::size_t global[2] = {kLocal, static_cast<std::size_t>(A.cols())}, local[2] = {kLocal, 1};
  launch(k, 2, global, local);
}

std::size_t OpenClBackend::partials_of(const ReduceJob& j) {
  const std::size_t most = j.max_groups ? j.max_groups : kMaxGroups;
  return j.count == 0 ? 0 : std::min(most, (static_cast<std::size_t>(j.count) + kLocal - 1) / kLocal);
}

std::size_t OpenClBackend::enqueue_reduce(const ReduceJob& j, cl_mem out, std::size_t first) {
  const std::size_t groups = partials_of(j);
  if (groups == 0) return 0;
  cl_kernel k = kernel("tclvm_reduce");
  set_args(k, static_cast<cl_long>(j.count), static_cast<cl_long>(j.stride), static_cast<cl_int>(j.mode), j.A, j.B,
           out, static_cast<cl_long>(first), static_cast<cl_int>(groups));
  // The partials' split is `groups` (it decides the bits); one work-item forms a partial
  // (kernels/reduce.cl), in one work-group per compute unit.
  const std::size_t units = std::max<Index>(1, compute_units());
  const std::size_t local = (groups + units - 1) / units, global = local * units;
  launch(k, 1, &global, &local);
  return groups;
}

double OpenClBackend::add_partials(const double* partials, std::size_t n) {
  double s = 0;
  for (std::size_t p = 0; p < n; ++p) s += partials[p];
  return s;
}

std::size_t OpenClBackend::enqueue_sum(const DeviceMatrix& A, cl_mem out, std::size_t first) {
  cl_mem a = buffer(A, "sum", "A");
  return enqueue_reduce({static_cast<long>(A.size()), 1, 0, a, a}, out, first);
}

double OpenClBackend::sum(const DeviceMatrix& A) {
  cl_mem a = buffer(A, "sum", "A");
  return reduce(A.size(), 1, 0, a, a);
}

double OpenClBackend::dot(const DeviceMatrix& A, const DeviceMatrix& B) {
  cl_mem a = buffer(A, "dot", "A"), b = buffer(B, "dot", "B");
  require_same_shape("dot", "A", A, "B", B);
  return reduce(A.size(), 1, 1, a, b);
}

double OpenClBackend::trace(const DeviceMatrix& A) {
  cl_mem a = buffer(A, "trace", "A");
  if (A.rows() != A.cols()) shape_error("trace", "A is " + shape_str(A) + ", not square");
  return reduce(A.rows(), A.rows() + 1, 0, a, a);
}

// Reductions queued with their read and not waited for; their sums when the read is done.
// Answered before any later download, the host waits for this read: that counts as a
// download; answered after one (which the in-order queue ran it before), it is free. The
// rule, not the event's state at the time, decides, so the counts do not depend on timing.
class OpenClBackend::QueuedSums {
 public:
  QueuedSums(std::vector<std::size_t> partials, BackendCounters& counts) : partials_(std::move(partials)), counts_(counts) {
    std::size_t total = 0;
    for (const std::size_t n : partials_) total += n;
    host_.resize(total);
  }
  ~QueuedSums() {
    if (read_) {  // the device must not write into host_ after it is freed
      clWaitForEvents(1, &read_);
      clReleaseEvent(read_);
    }
  }
  QueuedSums(const QueuedSums&) = delete;
  QueuedSums& operator=(const QueuedSums&) = delete;
  // After the read is queued: the downloads so far.
  void queued() { downloads_before_ = counts_.downloads.load(); }
  cl_event* event() { return &read_; }
  double* host() { return host_.data(); }
  std::size_t total() const { return host_.size(); }
  // Job i's sum, its partials added as reduce() adds them (the same bits).
  std::vector<double> sums() {
    if (read_) {
      if (counts_.downloads.load() == downloads_before_) ++counts_.downloads;
      const cl_int err = clWaitForEvents(1, &read_);
      clReleaseEvent(read_);
      read_ = nullptr;
      cl::check(err, "clWaitForEvents (queued sums)");
    }
    std::vector<double> r;
    std::size_t first = 0;
    for (const std::size_t n : partials_) {
      r.push_back(add_partials(host_.data() + first, n));
      first += n;
    }
    return r;
  }

 private:
  std::vector<std::size_t> partials_;
  std::vector<double> host_;
  BackendCounters& counts_;
  long downloads_before_ = 0;
  cl_event read_ = nullptr;
};

std::unique_ptr<OpenClBackend::QueuedSums> OpenClBackend::reduce_later(const std::vector<ReduceJob>& jobs) {
  std::vector<std::size_t> partials;
  for (const ReduceJob& j : jobs) partials.push_back(partials_of(j));
  auto q = std::make_unique<QueuedSums>(partials, counts_);
  if (q->total() == 0) return q;
  // The lane's scratch buffer: the queue runs in order, so a later kernel that writes it runs
  // after this read, and a scratch() that replaces it finishes the queue first.
  cl_mem partial = scratch(q->total());
  std::size_t first = 0;
  for (const ReduceJob& j : jobs) first += enqueue_reduce(j, partial, first);
  counts_.bytes_down += static_cast<long>(q->total() * sizeof(double));  // a read, but no wait
  cl::check(clEnqueueReadBuffer(lane().queue, partial, CL_FALSE, 0, q->total() * sizeof(double), q->host(), 0,
                                nullptr, q->event()),
            "clEnqueueReadBuffer (queued sums)");
  q->queued();
  return q;
}

std::vector<double> OpenClBackend::reduce(const std::vector<ReduceJob>& jobs) {
  // The queued path answered at once: one wait (a download), after which every write
  // queued before it has run, so the staged copies can go (as after read_blocking).
  const auto q = reduce_later(jobs);
  const bool waits = q->total() > 0;
  std::vector<double> sums = q->sums();
  if (waits) release_staged(lane());
  return sums;
}

namespace {
class OpenClPendingReductions final : public Backend::PendingReductions {
 public:
  OpenClPendingReductions(std::unique_ptr<OpenClBackend::QueuedSums> q, bool sum, bool trace)
      : q_(std::move(q)), sum_(sum), trace_(trace) {}
  std::pair<std::optional<double>, std::optional<double>> answer() override {
    const std::vector<double> v = q_->sums();
    std::pair<std::optional<double>, std::optional<double>> r;
    if (sum_) r.first = v[0];
    if (trace_) r.second = v[sum_ ? 1 : 0];
    return r;
  }

 private:
  std::unique_ptr<OpenClBackend::QueuedSums> q_;
  bool sum_, trace_;
};

// The non-finite counts of each matrix: finite where the count is 0.
class OpenClFiniteCheck final : public Backend::FiniteCheck {
 public:
  explicit OpenClFiniteCheck(std::unique_ptr<OpenClBackend::QueuedSums> q) : q_(std::move(q)) {}
  std::vector<bool> answer() override {
    std::vector<bool> r;
    for (const double count : q_->sums()) r.push_back(count == 0);
    return r;
  }

 private:
  std::unique_ptr<OpenClBackend::QueuedSums> q_;
};
}  // namespace

std::unique_ptr<Backend::PendingReductions> OpenClBackend::sum_and_trace_later(const DeviceMatrix& A, bool sum,
                                                                              bool trace) {
  cl_mem a = buffer(A, "sum_and_trace", "A");
  if (A.rows() != A.cols()) shape_error("sum_and_trace", "A is " + shape_str(A) + ", not square");
  const long n = A.rows();
  std::vector<ReduceJob> jobs;
  if (sum) jobs.push_back({n * n, 1, 0, a, a});  // sum()'s job
  if (trace) jobs.push_back({n, n + 1, 0, a, a});  // trace()'s
  return std::make_unique<OpenClPendingReductions>(reduce_later(jobs), sum, trace);
}

bool OpenClBackend::all_finite(const DeviceMatrix& A) { return all_finite_each({&A})[0]; }

std::vector<bool> OpenClBackend::all_finite_each(const std::vector<const DeviceMatrix*>& As) {
  return all_finite_each_later(As)->answer();
}

std::unique_ptr<Backend::FiniteCheck> OpenClBackend::all_finite_each_later(const std::vector<const DeviceMatrix*>& As) {
  std::vector<ReduceJob> jobs;
  for (const DeviceMatrix* A : As) {
    cl_mem a = buffer(*A, "all_finite", "A");
    // A count of non-finite entries is exact in any split: one partial per compute unit.
    jobs.push_back({static_cast<long>(A->size()), 1, 2, a, a, static_cast<std::size_t>(compute_units())});
  }
  return std::make_unique<OpenClFiniteCheck>(reduce_later(jobs));
}

void OpenClBackend::add_diagonal(double alpha, DeviceMatrix& A) {
  cl_mem a = buffer(A, "add_diagonal", "A");
  if (A.rows() != A.cols()) shape_error("add_diagonal", "A is " + shape_str(A) + ", not square");
  cl_kernel k = kernel("tclvm_add_diagonal");
  set_args(k, static_cast<cl_long>(A.rows()), alpha, a);
  launch_1d(k, A.rows());
}

// ---- covariance primitives ------------------------------------------------------------

template <class... Extra>
void OpenClBackend::cross_block(const char* op, const char* kernel_name, std::size_t rows_per_item,
                                const DeviceMatrix& X, const DeviceMatrix& Z, const Eigen::VectorXd& w,
                                double variance, DeviceMatrix& K, Extra... extra) {
  cl_mem x = buffer(X, op, "X"), z = buffer(Z, op, "Z"), kb = buffer(K, op, "K");
  check_cross(op, X, Z, w, variance, K);
  if (K.size() == 0) return;
  cl_mem wb = weights(w);
  cl_kernel k = kernel(kernel_name);
  set_args(k, static_cast<cl_long>(X.rows()), static_cast<cl_long>(Z.rows()), static_cast<cl_int>(X.cols()), x,
           z, wb, variance, extra..., kb);
  const std::size_t items = (X.rows() + rows_per_item - 1) / rows_per_item;
  const std::size_t global[2] = {round_up(items, kLocal), static_cast<std::size_t>(Z.rows())},
                    local[2] = {kLocal, 1};
  launch(k, 2, global, local);
}

void OpenClBackend::sqexp_cross(const DeviceMatrix& X, const DeviceMatrix& Z,
                                const Eigen::VectorXd& w, double variance, DeviceMatrix& K) {
  cross_block("sqexp_cross", "tclvm_sqexp_cross", kRows, X, Z, w, variance, K);
}

void OpenClBackend::sqexp_contract(const DeviceMatrix& X, const DeviceMatrix& Z,
                                   const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                   DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw,
                                   double* dvariance) {
  cl_mem x = buffer(X, "sqexp_contract", "X"), z = buffer(Z, "sqexp_contract", "Z"),
         g = buffer(G, "sqexp_contract", "G");
  check_contract("sqexp_contract", X, Z, w, variance, G, dX, dZ, dw);
  const long n = X.rows(), m = Z.rows();
  const int q = static_cast<int>(X.cols());
  cl_mem dx = dX ? buffer(*dX, "sqexp_contract", "dX") : nullptr;
  cl_mem dz = dZ ? buffer(*dZ, "sqexp_contract", "dZ") : nullptr;
  if (n == 0 || m == 0) return;
  cl_mem wb = weights(w);

  // dX: one work-item per row, private sums over j.
  if (dX) {
    cl_kernel k = kernel("tclvm_sqexp_contract_dx");
    // Work-groups of up to kLocal, at least one per compute unit when there are fewer items
    // (K_uu's 100 rows are 13 items: one work-group would leave the other cores idle).
    const std::size_t items = (n + kRows - 1) / kRows, units = std::max<Index>(1, compute_units());
    const std::size_t local = std::min(kLocal, (items + units - 1) / units), global = round_up(items, local);
    for (int d0 = 0; d0 < q; d0 += kQChunk) {
      const cl_int dc = std::min(kQChunk, q - d0);
      set_args(k, static_cast<cl_long>(n), static_cast<cl_long>(m), static_cast<cl_int>(q),
               static_cast<cl_int>(d0), dc, x, z, wb, variance, g, dx);
      launch(k, 1, &global, &local);
    }
  }
  if (!dZ && !dw && !dvariance) return;

  // dZ, dw, dvariance: work-group partial sums over i, then a second pass over the groups.
  const std::size_t B =
      std::clamp<std::size_t>((static_cast<std::size_t>(n) + 8 * kRows * kLocal - 1) / (8 * kRows * kLocal), 1, kMaxGroups);
  cl_kernel kp = kernel("tclvm_sqexp_contract_partial");
  cl_kernel kz = kernel("tclvm_sqexp_contract_dz");
  std::vector<double> host;
  for (int d0 = 0; d0 < q; d0 += kQChunk) {
    const int dc = std::min(kQChunk, q - d0);
    const std::size_t nv = 2 * dc + 1, block = static_cast<std::size_t>(m) * B;
    cl_mem partial = scratch(nv * block);
    set_args(kp, static_cast<cl_long>(n), static_cast<cl_long>(m), static_cast<cl_int>(q), static_cast<cl_int>(d0),
             static_cast<cl_int>(dc), x, z, wb, variance, g, partial);
    // One work-item per partial (b, j) (kernels/sqexp.cl), the m of each b in about one
    // work-group per compute unit (at most kLocal work-items, a size every device takes).
    const std::size_t units = std::max<Index>(1, compute_units()),
                      per_group = std::min(kLocal, (static_cast<std::size_t>(m) + units - 1) / units);
    const std::size_t global[2] = {B, round_up(static_cast<std::size_t>(m), per_group)}, local[2] = {1, per_group};
    launch(kp, 2, global, local);
    if (dZ) {
      set_args(kz, static_cast<cl_long>(m), static_cast<cl_long>(B), static_cast<cl_int>(d0), partial, wb, dz);
      const std::size_t gz[2] = {round_up(m, kLocal), static_cast<std::size_t>(dc)}, lz[2] = {kLocal, 1};
      launch(kz, 2, gz, lz);
    }
    if (dw || (dvariance && d0 == 0)) {
      // The w and variance partial sums (dc + 1 blocks of m B) are few: add them on the host.
      host.resize((dc + 1) * block);
      read_blocking(partial, dc * block, host.size(), host.data(), "clEnqueueReadBuffer (partial sums)");
      for (int c = 0; c < dc && dw; ++c) {
        double s = 0;
        for (std::size_t k = 0; k < block; ++k) s += host[c * block + k];
        (*dw)[d0 + c] += -0.5 * s;
      }
      if (dvariance && d0 == 0) {
        double s = 0;
        for (std::size_t k = 0; k < block; ++k) s += host[dc * block + k];
        *dvariance += s / variance;
      }
    }
  }
}

// ---- stationary profiles other than the squared exponential (kernels/stationary.cl) ----

void OpenClBackend::profile_cross(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                                  const Eigen::VectorXd& w, double variance, DeviceMatrix& K) {
  cross_block("stationary_cross", "tclvm_profile_cross", 1, X, Z, w, variance, K, static_cast<cl_int>(p.kind),
              p.alpha);
}

// T = G .* dK/dr2 on the device, then the row and column sums of T times the differences;
// the sums over all (i, j) (variance, alpha, w) are backend reductions or a q x m download.
void OpenClBackend::profile_contract(const Profile& p, const DeviceMatrix& X, const DeviceMatrix& Z,
                                     const Eigen::VectorXd& w, double variance, const DeviceMatrix& G,
                                     DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::VectorXd* dw, double* dvariance,
                                     double* dalpha) {
  const char* op = "stationary_contract";
  cl_mem x = buffer(X, op, "X"), z = buffer(Z, op, "Z"), g = buffer(G, op, "G");
  check_contract(op, X, Z, w, variance, G, dX, dZ, dw);
  const Index n = X.rows(), m = Z.rows(), q = X.cols();
  if (n == 0 || m == 0) return;
  cl_mem wb = weights(w);
  DeviceMatrix T = allocate(n, m), GF = allocate(n, m), GA = allocate(n, m);
  cl_kernel ks = kernel("tclvm_profile_slope");
  set_args(ks, static_cast<cl_long>(n), static_cast<cl_long>(m), static_cast<cl_int>(q), x, z, wb, variance,
           static_cast<cl_int>(p.kind), p.alpha, g, buffer(T, op, "T"), buffer(GF, op, "GF"), buffer(GA, op, "GA"));
  const std::size_t global[2] = {round_up(n, kLocal), static_cast<std::size_t>(m)}, local[2] = {kLocal, 1};
  launch(ks, 2, global, local);
  if (dvariance) *dvariance += sum(GF);
  if (dalpha) *dalpha += sum(GA);
  const DeviceMatrix two_w = upload(Eigen::MatrixXd(2 * w));  // q x 1
  if (dX) {
    // dX(i, d) += 2 w[d] P(i, d).
    DeviceMatrix P = allocate(n, q);
    cl_kernel kr = kernel("tclvm_profile_rows");
    set_args(kr, static_cast<cl_long>(n), static_cast<cl_long>(m), x, z, buffer(T, op, "T"), buffer(P, op, "P"));
    const std::size_t gr[2] = {round_up(n, kLocal), static_cast<std::size_t>(q)};
    launch(kr, 2, gr, local);
    scale_columns(two_w, P);
    axpy(1, P, *dX);
  }
  if (dZ || dw) {
    DeviceMatrix P1 = allocate(m, q), P2 = allocate(m, q);
    cl_kernel kc = kernel("tclvm_profile_columns");
    set_args(kc, static_cast<cl_long>(n), static_cast<cl_long>(m), x, z, buffer(T, op, "T"), buffer(P1, op, "P1"),
             buffer(P2, op, "P2"));
    const std::size_t gc[2] = {round_up(m, kLocal), static_cast<std::size_t>(q)};
    launch(kc, 2, gc, local);
    if (dZ) {
      scale_columns(two_w, P1);
      axpy(-1, P1, *dZ);
    }
    if (dw) {
      Eigen::MatrixXd p2;
      download(P2, p2);
      *dw += p2.colwise().sum().transpose();
    }
  }
}

}  // namespace tclvm::compute
