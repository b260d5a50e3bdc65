#include "priors/gpdm_prior.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "util/error.h"
#include "util/lists.h"
#include "util/parameters.h"

namespace tclvm::model {

std::vector<Sequence> make_sequences(const std::vector<Index>& lengths,
                                     const std::vector<std::string>& activities) {
  require_paired("make_sequences", lengths.size(), "lengths", activities.size(), "activity labels");
  std::vector<Sequence> s;
  Index start = 0;
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    s.push_back({start, lengths[i], activities[i]});
    start += lengths[i];
  }
  return s;
}

namespace {
// An initial value of the dynamics config, by the parameter's name: a kernel without that
// parameter is an error (a value silently dropped would train from another start).
void set_named(GpMapping& gp, const std::string& name, double value) {
  const auto names = gp.param_names();
  const auto it = std::find(names.begin(), names.end(), "log " + name);
  if (it == names.end())
    throw Error("dynamics: the initial value of " + name + " has no parameter to go to in kernel '" +
                gp.kernel().name() + "' (its parameters: " + join(names) + ")");
  Eigen::VectorXd p = gp.params();
  p[it - names.begin()] = std::log(value);
  gp.set_params(p);
}
}  // namespace

GpdmPrior::GpdmPrior(compute::Backend& backend, const DynamicsConfig& config,
                     std::vector<Sequence> sequences, const Eigen::MatrixXd& X)
    : config_(config), sequences_(std::move(sequences)) {
  if (!(config.start_variance > 0))
    throw Error("dynamics: start variance must be > 0, got " + std::to_string(config.start_variance));
  for (const auto& s : sequences_) {
    if (s.length < 1 || s.start < 0 || s.start + s.length > X.rows())
      throw Error("dynamics: sequence rows [" + std::to_string(s.start) + ", " +
                  std::to_string(s.start + s.length) + ") outside the " + std::to_string(X.rows()) +
                  " latent points");
    // The model file keeps the labels one a line: an empty one or one with a line break
    // would come back as other labels (the file could not be loaded again).
    if (s.activity.empty() || s.activity.find_first_of("\n\r") != std::string::npos)
      throw Error("dynamics: activity label '" + s.activity + "' of the sequence at row " + std::to_string(s.start) +
                  ": a label must be non-empty, without line breaks");
  }
  // An activity whose sequences are all single frames has no pair to learn its dynamics
  // from: it would be left out without a word (and then be unknown to simulate).
  {
    std::set<std::string> labels, learnable;
    for (const auto& s : sequences_) {
      labels.insert(s.activity);
      if (s.length >= 2) learnable.insert(s.activity);
    }
    for (const auto& l : labels)
      if (!learnable.count(l))
        throw Error("dynamics: activity '" + l + "' has no sequence of 2 frames or more, so no dynamics to learn; "
                    "give it longer sequences, or label those frames with another activity");
  }
  for (auto& ap : model::activity_pairs(sequences_)) {
    Activity a;
    a.name = std::move(ap.name);
    a.pairs = std::move(ap.pairs);
    gather(a, X, a.Xin, a.Xout);
    const Index n = static_cast<Index>(a.pairs.size()), q = X.cols();
    GpMappingConfig gc;
    gc.approx = config.approx;
    gc.kernel = config.kernel;
    gc.hyperprior = config.hyperprior;
    gc.beta = config.beta;
    Eigen::MatrixXd Z;
    std::vector<Index> tied;
    if (config.approx == Approximation::Fitc) {
      const Index M = std::min(config.inducing, n);
      const auto frames = default_inducing_frames(n, M);
      if (config.tie_inducing) {
        tied = frames;
      } else {
        Z.resize(M, q);
        for (Index j = 0; j < M; ++j) Z.row(j) = a.Xin.row(frames[j]);
      }
    }
    a.gp = std::make_unique<GpMapping>(backend, gc, a.Xout, q, Z, tied);
    set_named(*a.gp, "rbf.inverse_width", config.inverse_width);
    set_named(*a.gp, "rbf.variance", config.rbf_variance);
    set_named(*a.gp, "white.variance", config.white_variance);
    // Free inducing inputs always move; kernel hyperparameters when learned; beta never
    // (the white kernel is the dynamics noise). The gp's parameters are [Z, kernel, log beta].
    const Index np = a.gp->num_params(), nz = np - a.gp->kernel().num_params() - 1;
    const std::vector<std::string> names = a.gp->param_names();
    for (Index i = config.learn_hyperparameters ? np - 1 : nz; i < np; ++i) a.held.fix(names[i], names);
    activities_.push_back(std::move(a));
  }
}

std::vector<ActivityPairs> activity_pairs(const std::vector<Sequence>& sequences) {
  std::vector<ActivityPairs> out;
  for (const auto& s : sequences) {
    auto it = std::find_if(out.begin(), out.end(), [&](const ActivityPairs& a) { return a.name == s.activity; });
    if (it == out.end()) it = out.insert(out.end(), ActivityPairs{s.activity, {}});
    for (Index t = 0; t + 1 < s.length; ++t) it->pairs.emplace_back(s.start + t, s.start + t + 1);
  }
  // Single-frame sequences only: no dynamics to learn (the order of the rest is kept).
  std::erase_if(out, [](const ActivityPairs& a) { return a.pairs.empty(); });
  return out;
}

void gather_pairs(const std::vector<std::pair<Index, Index>>& pairs, const Eigen::MatrixXd& X, bool difference,
                  Eigen::MatrixXd& Xin, Eigen::MatrixXd& Xout) {
  const Index n = static_cast<Index>(pairs.size());
  Xin.resize(n, X.cols());
  Xout.resize(n, X.cols());
  for (Index r = 0; r < n; ++r) {
    Xin.row(r) = X.row(pairs[r].first);
    Xout.row(r) = X.row(pairs[r].second);
    if (difference) Xout.row(r) -= Xin.row(r);
  }
}

void scatter_pair_gradient(const std::vector<std::pair<Index, Index>>& pairs, const Eigen::MatrixXd& dXin,
                           const Eigen::MatrixXd& dXout, bool difference, Eigen::MatrixXd& dX) {
  for (std::size_t r = 0; r < pairs.size(); ++r) {
    const auto [in, out] = pairs[r];
    const auto i = static_cast<Index>(r);
    dX.row(in) += dXin.row(i);
    dX.row(out) += dXout.row(i);
    if (difference) dX.row(in) -= dXout.row(i);  // x[t] enters the output x[t+1] - x[t] too
  }
}

double start_points(const std::vector<Sequence>& sequences, const Eigen::MatrixXd& X, double start_variance,
                    Eigen::MatrixXd* dX) {
  const double q = static_cast<double>(X.cols()), s0 = start_variance;
  double value = 0;
  for (const auto& s : sequences) {
    value += 0.5 * X.row(s.start).squaredNorm() / s0 + 0.5 * q * std::log(2 * M_PI * s0);
    if (dX) dX->row(s.start) += X.row(s.start) / s0;
  }
  return value;
}

void GpdmPrior::gather(const Activity& a, const Eigen::MatrixXd& X, Eigen::MatrixXd& Xin,
                       Eigen::MatrixXd& Xout) const {
  gather_pairs(a.pairs, X, config_.difference, Xin, Xout);
}

Index GpdmPrior::num_params() const {
  Index n = 0;
  for (const auto& a : activities_) n += a.held.num_free();
  return n;
}

Eigen::VectorXd GpdmPrior::params() const {
  Eigen::VectorXd p(num_params());
  Index o = 0;
  for (const auto& a : activities_) {
    p.segment(o, a.held.num_free()) = a.held.gather(a.gp->params());
    o += a.held.num_free();
  }
  return p;
}

void GpdmPrior::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, num_params());
  Index o = 0;
  for (auto& a : activities_) {
    Eigen::VectorXd full = a.gp->params();
    a.held.scatter(p.segment(o, a.held.num_free()), full);
    o += a.held.num_free();
    a.gp->set_params(full);
  }
}

std::vector<std::string> GpdmPrior::param_names() const {
  std::vector<std::string> names;
  for (const auto& a : activities_)
    for (const auto& n : a.held.free_names(a.gp->param_names()))
      names.push_back(a.name + "." + n);  // the model prefixes "dynamics."

  return names;
}

double GpdmPrior::evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                           Eigen::Ref<Eigen::VectorXd> dparams) {
  const bool prepared = prepared_.take(X, dX != nullptr, "dynamics");
  double value = start_points(sequences_, X, config_.start_variance, dX);
  Index o = 0;
  for (auto& a : activities_) {
    if (!prepared) compute(a, X, dX != nullptr);
    value += a.value;
    if (!dX) continue;
    scatter_pair_gradient(a.pairs, a.dXin, a.gp->output_gradient(), config_.difference, *dX);
    dparams.segment(o, a.held.num_free()) = a.held.gather(a.dfull);
    o += a.held.num_free();
  }
  return value;
}

void GpdmPrior::prepare(const Eigen::MatrixXd& X, bool with_gradient, std::vector<std::function<void()>>& tasks) {
  for (const auto& a : activities_)
    if (a.gp->row_shared()) return;  // collective calls (MPI): in evaluate(), on this thread
  prepared_.promise(X, with_gradient);
  for (auto& a : activities_)
    tasks.push_back([this, &a, &X, with_gradient] {
      compute(a, X, with_gradient);
      a.gp->finish_device_work();  // this thread's queue: the results are used on another thread
    });
}

// One activity's GP on its pairs of X, into the activity's own buffers.
void GpdmPrior::compute(Activity& a, const Eigen::MatrixXd& X, bool with_gradient) {
  gather(a, X, a.Xin, a.Xout);
  a.gp->set_outputs(a.Xout);
  if (!with_gradient) {
    Eigen::VectorXd none;
    a.value = a.gp->evaluate(a.Xin, nullptr, none);
    return;
  }
  a.dXin.setZero(a.Xin.rows(), a.Xin.cols());
  a.dfull.resize(a.gp->num_params());
  a.value = a.gp->evaluate(a.Xin, &a.dXin, a.dfull);
}

std::vector<std::string> GpdmPrior::activities() const {
  std::vector<std::string> n;
  for (const auto& a : activities_) n.push_back(a.name);
  return n;
}

GpdmPrior::Activity& GpdmPrior::find(const std::string& activity) {
  for (auto& a : activities_)
    if (a.name == activity) return a;
  std::string known;
  for (auto& a : activities_) known += (known.empty() ? "" : ", ") + a.name;
  throw Error("dynamics: no activity '" + activity + "' (the model has: " + known + ")");
}

const GpdmPrior::Activity& GpdmPrior::find(const std::string& activity) const {
  return const_cast<GpdmPrior*>(this)->find(activity);
}

GpMapping& GpdmPrior::activity_mapping(const std::string& activity) { return *find(activity).gp; }

const std::vector<std::pair<Index, Index>>& GpdmPrior::activity_pairs(const std::string& activity) const {
  return find(activity).pairs;
}

void GpdmPrior::predict_next(const std::string& activity, const Eigen::MatrixXd& X,
                             const Eigen::MatrixXd& Xt, Eigen::MatrixXd& mean, Eigen::VectorXd& variance) {
  Activity& a = find(activity);
  gather(a, X, a.Xin, a.Xout);
  a.gp->set_outputs(a.Xout);
  a.gp->predict(a.Xin, Xt, mean, variance);
  if (config_.difference) mean += Xt;
}

void GpdmPrior::posterior(const std::string& activity, const Eigen::MatrixXd& X, Eigen::MatrixXd& U,
                          Eigen::MatrixXd& W, Eigen::MatrixXd& Q) {
  Activity& a = find(activity);
  gather(a, X, a.Xin, a.Xout);
  a.gp->set_outputs(a.Xout);
  a.gp->posterior(a.Xin, U, W, Q);
}

void GpdmPrior::save(Archive& ar) const {
  const std::string p = name() + ".";
  ar.put(p + "kind", kind());
  ar.put(p + "approx", to_string(config_.approx));
  ar.put(p + "inducing", std::int64_t(config_.inducing));
  ar.put(p + "tie_inducing", std::int64_t(config_.tie_inducing));
  ar.put(p + "difference", std::int64_t(config_.difference));
  ar.put(p + "kernel", config_.kernel);
  ar.put(p + "inverse_width", config_.inverse_width);
  ar.put(p + "rbf_variance", config_.rbf_variance);
  ar.put(p + "white_variance", config_.white_variance);
  ar.put(p + "learn_hyperparameters", std::int64_t(config_.learn_hyperparameters));
  ar.put(p + "hyperprior", std::int64_t(config_.hyperprior));
  ar.put(p + "beta", config_.beta);
  ar.put(p + "start_variance", config_.start_variance);
  std::vector<std::int64_t> starts, lengths;
  std::vector<std::string> labels;
  for (const auto& s : sequences_) {
    starts.push_back(s.start);
    lengths.push_back(s.length);
    labels.push_back(s.activity);
  }
  ar.put_ints(p + "sequence_starts", starts);
  ar.put_ints(p + "sequence_lengths", lengths);
  ar.put_lines(p + "sequence_activities", labels);
  for (const auto& a : activities_) {
    ar.put(p + a.name + ".params", Eigen::MatrixXd(a.gp->params()));
    ar.put(p + a.name + ".jitter", a.gp->likelihood().jitter());
  }
}

std::unique_ptr<GpdmPrior> GpdmPrior::load(compute::Backend& backend, const Archive& ar,
                                           const Eigen::MatrixXd& X) {
  const std::string p = "dynamics.";
  DynamicsConfig c;
  c.approx = parse_approximation(ar.string(p + "approx"), ar.source() + ": record '" + p + "approx'");
  c.inducing = ar.integer(p + "inducing");
  c.tie_inducing = ar.integer(p + "tie_inducing") != 0;
  c.difference = ar.integer(p + "difference") != 0;
  c.kernel = ar.string(p + "kernel");
  c.inverse_width = ar.scalar(p + "inverse_width");
  c.rbf_variance = ar.scalar(p + "rbf_variance");
  c.white_variance = ar.scalar(p + "white_variance");
  c.learn_hyperparameters = ar.integer(p + "learn_hyperparameters") != 0;
  c.hyperprior = ar.integer(p + "hyperprior") != 0;
  c.beta = ar.scalar(p + "beta");
  c.start_variance = ar.scalar(p + "start_variance");
  const auto starts = ar.ints(p + "sequence_starts");
  const auto lengths = ar.ints(p + "sequence_lengths");
  const std::vector<std::string> labels = ar.lines(p + "sequence_activities");
  if (starts.size() != lengths.size() || labels.size() != starts.size())
    throw Error(ar.source() + ": dynamics sequence records disagree (" + std::to_string(starts.size()) +
                " starts, " + std::to_string(lengths.size()) + " lengths, " +
                std::to_string(labels.size()) + " activities)");
  std::vector<Sequence> seqs;
  for (std::size_t i = 0; i < starts.size(); ++i) seqs.push_back({starts[i], lengths[i], labels[i]});
  auto prior = std::make_unique<GpdmPrior>(backend, c, std::move(seqs), X);
  for (auto& a : prior->activities_) {
    const Eigen::VectorXd params = ar.vector(p + a.name + ".params");
    if (params.size() != a.gp->num_params())
      throw Error(ar.source() + ": " + p + a.name + ".params has " + std::to_string(params.size()) +
                  " values, expected " + std::to_string(a.gp->num_params()));
    a.gp->set_params(params);
    a.gp->likelihood().set_jitter(ar.scalar(p + a.name + ".jitter"));
  }
  return prior;
}

}  // namespace tclvm::model
