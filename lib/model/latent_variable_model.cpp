#include "model/latent_variable_model.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "mocap/bvh_pose.h"
#include "model/back_constraint_io.h"
#include "priors/gaussian_prior.h"
#include "priors/gpdm_prior.h"
#include "model/locally_linear_term.h"
#include "model/model_validation.h"
#include "util/concurrent_tasks.h"
#include "util/error.h"

namespace tclvm::model {

std::string to_string(PoseFrame f) { return f == PoseFrame::Heading ? "heading" : "world"; }

PoseFrame parse_pose_frame(const std::string& s, const std::string& what) {
  if (s == "world") return PoseFrame::World;
  if (s == "heading") return PoseFrame::Heading;
  throw Error(what + ": pose frame '" + s + "' (accepted: world, heading)");
}

Eigen::MatrixXd pca_latent(const Eigen::MatrixXd& Y, Index q) {
  if (q < 1 || q > Y.cols())
    throw Error("PCA initialisation: latent dimension " + std::to_string(q) + " must be in [1, D = " +
                std::to_string(Y.cols()) + "]");
  const Eigen::MatrixXd Yc = Y.rowwise() - Y.colwise().mean();
  const Index N = Y.rows(), D = Y.cols();
  // The principal directions v_k: eigenvectors of the D x D scatter Ycᵀ Yc, or, with fewer
  // rows than columns, Ycᵀ u_k for the eigenvectors u_k of the N x N Gram matrix Yc Ycᵀ (the
  // same directions; the scatter's solver is cubic in D: 10 rows of D = 4000 took 95 s).
  Eigen::MatrixXd V(D, q);
  if (N < D) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Yc * Yc.transpose());
    for (Index k = 0; k < q; ++k) {
      V.col(k) = k < N ? Eigen::VectorXd(Yc.transpose() * es.eigenvectors().col(N - 1 - k)) : Eigen::VectorXd::Zero(D);
      const double norm = V.col(k).norm();
      if (norm > 0) V.col(k) /= norm;  // rank < q: a zero direction, a zero column, as below
    }
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Yc.transpose() * Yc);
    for (Index k = 0; k < q; ++k) V.col(k) = es.eigenvectors().col(D - 1 - k);  // ascending order
  }
  Eigen::MatrixXd X(N, q);
  for (Index k = 0; k < q; ++k) {
    Eigen::VectorXd v = V.col(k);
    Index imax;
    v.cwiseAbs().maxCoeff(&imax);
    if (v[imax] < 0) v = -v;
    X.col(k) = Yc * v;
    const double sd = std::sqrt(X.col(k).squaredNorm() / std::max<Index>(N - 1, 1));
    if (sd > 0) X.col(k) /= sd;
  }
  return X;
}

Eigen::MatrixXd random_latent(Index N, Index q, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 0.1);
  Eigen::MatrixXd X(N, q);
  for (Index j = 0; j < q; ++j)
    for (Index i = 0; i < N; ++i) X(i, j) = n(rng);
  return X;
}

LatentVariableModel::LatentVariableModel(compute::Backend& backend, const ModelConfig& config,
                                         Eigen::MatrixXd Y, Normalisation normalisation)
    : backend_(backend), config_(config), Y_(std::move(Y)), norm_(std::move(normalisation)) {
  const Index N = Y_.rows(), q = config.latent_dim;
  concurrent_tasks();  // a bad $TCLVM_THREADS is refused here, before any work, not mid-training
  if (q < 1) throw Error("model: latent dimension " + std::to_string(q) + " must be >= 1");
  if (norm_.bias.size() == 0) norm_.bias = Eigen::VectorXd::Zero(Y_.cols());
  if (norm_.scale.size() == 0) norm_.scale = Eigen::VectorXd::Ones(Y_.cols());
  if (norm_.bias.size() != Y_.cols() || norm_.scale.size() != Y_.cols())
    throw Error("model: normalisation has " + std::to_string(norm_.bias.size()) + "/" +
                std::to_string(norm_.scale.size()) + " entries for D = " + std::to_string(Y_.cols()));
  if (norm_.pose_frame == PoseFrame::Heading && Y_.cols() != 59)
    throw Error("model: the heading pose frame is the 59-dim pose vector's, the data has " +
                std::to_string(Y_.cols()) + " columns");
  X_ = config.init == Initialisation::Pca ? pca_latent(Y_, q) : random_latent(N, q, config.seed);
  Eigen::MatrixXd Z;
  std::vector<Index> tied;
  if (config.mapping.approx == Approximation::Fitc) {
    if (config.inducing < 1 || config.inducing > N)
      throw Error("model: inducing = " + std::to_string(config.inducing) + " must be in [1, N = " +
                  std::to_string(N) + "]");
    if (config.inducing_frames.empty()) {
      if (config.inducing_placement != InducingPlacement::Spaced)
        throw Error("model: inducing placement " + to_string(config.inducing_placement) +
                    " needs the frames' activities (build the model with model::build_model)");
      tied = default_inducing_frames(N, config.inducing);
    } else {
      tied = config.inducing_frames;
      if (static_cast<Index>(tied.size()) != config.inducing)
        throw Error("model: " + std::to_string(tied.size()) + " inducing frames given for M = " +
                    std::to_string(config.inducing));
      for (std::size_t j = 0; j < tied.size(); ++j)
        if (tied[j] < 0 || tied[j] >= N || (j > 0 && tied[j] <= tied[j - 1]))
          throw Error("model: inducing frame " + std::to_string(tied[j]) + " (entry " + std::to_string(j) +
                      ") is not an ascending frame of 0.." + std::to_string(N - 1));
    }
    if (!config.tie_inducing) {
      Z.resize(config.inducing, q);
      for (Index j = 0; j < config.inducing; ++j) Z.row(j) = X_.row(tied[j]);
      tied.clear();
    }
  }
  for (int d = 0; d < q; ++d) free_dims_.push_back(d);
  auto mapping = std::make_unique<GpMapping>(backend, config.mapping, Y_, q, Z, tied);
  mapping_ = mapping.get();
  terms_.push_back(std::move(mapping));
  if (config.x_prior_variance > 0) terms_.push_back(std::make_unique<GaussianPrior>(config.x_prior_variance));
}

void LatentVariableModel::add_term(std::unique_ptr<ObjectiveTerm> term) {
  for (auto& t : terms_)
    if (t->name() == term->name()) throw Error("model: a term named '" + term->name() + "' exists already");
  terms_.push_back(std::move(term));
  refresh_fixed();
}

void LatentVariableModel::set_X(const Eigen::MatrixXd& X) {
  if (X.rows() != X_.rows() || X.cols() != X_.cols())
    throw Error("model: set_X with " + std::to_string(X.rows()) + "x" + std::to_string(X.cols()) +
                ", expected " + std::to_string(X_.rows()) + "x" + std::to_string(X_.cols()));
  X_ = X;
  back_constraints_.map(X_);  // constrained columns are the mappings' outputs
}

void LatentVariableModel::set_back_constraints(constraints::BackConstraintSet set) {
  for (const auto& m : set.mappings()) {
    if (m->num_points() != X_.rows())
      throw Error("model: back-constraint " + m->name() + " maps " + std::to_string(m->num_points()) +
                  " points, the model has " + std::to_string(X_.rows()));
    for (int d : m->dims())
      if (d < 0 || d >= X_.cols())
        throw Error("model: back-constraint " + m->name() + " sets latent dimension " + std::to_string(d) +
                    ", the latent space has " + std::to_string(X_.cols()));
  }
  set.fit(X_);
  back_constraints_ = std::move(set);
  back_constraints_.map(X_);
  free_dims_ = back_constraints_.free_dims(static_cast<int>(X_.cols()));
  refresh_fixed();
}

Index LatentVariableModel::terms_num_params() const {
  Index n = 0;
  for (auto& t : terms_) n += t->num_params();
  return n;
}

Index LatentVariableModel::full_num_params() const {
  return latent_params() + back_constraints_.num_params() + terms_num_params();
}

Index LatentVariableModel::latent_layout_size() const { return X_.size() + terms_num_params(); }

Eigen::VectorXd LatentVariableModel::latent_layout() const {
  Eigen::VectorXd p(latent_layout_size());
  p.head(X_.size()) = Eigen::Map<const Eigen::VectorXd>(X_.data(), X_.size());
  Index o = X_.size();
  for (auto& t : terms_) {
    p.segment(o, t->num_params()) = t->params();
    o += t->num_params();
  }
  return p;
}

Eigen::VectorXd LatentVariableModel::packed_gradient(const Eigen::VectorXd& g) const {
  if (g.size() != latent_layout_size())
    throw Error("model: a gradient in the latent layout has " + std::to_string(g.size()) + " entries, expected " +
                std::to_string(latent_layout_size()));
  Eigen::VectorXd packed(full_num_params());
  const Index n = terms_num_params(), head = packed.size() - n;
  pack_latent_gradient(Eigen::Map<const Eigen::MatrixXd>(g.data(), X_.rows(), X_.cols()), packed.head(head));
  packed.tail(n) = g.tail(n);
  return packed;
}

// dL/dX reaches the free columns directly and the constrained ones through the mappings.
void LatentVariableModel::pack_latent_gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> head) const {
  const Index N = X_.rows();
  for (std::size_t k = 0; k < free_dims_.size(); ++k) head.segment(k * N, N) = dX.col(free_dims_[k]);
  auto dA = head.segment(latent_params(), back_constraints_.num_params());
  dA.setZero();
  back_constraints_.gradient(dX, dA);
}

Eigen::VectorXd LatentVariableModel::full_params() const {
  Eigen::VectorXd p(full_num_params());
  const Index N = X_.rows();
  for (std::size_t k = 0; k < free_dims_.size(); ++k) p.segment(k * N, N) = X_.col(free_dims_[k]);
  Index o = latent_params();
  p.segment(o, back_constraints_.num_params()) = back_constraints_.params();
  o += back_constraints_.num_params();
  for (auto& t : terms_) {
    p.segment(o, t->num_params()) = t->params();
    o += t->num_params();
  }
  return p;
}

void LatentVariableModel::set_full_params(const Eigen::VectorXd& theta) {
  if (theta.size() != full_num_params())
    throw Error("model: parameter vector has " + std::to_string(theta.size()) + " entries, expected " +
                std::to_string(full_num_params()));
  const Index N = X_.rows();
  for (std::size_t k = 0; k < free_dims_.size(); ++k) X_.col(free_dims_[k]) = theta.segment(k * N, N);
  Index o = latent_params();
  if (!back_constraints_.empty()) {
    back_constraints_.set_params(theta.segment(o, back_constraints_.num_params()));
    back_constraints_.map(X_);
    o += back_constraints_.num_params();
  }
  for (auto& t : terms_) {
    t->set_params(theta.segment(o, t->num_params()));
    o += t->num_params();
  }
}

std::vector<std::string> LatentVariableModel::full_param_names() const {
  std::vector<std::string> n;
  for (int d : free_dims_)
    for (Index i = 0; i < X_.rows(); ++i) n.push_back("X[" + std::to_string(i) + "," + std::to_string(d) + "]");
  for (auto& s : back_constraints_.param_names()) n.push_back("back_constraint." + s);
  for (auto& t : terms_)
    for (auto& s : t->param_names()) n.push_back(t->name() + "." + s);
  return n;
}

double LatentVariableModel::full_objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  set_full_params(theta);
  prepare_terms(grad != nullptr);
  double value = 0;
  if (!grad) {
    Eigen::VectorXd none;
    for (auto& t : terms_) value += t->evaluate(X_, nullptr, none);
    return value;
  }
  grad->resize(theta.size());
  dX_.setZero(X_.rows(), X_.cols());
  Index o = latent_params() + back_constraints_.num_params();
  for (auto& t : terms_) {
    value += t->evaluate(X_, &dX_, grad->segment(o, t->num_params()));
    o += t->num_params();
  }
  pack_latent_gradient(dX_, grad->head(latent_params() + back_constraints_.num_params()));
  return value;
}

// The terms' costly parts at once (objective_term.h, prepare()); the first failure in term
// order is thrown, as evaluating one term after another would have.
void LatentVariableModel::prepare_terms(bool with_gradient) {
  std::vector<std::function<void()>> tasks;
  for (auto& t : terms_) t->prepare(X_, with_gradient, tasks);
  if (tasks.empty()) return;
  backend_.finish();  // what this thread queued (set_params' writes) before other threads read it
  try {
    run_concurrently_or_throw(tasks);
  } catch (...) {
    for (auto& t : terms_) t->discard_prepared();
    throw;
  }
}

// Without fixed parameters the free vector is the full one, untouched.
Index LatentVariableModel::num_params() const { return fixed_.empty() ? full_num_params() : fixed_.num_free(); }

Eigen::VectorXd LatentVariableModel::params() const {
  return fixed_.empty() ? full_params() : fixed_.gather(full_params());
}

void LatentVariableModel::set_params(const Eigen::VectorXd& theta) {
  if (fixed_.empty()) return set_full_params(theta);
  Eigen::VectorXd full = full_params();
  fixed_.scatter(theta, full);
  set_full_params(full);
}

std::vector<std::string> LatentVariableModel::param_names() const {
  auto names = full_param_names();
  if (fixed_.empty()) return names;
  return fixed_.free_names(names);
}

double LatentVariableModel::objective(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  if (fixed_.empty()) return full_objective(theta, grad);
  Eigen::VectorXd full = full_params(), full_grad;
  fixed_.scatter(theta, full);
  const double value = full_objective(full, grad ? &full_grad : nullptr);
  if (grad) *grad = fixed_.gather(full_grad);
  return value;
}

void LatentVariableModel::fix(const std::string& pattern) { fixed_.fix(pattern, full_param_names()); }

void LatentVariableModel::refresh_fixed() {
  if (!fixed_.empty()) fixed_.index(full_param_names());
}

std::vector<std::pair<std::string, double>> LatentVariableModel::term_values() {
  std::vector<std::pair<std::string, double>> v;
  Eigen::VectorXd none;
  for (auto& t : terms_) v.emplace_back(t->name(), t->evaluate(X_, nullptr, none));
  return v;
}

void LatentVariableModel::predict(const Eigen::MatrixXd& Xs, Eigen::MatrixXd& mean_raw, Eigen::VectorXd& variance) {
  Eigen::MatrixXd mean;
  mapping_->predict(X_, Xs, mean, variance);
  mean_raw = (mean.array().rowwise() / norm_.scale.transpose().array()).rowwise() + norm_.bias.transpose().array();
}

Archive LatentVariableModel::to_archive() const {
  Archive a;
  a.put("format.writer", std::string("tclvm ") + TCLVM_VERSION);  // from CMake's project()
  a.put("model.kind", std::string("gplvm"));
  a.put("model.latent_dim", std::int64_t(config_.latent_dim));
  a.put("model.inducing", std::int64_t(config_.inducing));
  a.put("model.tie_inducing", std::int64_t(config_.tie_inducing));
  a.put("model.inducing_placement", to_string(config_.inducing_placement));
  a.put("model.init", to_string(config_.init));
  a.put("model.seed", std::int64_t(config_.seed));
  a.put("data.Y", Y_);
  a.put("data.bias", Eigen::MatrixXd(norm_.bias));
  a.put("data.scale", Eigen::MatrixXd(norm_.scale));
  if (norm_.pose_frame != PoseFrame::World) a.put("data.pose_frame", to_string(norm_.pose_frame));
  if (!norm_.bvh_hierarchy.empty()) a.put("data.bvh_hierarchy", norm_.bvh_hierarchy);
  a.put("latent.X", X_);
  save_back_constraints(a, back_constraints_);
  std::vector<std::string> names, kinds;
  for (auto& t : terms_) {
    names.push_back(t->name());
    kinds.push_back(t->kind());
    t->save(a);
  }
  a.put_lines("terms.names", names);
  a.put_lines("terms.kinds", kinds);
  if (!fixed_.empty()) a.put_lines("parameters.fixed", fixed_.names());
  a.put("training.iterations", training.iterations);
  a.put("training.objective", training.objective);
  a.put("training.segment_length", training.segment_length);
  a.put("training.termination", training.termination);
  a.put("training.dynamics_fit", training.dynamics_fit);
  a.put("training.optimiser", training.optimiser);
  return a;
}

void LatentVariableModel::set_bvh_hierarchy(const std::string& hierarchy) {
  const mocap::Bvh h = mocap::parse_bvh(hierarchy, "BVH hierarchy");
  if (h.channel_count() != Y_.cols())
    throw Error("model: the BVH hierarchy has " + std::to_string(h.channel_count()) + " channels, the data " +
                std::to_string(Y_.cols()) + " columns");
  if (norm_.pose_frame != PoseFrame::World) throw Error("model: BVH pose vectors are in the world frame only");
  norm_.bvh_hierarchy = hierarchy;
}

void LatentVariableModel::save(const std::string& path) const { to_archive().save(path); }

std::unique_ptr<LatentVariableModel> LatentVariableModel::load(compute::Backend& backend, const std::string& path) {
  return from_archive(backend, Archive::load(path));
}


std::unique_ptr<LatentVariableModel> LatentVariableModel::from_archive(compute::Backend& backend, const Archive& a) {
  if (a.string("model.kind") != "gplvm")
    throw Error(a.source() + ": model.kind '" + a.string("model.kind") + "' (this build reads: gplvm)");
  validate_model_archive(a);
  try {
    return rebuild(backend, a);
  } catch (const Error& e) {
    // What the constructors find beyond the validation ("set_X with 2612x3 ...") still
    // names the file it came from.
    const std::string what = e.what();
    if (what.rfind(a.source() + ":", 0) == 0) throw;
    throw Error(a.source() + ": inconsistent model file: " + what);
  }
}

std::unique_ptr<LatentVariableModel> LatentVariableModel::rebuild(compute::Backend& backend, const Archive& a) {
  ModelConfig c;
  c.latent_dim = a.integer("model.latent_dim");
  c.inducing = a.integer("model.inducing");
  c.tie_inducing = a.integer("model.tie_inducing") != 0;
  c.init = parse_initialisation(a.string("model.init"), a.source() + ": record 'model.init'");
  c.seed = static_cast<unsigned>(a.integer("model.seed"));
  c.mapping.approx = parse_approximation(a.string("mapping.approx"), a.source() + ": record 'mapping.approx'");
  c.mapping.kernel = a.string("mapping.kernel");
  c.mapping.hyperprior = a.integer("mapping.hyperprior") != 0;
  c.mapping.beta = a.scalar("mapping.initial_beta");
  const auto names = a.lines("terms.names");  // one term of each kind, the mapping first: validated
  const auto kinds = a.lines("terms.kinds");
  c.x_prior_variance = 0;  // rebuilt from the file's terms below
  Normalisation n{a.vector("data.bias"), a.vector("data.scale")};
  if (a.has("data.pose_frame"))  // files before it hold world-frame rows
    n.pose_frame = parse_pose_frame(a.string("data.pose_frame"), a.source() + ": record 'data.pose_frame'");
  if (a.has("data.bvh_hierarchy")) n.bvh_hierarchy = a.string("data.bvh_hierarchy");  // checked by the validation
  auto m = std::make_unique<LatentVariableModel>(backend, c, a.matrix("data.Y"), n);
  // The frames are the mapping's own record (loaded below); this says how they were chosen.
  // Files written before the placement was a choice have no record: evenly spaced.
  if (a.has("model.inducing_placement"))
    m->config_.inducing_placement = parse_inducing_placement(a.string("model.inducing_placement"),
                                                             a.source() + ": record 'model.inducing_placement'");
  {
    // The saved mappings already reproduce latent.X: install them without refitting.
    m->back_constraints_ = load_back_constraints(a);
    m->free_dims_ = m->back_constraints_.free_dims(static_cast<int>(c.latent_dim));
  }
  m->set_X(a.matrix("latent.X"));
  m->terms_.clear();
  auto mapping = GpMapping::load(backend, a, m->Y_, c.latent_dim);
  m->mapping_ = mapping.get();
  m->terms_.push_back(std::move(mapping));
  for (std::size_t i = 1; i < names.size(); ++i) {
    if (kinds[i] == "gaussian_prior") {
      m->terms_.push_back(GaussianPrior::load(a, names[i]));
      m->config_.x_prior_variance = static_cast<GaussianPrior&>(*m->terms_.back()).variance();
    } else if (kinds[i] == "locally_linear") {
      m->terms_.push_back(LocallyLinearTerm::load(a));
    } else if (kinds[i] == "gpdm") {
      m->terms_.push_back(GpdmPrior::load(backend, a, m->X_));
    } else {
      throw Error(a.source() + ": term '" + names[i] + "' has kind '" + kinds[i] +
                  "', which this build cannot rebuild (known: gp_mapping, gaussian_prior, locally_linear, gpdm)");
    }
  }
  // Files before fixing existed have no record: nothing fixed.
  if (a.has("parameters.fixed"))
    for (const auto& n : a.lines("parameters.fixed")) m->fixed_.fix(n, m->full_param_names());
  m->training.iterations = a.integer("training.iterations");
  m->training.objective = a.scalar("training.objective");
  m->training.segment_length = a.integer("training.segment_length");
  m->training.termination = a.string("training.termination");
  // Files written before the dynamics fit existed have no record: not done.
  if (a.has("training.dynamics_fit")) m->training.dynamics_fit = a.integer("training.dynamics_fit");
  // Files written before the own L-BFGS engine have no record (NLopt trained them).
  if (a.has("training.optimiser")) m->training.optimiser = a.string("training.optimiser");
  return m;
}

void require_world_pose_frame(const LatentVariableModel& m, const std::string& path, const std::string& who) {
  if (m.normalisation().pose_frame != PoseFrame::World)
    throw Error(path + ": the model's poses are in the " + to_string(m.normalisation().pose_frame) +
                " frame (--pose-frame of figures or tclvm train); " + who + " reads the pose vector as given: train it with --pose-frame world");
}

}  // namespace tclvm::model
