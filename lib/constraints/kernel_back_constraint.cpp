#include "constraints/kernel_back_constraint.h"

#include "compute/cpu/cpu_backend.h"
#include "covariance/transition.h"
#include "util/error.h"
#include "util/parameters.h"

namespace tclvm::constraints {

namespace {
// The similarity block between two feature sets, without white noise (cross never has it).
Eigen::MatrixXd similarity_block(const covariance::Covariance& k, const Eigen::MatrixXd& A,
                                 const Eigen::MatrixXd& B) {
  compute::CpuBackend cpu;
  auto a = cpu.upload(A);
  auto b = cpu.upload(B);
  auto K = cpu.allocate(A.rows(), B.rows());
  k.cross(cpu, a, b, K);
  return cpu.download(K);
}
}  // namespace

void KernelBackConstraint::check_term(const Eigen::MatrixXd& F, const covariance::Covariance* k, Index t) const {
  const std::string which = "kernel back-constraint term " + std::to_string(t);
  if (!k) throw Error(which + ": no similarity given");
  if (F.rows() == 0) throw Error(which + ": empty feature matrix");
  if (t > 0 && F.rows() != F_.rows())
    throw Error(which + ": features have " + std::to_string(F.rows()) + " rows, term 0 has " +
                std::to_string(F_.rows()));
  if (F.cols() != k->input_dim())
    throw Error(which + ": features have " + std::to_string(F.cols()) + " columns but the similarity " +
                k->name() + " takes " + std::to_string(k->input_dim()));
  if (!F.allFinite()) throw Error(which + ": features contain NaN or Inf");
}

KernelBackConstraint::KernelBackConstraint(std::vector<int> dims, Eigen::MatrixXd features,
                                           std::unique_ptr<covariance::Covariance> similarity)
    : BackConstraint(std::move(dims)), F_(std::move(features)), similarity_(std::move(similarity)) {
  if (dims_.empty()) throw Error("kernel back-constraint: no latent dimensions given");
  if (!similarity_) throw Error("kernel back-constraint: no similarity given");
  if (F_.rows() == 0) throw Error("kernel back-constraint: empty feature matrix");
  if (F_.cols() != similarity_->input_dim())
    throw Error("kernel back-constraint: features have " + std::to_string(F_.cols()) +
                " columns but the similarity " + similarity_->name() + " takes " +
                std::to_string(similarity_->input_dim()));
  if (!F_.allFinite()) throw Error("kernel back-constraint: features contain NaN or Inf");
  K_ = similarity_block(*similarity_, F_, F_);
  A_ = Eigen::MatrixXd::Zero(F_.rows(), static_cast<Index>(dims_.size()));
  b_ = Eigen::VectorXd::Zero(static_cast<Index>(dims_.size()));
}

KernelBackConstraint::KernelBackConstraint(std::vector<int> dims, std::vector<SimilarityTerm> terms,
                                           Combination combination)
    : BackConstraint(std::move(dims)), combination_(combination) {
  if (dims_.empty()) throw Error("kernel back-constraint: no latent dimensions given");
  if (terms.empty()) throw Error("kernel back-constraint: no similarity terms given");
  F_ = std::move(terms[0].features);
  similarity_ = std::move(terms[0].similarity);
  check_term(F_, similarity_.get(), 0);
  for (std::size_t t = 1; t < terms.size(); ++t) {
    check_term(terms[t].features, terms[t].similarity.get(), static_cast<Index>(t));
    extra_.push_back(std::move(terms[t]));
  }
  if (combination_ == Combination::TransitionsReplace) {
    for (Index t = 0; t < num_terms(); ++t)
      if (dynamic_cast<const covariance::TransitionSimilarity*>(&term_similarity(t))) {
        if (transition_term_ >= 0)
          throw Error("kernel back-constraint: transitions replacing the others needs one transition similarity, "
                      "terms " + std::to_string(transition_term_) + " and " + std::to_string(t) + " are");
        transition_term_ = t;
      }
    if (transition_term_ < 0)
      throw Error("kernel back-constraint: transitions replacing the others needs a transition similarity term, "
                  "none of the " + std::to_string(num_terms()) + " is");
  }
  std::vector<Eigen::MatrixXd> rows;
  for (Index t = 0; t < num_terms(); ++t) rows.push_back(term_features(t));
  K_ = similarity_to_training(rows);
  A_ = Eigen::MatrixXd::Zero(F_.rows(), static_cast<Index>(dims_.size()));
  b_ = Eigen::VectorXd::Zero(static_cast<Index>(dims_.size()));
}

KernelBackConstraint::KernelBackConstraint(const KernelBackConstraint& o)
    : BackConstraint(o.dims_), F_(o.F_), similarity_(o.similarity_->clone()), combination_(o.combination_),
      transition_term_(o.transition_term_), K_(o.K_), A_(o.A_), b_(o.b_) {
  for (const auto& t : o.extra_) extra_.push_back({t.features, t.similarity->clone()});
}

Eigen::MatrixXd KernelBackConstraint::similarity_to_training(const std::vector<Eigen::MatrixXd>& rows) const {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(rows[0].rows(), F_.rows());
  for (Index t = 0; t < num_terms(); ++t)
    if (t != transition_term_) K += similarity_block(term_similarity(t), rows[t], term_features(t));
  if (transition_term_ >= 0) {
    const auto& tr = dynamic_cast<const covariance::TransitionSimilarity&>(term_similarity(transition_term_));
    const Eigen::VectorXd g_rows = tr.gate(rows[transition_term_]), g = tr.gate(term_features(transition_term_));
    K = g_rows.asDiagonal() * K * g.asDiagonal();
    K += similarity_block(tr, rows[transition_term_], term_features(transition_term_));
  }
  return K;
}

const Eigen::MatrixXd& KernelBackConstraint::term_features(Index t) const {
  if (t < 0 || t >= num_terms())
    throw Error(name() + ": term " + std::to_string(t) + " of " + std::to_string(num_terms()));
  return t == 0 ? F_ : extra_[t - 1].features;
}

const covariance::Covariance& KernelBackConstraint::term_similarity(Index t) const {
  if (t < 0 || t >= num_terms())
    throw Error(name() + ": term " + std::to_string(t) + " of " + std::to_string(num_terms()));
  return t == 0 ? *similarity_ : *extra_[t - 1].similarity;
}

std::unique_ptr<BackConstraint> KernelBackConstraint::clone() const {
  return std::make_unique<KernelBackConstraint>(*this);
}

std::string KernelBackConstraint::name() const {
  // TransitionsReplace: "kernel(periodic|transition)", the others gated by the transitions.
  std::string s = "kernel(";
  bool first = true;
  for (Index t = 0; t < num_terms(); ++t)
    if (t != transition_term_) {
      s += (first ? "" : "+") + term_similarity(t).name();
      first = false;
    }
  if (transition_term_ >= 0) s += "|" + term_similarity(transition_term_).name();
  return s + ")";
}

Eigen::VectorXd KernelBackConstraint::params() const {
  Eigen::VectorXd p(num_params());
  p << A_.reshaped(), b_;
  return p;
}

void KernelBackConstraint::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, num_params());
  A_.reshaped() = p.head(A_.size());
  b_ = p.tail(b_.size());
}

std::vector<std::string> KernelBackConstraint::param_names() const {
  std::vector<std::string> names;
  const std::string prefix = "kbr" + std::to_string(dims_.front()) + ".";
  append_entry_names(names, prefix + "a", A_.rows(), A_.cols());
  append_entry_names(names, prefix + "b", b_.size());
  return names;
}

Eigen::MatrixXd KernelBackConstraint::do_map() const { return (K_ * A_).rowwise() + b_.transpose(); }

void KernelBackConstraint::do_gradient(const Eigen::MatrixXd& G, Eigen::Ref<Eigen::VectorXd> dparams) const {
  dparams.head(A_.size()) += (K_.transpose() * G).reshaped();
  dparams.tail(b_.size()) += G.colwise().sum().transpose();
}

void KernelBackConstraint::fit(const Eigen::MatrixXd& X0) {
  if (X0.rows() != F_.rows()) throw Error(name() + ": fit target has the wrong number of rows");
  Eigen::MatrixXd target(F_.rows(), static_cast<Index>(dims_.size()));
  for (std::size_t j = 0; j < dims_.size(); ++j) target.col(j) = X0.col(dims_[j]);
  b_ = target.colwise().mean().transpose();
  target.rowwise() -= b_.transpose();
  // Where the transitions replace the other similarities they pin every contact of a set to
  // one point, which the start (PCA's) puts apart: that part of the target the mapping
  // cannot represent, and at ridge 1e-6 its near-null directions came back amplified
  // (weights of 5e5 on two one-cycle trials, against 1e2 for the sum's). 1e-3 keeps them
  // at the sum's scale.
  const double ridge = combination_ == Combination::TransitionsReplace ? 1e-3 : 1e-6;
  Eigen::MatrixXd R = K_;
  R.diagonal().array() += ridge * K_.diagonal().mean();
  A_ = R.ldlt().solve(target);
}

Eigen::MatrixXd KernelBackConstraint::map_new(const Eigen::MatrixXd& features) const {
  Index cols = F_.cols();
  for (const auto& t : extra_) cols += t.features.cols();
  if (features.cols() != cols)
    throw Error(name() + ": new features have " + std::to_string(features.cols()) +
                " columns, expected " + std::to_string(cols) + " (the terms' features side by side)");
  std::vector<Eigen::MatrixXd> rows;
  for (Index t = 0, at = 0; t < num_terms(); at += term_features(t).cols(), ++t)
    rows.push_back(features.middleCols(at, term_features(t).cols()));
  return (similarity_to_training(rows) * A_).rowwise() + b_.transpose();
}

}  // namespace tclvm::constraints
