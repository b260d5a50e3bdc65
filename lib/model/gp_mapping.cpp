#include "model/gp_mapping.h"

#include <algorithm>
#include <cmath>

#include "likelihood/fitc_likelihood.h"
#include "likelihood/full_gp_likelihood.h"
#include "model/kernel_spec.h"
#include "util/error.h"
#include "util/parameters.h"

namespace tclvm::model {

std::vector<Index> default_inducing_frames(Index N, Index M) {
  if (M < 1 || M > N)
    throw Error("inducing points: M = " + std::to_string(M) + " must be in [1, N = " + std::to_string(N) + "]");
  std::vector<Index> idx(M);
  for (Index k = 0; k < M; ++k) {
    const double t = M == 1 ? 1.0 : 1.0 + double(N - 1) * double(k) / double(M - 1);
    idx[k] = static_cast<Index>(std::round(t)) - 1;  // std::round: halves away from zero, as MATLAB
  }
  return idx;
}

std::vector<Index> per_activity_inducing_frames(const std::vector<std::string>& activity, Index M) {
  const Index N = static_cast<Index>(activity.size());
  if (M < 1 || M > N)
    throw Error("inducing points: M = " + std::to_string(M) + " must be in [1, N = " + std::to_string(N) + "]");
  std::vector<std::string> names;  // in the order of their first frame
  std::vector<std::vector<Index>> frames;
  for (Index i = 0; i < N; ++i) {
    const auto it = std::find(names.begin(), names.end(), activity[i]);
    const std::size_t a = static_cast<std::size_t>(it - names.begin());
    if (it == names.end()) names.push_back(activity[i]), frames.emplace_back();
    frames[a].push_back(i);
  }
  const Index A = static_cast<Index>(names.size());
  std::vector<Index> share(A);
  for (Index a = 0; a < A; ++a) share[a] = M / A + (a < M % A ? 1 : 0);
  // An activity shorter than its share keeps every frame; the others take the rest in turn.
  Index spare = 0;
  for (Index a = 0; a < A; ++a) {
    const Index n = static_cast<Index>(frames[a].size());
    if (share[a] > n) spare += share[a] - n, share[a] = n;
  }
  for (Index a = 0; spare > 0; a = (a + 1) % A)
    if (share[a] < static_cast<Index>(frames[a].size())) ++share[a], --spare;
  std::vector<Index> idx;
  for (Index a = 0; a < A; ++a) {
    if (share[a] == 0) continue;
    for (Index k : default_inducing_frames(static_cast<Index>(frames[a].size()), share[a])) idx.push_back(frames[a][k]);
  }
  std::sort(idx.begin(), idx.end());
  return idx;
}

GpMapping::GpMapping(compute::Backend& backend, const GpMappingConfig& config, const Eigen::MatrixXd& Y,
                     Index q, Eigen::MatrixXd Z, std::vector<Index> tied)
    : backend_(backend), config_(config), N_(Y.rows()), q_(q), Z_(std::move(Z)), tied_(std::move(tied)) {
  if (!(config.beta > 0) || !std::isfinite(config.beta))
    throw Error("GpMapping: initial beta = " + std::to_string(config.beta) + ", must be finite and > 0");
  log_beta_ = std::log(config.beta);
  kernel_ = make_kernel(config.kernel, q);
  kparams_ = kernel_->params();
  if (config.approx == Approximation::Fitc) {
    lik_ = std::make_unique<likelihood::FitcLikelihood>(backend, Y);
    if (!tied_.empty()) {
      for (Index i : tied_)
        if (i < 0 || i >= N_)
          throw Error("GpMapping: tied inducing frame " + std::to_string(i) + " outside [0, " +
                      std::to_string(N_) + ")");
      // The X rows from each evaluation on; zero until the first, so that a model saved
      // before one (to_archive) holds no uninitialised memory and is the same every time.
      Z_.setZero(static_cast<Index>(tied_.size()), q);
    } else if (Z_.cols() != q || Z_.rows() < 1) {
      throw Error("GpMapping: free inducing inputs Z are " + std::to_string(Z_.rows()) + "x" +
                  std::to_string(Z_.cols()) + ", need M x " + std::to_string(q) + " with M >= 1");
    }
    M_ = Z_.rows();
    Zd_ = backend.allocate(M_, q);
    dZd_ = backend.allocate(M_, q);
  } else {
    lik_ = std::make_unique<likelihood::FullGpLikelihood>(backend, Y);
    Z_.resize(0, q);
    tied_.clear();
    M_ = 0;
  }
  Xd_ = backend.allocate(N_, q);
  dXd_ = backend.allocate(N_, q);
  if (config.learn_scales) {
    Y0_ = Y;
    log_scales_.setZero(Y.cols());
    applied_scales_.setOnes(Y.cols());
  }
}

Eigen::RowVectorXd GpMapping::output_scales() const {
  if (!config_.learn_scales) return Eigen::RowVectorXd::Ones(lik_->Y().cols());
  return scales_of(log_scales_);
}

Eigen::RowVectorXd GpMapping::scales_of(const Eigen::VectorXd& a) {
  return (a.array() - a.mean()).exp().matrix().transpose();
}

void GpMapping::apply_scales() {
  if (!config_.learn_scales) return;
  const Eigen::RowVectorXd s = output_scales();
  if (s == applied_scales_) return;
  lik_->set_Y(Y0_ * s.asDiagonal());
  applied_scales_ = s;
}

void GpMapping::set_outputs(const Eigen::MatrixXd& Y) {
  if (!config_.learn_scales) return lik_->set_Y(Y);
  lik_->set_Y(Y * applied_scales_.asDiagonal());  // checks the shape
  Y0_ = Y;
}

Index GpMapping::num_params() const {
  return (tied() || M_ == 0 ? 0 : M_ * q_) + kernel_->num_params() + 1 + log_scales_.size();
}

Eigen::VectorXd GpMapping::params() const {
  Eigen::VectorXd p(num_params());
  Index o = 0;
  if (!tied() && M_ > 0) {
    p.head(M_ * q_) = Eigen::Map<const Eigen::VectorXd>(Z_.data(), M_ * q_);
    o = M_ * q_;
  }
  p.segment(o, kernel_->num_params()) = kparams_;
  o += kernel_->num_params();
  p[o] = log_beta_;
  p.tail(log_scales_.size()) = log_scales_;
  return p;
}

void GpMapping::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, num_params());
  Index o = 0;
  if (!tied() && M_ > 0) {
    Z_ = Eigen::Map<const Eigen::MatrixXd>(p.data(), M_, q_);
    o = M_ * q_;
  }
  kparams_ = p.segment(o, kernel_->num_params());
  kernel_->set_params(kparams_);
  log_beta_ = p[o + kernel_->num_params()];
  log_scales_ = p.tail(log_scales_.size());
}

std::vector<std::string> GpMapping::param_names() const {
  std::vector<std::string> n;
  if (!tied() && M_ > 0) append_entry_names(n, "Z", M_, q_);
  for (auto& s : kernel_->param_names()) n.push_back("log " + s);
  n.push_back("log beta");
  append_entry_names(n, "log scale", log_scales_.size());
  return n;
}

void GpMapping::upload(const Eigen::MatrixXd& X) {
  if (X.rows() != N_ || X.cols() != q_)
    throw Error("GpMapping: X is " + std::to_string(X.rows()) + "x" + std::to_string(X.cols()) +
                ", expected " + std::to_string(N_) + "x" + std::to_string(q_));
  backend_.write(X, Xd_);
  if (tied())
    for (Index j = 0; j < M_; ++j) Z_.row(j) = X.row(tied_[j]);
  if (M_ > 0) backend_.write(Z_, Zd_);
  apply_scales();
}

double GpMapping::evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX, Eigen::Ref<Eigen::VectorXd> dparams) {
  if (!prepared_.take(X, dX != nullptr, "GpMapping")) compute(X, dX != nullptr);
  return accumulate(dX, dparams);
}

void GpMapping::prepare(const Eigen::MatrixXd& X, bool with_gradient, std::vector<std::function<void()>>& tasks) {
  if (row_shared_) return;  // the shares' sums are collective calls: in evaluate(), in term order
  prepared_.promise(X, with_gradient);
  tasks.push_back([this, &X, with_gradient] {
    compute(X, with_gradient);
    finish_device_work();  // this thread's queue: the results are used on another thread
  });
}

void GpMapping::discard_prepared() { prepared_.drop(); }

// The likelihood and its gradients into this mapping's own buffers (value_, dXh_, dZh_, g_,
// dYh_): nothing here touches the caller's dX, so that terms can run at once.
void GpMapping::compute(const Eigen::MatrixXd& X, bool with_gradient) {
  upload(X);
  if (!with_gradient) {
    value_ = lik_->evaluate(Xd_, M_ > 0 ? &Zd_ : nullptr, *kernel_, log_beta_, nullptr);
    return;
  }
  backend_.fill(0, dXd_);
  if (M_ > 0) backend_.fill(0, dZd_);
  g_ = likelihood::LikelihoodGradient{};
  g_.dX = &dXd_;
  g_.dZ = M_ > 0 ? &dZd_ : nullptr;
  g_.dY = &dYh_;
  value_ = lik_->evaluate(Xd_, g_.dZ ? &Zd_ : nullptr, *kernel_, log_beta_, &g_);
  backend_.download(dXd_, dXh_);
  if (M_ > 0) backend_.download(dZd_, dZh_);
}

// compute()'s results added into dX and written to dparams, in the order evaluate() always
// added them.
double GpMapping::accumulate(Eigen::MatrixXd* dX, Eigen::Ref<Eigen::VectorXd> dparams) {
  const Index nk = kernel_->num_params();
  double value = value_;
  if (dX) {
    *dX += dXh_;
    Index o = 0;
    if (M_ > 0) {
      if (tied()) {
        for (Index j = 0; j < M_; ++j) dX->row(tied_[j]) += dZh_.row(j);
      } else {
        dparams.head(M_ * q_) = Eigen::Map<const Eigen::VectorXd>(dZh_.data(), M_ * q_);
        o = M_ * q_;
      }
    }
    dparams.segment(o, nk) = g_.dparams;
    dparams[o + nk] = g_.dlog_beta;
    if (config_.hyperprior && adds_hyperprior_) dparams.segment(o, nk + 1).array() += 1.0;
    if (config_.learn_scales) {
      // d/d log s_j of -log p(Y' = Y0 diag(s)): sum_n dL/dY'(n, j) Y'(n, j); the Jacobian's
      // -N per column and any common part fall out with the mean (geometric mean 1).
      const Eigen::VectorXd dlog_s = dYh_.cwiseProduct(lik_->Y()).colwise().sum().transpose();
      dparams.tail(log_scales_.size()) = dlog_s.array() - dlog_s.mean();
      dYh_ = dYh_ * applied_scales_.asDiagonal();  // dL/dY0, the outputs as given
    }
  }
  if (config_.hyperprior && adds_hyperprior_) value += kparams_.sum() + log_beta_;
  return value;
}

void GpMapping::set_row_share(likelihood::RowShare* share) {
  auto* fitc = dynamic_cast<likelihood::FitcLikelihood*>(lik_.get());
  if (!fitc)
    throw Error("GpMapping: only the FITC approximation splits its rows across processes (this mapping is '" +
                to_string(config_.approx) + "')");
  fitc->set_row_share(share);
  adds_hyperprior_ = !share || share->adds_shared_terms();
  row_shared_ = share != nullptr;
}

void GpMapping::predict(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean,
                        Eigen::VectorXd& variance) {
  upload(X);
  lik_->evaluate(Xd_, M_ > 0 ? &Zd_ : nullptr, *kernel_, log_beta_, nullptr);
  lik_->predict(Xs, Xd_, M_ > 0 ? &Zd_ : nullptr, *kernel_, mean, variance);
  if (config_.learn_scales) mean = mean * applied_scales_.cwiseInverse().asDiagonal();
}

void GpMapping::posterior(const Eigen::MatrixXd& X, Eigen::MatrixXd& U, Eigen::MatrixXd& W, Eigen::MatrixXd& Q) {
  upload(X);
  lik_->evaluate(Xd_, M_ > 0 ? &Zd_ : nullptr, *kernel_, log_beta_, nullptr);
  lik_->posterior(W, Q);
  if (config_.learn_scales) W = W * applied_scales_.cwiseInverse().asDiagonal();
  U = M_ > 0 ? Z_ : X;
}

void GpMapping::save(Archive& a) const {
  const std::string p = name() + ".";
  a.put(p + "kind", kind());
  a.put(p + "approx", to_string(config_.approx));
  a.put(p + "kernel", config_.kernel);
  a.put(p + "kernel_params", Eigen::MatrixXd(kparams_));
  std::string names;
  for (auto& s : kernel_->param_names()) names += (names.empty() ? "" : "\n") + s;
  a.put(p + "kernel_param_names", names);
  a.put(p + "log_beta", log_beta_);
  a.put(p + "hyperprior", std::int64_t(config_.hyperprior ? 1 : 0));
  a.put(p + "initial_beta", config_.beta);
  a.put(p + "Z", Z_);
  std::vector<std::int64_t> t(tied_.begin(), tied_.end());
  a.put_ints(p + "tied_indices", t);
  a.put(p + "jitter", lik_->jitter());
  a.put(p + "learn_scales", std::int64_t(config_.learn_scales ? 1 : 0));
  if (config_.learn_scales) a.put(p + "log_scales", Eigen::MatrixXd(log_scales_));
}

std::unique_ptr<GpMapping> GpMapping::load(compute::Backend& backend, const Archive& a,
                                           const Eigen::MatrixXd& Y, Index q) {
  const std::string p = "mapping.";
  GpMappingConfig c;
  c.approx = parse_approximation(a.string(p + "approx"), a.source() + ": record '" + p + "approx'");
  c.kernel = a.string(p + "kernel");
  c.hyperprior = a.integer(p + "hyperprior") != 0;
  c.beta = a.scalar(p + "initial_beta");
  // Files written before learned scales have no record: no scales.
  c.learn_scales = a.has(p + "learn_scales") && a.integer(p + "learn_scales") != 0;
  const auto t = a.ints(p + "tied_indices");
  std::vector<Index> tied(t.begin(), t.end());
  auto m = std::make_unique<GpMapping>(backend, c, Y, q, a.matrix(p + "Z"), tied);
  const Eigen::VectorXd kp = a.vector(p + "kernel_params");
  if (kp.size() != m->kernel_->num_params())
    throw Error(a.source() + ": mapping.kernel_params has " + std::to_string(kp.size()) +
                " values, kernel '" + c.kernel + "' takes " + std::to_string(m->kernel_->num_params()));
  m->kparams_ = kp;
  m->kernel_->set_params(kp);
  m->log_beta_ = a.scalar(p + "log_beta");
  if (m->tied()) m->Z_ = a.matrix(p + "Z");
  m->lik_->set_jitter(a.scalar(p + "jitter"));
  if (c.learn_scales) {
    const Eigen::VectorXd ls = a.vector(p + "log_scales");
    if (ls.size() != Y.cols())
      throw Error(a.source() + ": mapping.log_scales has " + std::to_string(ls.size()) + " values for " +
                  std::to_string(Y.cols()) + " output columns");
    m->log_scales_ = ls;
  }
  return m;
}

}  // namespace tclvm::model
