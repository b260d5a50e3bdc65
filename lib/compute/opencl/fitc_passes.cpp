#include "compute/opencl/fitc_passes.h"

#include <algorithm>
#include <cmath>

#include "compute/opencl/opencl_backend.h"
#include "util/error.h"

namespace tclvm::compute {
namespace {

constexpr Index kQMax = 8;  // TCLVM_FITC_QMAX of fitc_common.cl
Index round8(Index n) { return (n + 7) / 8 * 8; }

// A column-major m x n matrix (or an expression of one: no temporary) into the top-left of a
// padded column-major block. The padding is zero from the host buffer's construction and
// never written, so the kernels read 4-row blocks past M without bounds checks.
template <class Derived>
void pack(const Eigen::MatrixBase<Derived>& A, Index ld, double* out) {
  for (Index j = 0; j < A.cols(); ++j)
    for (Index i = 0; i < A.rows(); ++i) out[i + j * ld] = A(i, j);
}

// The kernels' row-major M x LP partial, upper 8-column blocks filled, as a symmetric M x M.
Eigen::MatrixXd symmetric_from_rows(const double* rows, Index M, Index LP) {
  const Eigen::Map<const Eigen::MatrixXd> t(rows, LP, M);  // (l, j) = row j, column l
  Eigen::MatrixXd S(M, M);
  S.triangularView<Eigen::Lower>() = t.topRows(M).triangularView<Eigen::Lower>();  // l >= j
  S.triangularView<Eigen::StrictlyUpper>() = S.transpose().triangularView<Eigen::StrictlyUpper>();
  return S;
}

}  // namespace

OpenClFitcPasses::OpenClFitcPasses(OpenClBackend& b, const Eigen::MatrixXd& Y, Index M, Index q,
                                   const FitcTuning& tuning)
    : FitcPasses({Y.rows(), Y.cols(), M, q}), b_(b), N_(Y.rows()), D_(Y.cols()), M_(M), q_(q), MP_(round8(M)), DP_(round8(Y.cols())), tuning_(tuning) {
  if (q < 1 || q > kQMax)
    throw Error("fused FITC passes take 1 to " + std::to_string(kQMax) + " latent dimensions, not " +
                std::to_string(q));
  const Index units = b.compute_units();
  items_ = std::max<Index>(1, units * tuning.items_per_unit);
  items_ = (items_ + tuning.local - 1) / tuning.local * tuning.local;
  const Index R = tuning.rows;
  // Workspace (fitc_gradient.cl, the larger): x, 6 lanes blocks, alpha, w v row-major.
  wstride_ = kQMax * R + 6 * MP_ * R + DP_ * R + R * MP_;
  pstride_ = M_ * (MP_ + std::max<Index>(DP_, q_)) + q_ + 8;
  const Index NP = (N_ + R - 1) / R * R;
  Ylanes_ = b.allocate(NP * DP_, 1);
  Yrows_ = b.allocate(NP * DP_, 1);
  yy_ = b.allocate(N_, 1);
  fac_ = b.allocate(2 * MP_ * MP_ + MP_ + q_, 1);
  gfac_ = b.allocate(MP_ * MP_ + 2 * MP_ * DP_, 1);
  work_ = b.allocate(items_ * wstride_, 1);
  partial_ = b.allocate(items_ * pstride_, 1);
  out_ = b.allocate(pstride_ + 2 + OpenClBackend::kMaxPartials, 1);  // + the gradient pass's sum(g) partials
  // Zero once: each pass packs its factors over the same entries, the padding stays zero.
  fac_h_ = Eigen::MatrixXd::Zero(fac_.rows(), 1);
  gfac_h_ = Eigen::MatrixXd::Zero(gfac_.rows(), 1);
  set_outputs(Y);
}

void OpenClFitcPasses::do_set_outputs(const Eigen::MatrixXd& Y) {
  Eigen::MatrixXd rows = Eigen::MatrixXd::Zero(DP_, Yrows_.rows() / DP_);  // column r = row r of Y
  rows.topLeftCorner(D_, N_) = Y.transpose();
  // The lanes layout of fitc_common.cl per step of R rows: element (d, r) of step t at
  // t * DP * R + d * R + (r - t R), zero past D and N; the gradient pass reads a step's Y as
  // one contiguous block instead of D column streams.
  const Index R = tuning_.rows, steps = rows.cols() / R;
  Eigen::MatrixXd lanes(DP_ * R, steps);
  for (Index t = 0; t < steps; ++t)
    Eigen::Map<Eigen::MatrixXd>(lanes.col(t).data(), R, DP_) = rows.middleCols(t * R, R).transpose();
  b_.write(Eigen::Map<const Eigen::MatrixXd>(lanes.data(), Ylanes_.rows(), 1), Ylanes_);
  b_.write(Eigen::Map<const Eigen::MatrixXd>(rows.data(), Yrows_.rows(), 1), Yrows_);
  b_.write(Y.rowwise().squaredNorm(), yy_);
}

void OpenClFitcPasses::sum_partials(Index count, bool min_pair) {
  cl_kernel k = b_.kernel("tclvm_fitc_sum_partials");
  cl::set_args(k, static_cast<cl_long>(count), static_cast<cl_int>(items_), static_cast<cl_long>(pstride_),
                     static_cast<cl_int>(min_pair), b_.buffer(partial_, "fitc", "partial"),
                     b_.buffer(out_, "fitc", "out"));
  const std::size_t global = static_cast<std::size_t>(count + 1);
  b_.launch(k, 1, &global, nullptr);
}

FitcPassStatistics OpenClFitcPasses::do_statistics(const FitcStatisticsArgs& a) {
  const Eigen::MatrixXd& Linv = a.Linv;
  double* f = fac_h_.data();
  pack(Linv, MP_, f);
  pack(Linv.transpose(), MP_, f + MP_ * MP_);
  Eigen::Map<Eigen::VectorXd>(f + 2 * MP_ * MP_, M_) = Linv.rowwise().sum();  // s = L_uu^-1 1
  Eigen::Map<Eigen::VectorXd>(f + 2 * MP_ * MP_ + MP_, q_) = a.k.w;
  b_.write(fac_h_, fac_);
  cl_kernel k = b_.kernel("tclvm_fitc_statistics");
  cl::set_args(k, static_cast<cl_long>(N_), static_cast<cl_int>(M_), static_cast<cl_int>(MP_),
                     static_cast<cl_int>(D_), static_cast<cl_int>(DP_), static_cast<cl_int>(q_),
                     b_.buffer(a.X, "fitc statistics", "X"), b_.buffer(a.Z, "fitc statistics", "Z"),
                     b_.buffer(fac_, "fitc", "fac"), a.k.variance, a.k.bias,
                     b_.buffer(a.dKff, "fitc statistics", "dKff"), a.inv_beta, b_.buffer(Yrows_, "fitc", "Y"),
                     b_.buffer(yy_, "fitc", "yy"), b_.buffer(work_, "fitc", "work"), static_cast<cl_long>(wstride_),
                     b_.buffer(partial_, "fitc", "partial"), static_cast<cl_long>(pstride_));
  const std::size_t global = static_cast<std::size_t>(items_), local = static_cast<std::size_t>(tuning_.local);
  b_.launch(k, 1, &global, &local);
  const Index count = M_ * (MP_ + DP_) + 2;  // VLV | VLY | yLy, log det; then the lambda pair
  sum_partials(count, true);
  const Eigen::MatrixXd out = b_.download(out_);
  const double* o = out.data();
  FitcPassStatistics s;
  s.VLV = symmetric_from_rows(o, M_, MP_);
  s.VLY = Eigen::Map<const Eigen::MatrixXd>(o + M_ * MP_, DP_, M_).topRows(D_).transpose();
  s.yLy = o[count - 2];
  s.log_det_lambda = o[count - 1];
  s.min_lambda = o[count];
  s.min_row = static_cast<Index>(o[count + 1]);
  return s;
}

FitcPassGradient OpenClFitcPasses::do_gradient(const FitcStatisticsArgs& s, const FitcGradientArgs& a) {
  double* f = gfac_h_.data();
  pack(a.Ainv, MP_, f);
  pack(-a.c.transpose(), DP_, f + MP_ * MP_);  // negated: the kernel adds their products
  pack(-a.Valpha, MP_, f + MP_ * MP_ + MP_ * DP_);
  b_.write(gfac_h_, gfac_);
  cl_kernel k = b_.kernel("tclvm_fitc_gradient");
  cl_mem dy = a.dY ? b_.buffer(*a.dY, "fitc gradient", "dY") : nullptr;
  cl::set_args(k, static_cast<cl_long>(N_), static_cast<cl_int>(M_), static_cast<cl_int>(MP_),
                     static_cast<cl_int>(D_), static_cast<cl_int>(DP_), static_cast<cl_int>(q_),
                     b_.buffer(s.X, "fitc gradient", "X"), b_.buffer(s.Z, "fitc gradient", "Z"),
                     b_.buffer(fac_, "fitc", "fac"), s.k.variance, s.k.bias,
                     b_.buffer(s.dKff, "fitc gradient", "dKff"), s.inv_beta, b_.buffer(Ylanes_, "fitc", "Y"),
                     b_.buffer(gfac_, "fitc", "gfac"), b_.buffer(a.dX, "fitc gradient", "dX"),
                     b_.buffer(a.g, "fitc gradient", "g"), dy, b_.buffer(work_, "fitc", "work"),
                     static_cast<cl_long>(wstride_), b_.buffer(partial_, "fitc", "partial"),
                     static_cast<cl_long>(pstride_));
  const std::size_t global = static_cast<std::size_t>(items_), local = static_cast<std::size_t>(tuning_.local);
  b_.launch(k, 1, &global, &local);
  const Index count = M_ * (MP_ + q_) + q_ + 3;  // VwV | dZ | dw | sum GK, sum G, sum g
  sum_partials(count, false);
  // sum(g) for the covariance's diag gradient, as Backend::sum forms it, read with the rest.
  const std::size_t g_first = static_cast<std::size_t>(pstride_ + 2),
                    g_parts = b_.enqueue_sum(a.g, b_.buffer(out_, "fitc", "out"), g_first);
  const Eigen::MatrixXd out = b_.download(out_);
  const double* o = out.data();
  FitcPassGradient r;
  r.sum_g_reduced = OpenClBackend::add_partials(o + g_first, g_parts);
  r.VwV = symmetric_from_rows(o, M_, MP_);
  r.dZ = Eigen::Map<const Eigen::MatrixXd>(o + M_ * MP_, M_, q_);
  r.dw = Eigen::Map<const Eigen::VectorXd>(o + M_ * (MP_ + q_), q_);
  r.sum_GK = o[count - 3];
  r.sum_G = o[count - 2];
  r.sum_g = o[count - 1];
  return r;
}

}  // namespace tclvm::compute
