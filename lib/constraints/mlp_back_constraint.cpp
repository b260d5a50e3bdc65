#include "constraints/mlp_back_constraint.h"

#include <random>

#include "util/error.h"
#include "util/parameters.h"

namespace tclvm::constraints {

MlpBackConstraint::MlpBackConstraint(std::vector<int> dims, Eigen::MatrixXd features,
                                     int hidden_units, unsigned seed)
    : BackConstraint(std::move(dims)), F_(std::move(features)), seed_(seed) {
  if (hidden_units < 1)
    throw Error("mlp back-constraint: hidden units must be >= 1, got " + std::to_string(hidden_units));
  if (dims_.empty()) throw Error("mlp back-constraint: no latent dimensions given");
  if (F_.rows() == 0 || F_.cols() == 0) throw Error("mlp back-constraint: empty feature matrix");
  if (!F_.allFinite()) throw Error("mlp back-constraint: features contain NaN or Inf");
  const Index p = F_.cols(), k = static_cast<Index>(dims_.size());
  W1_ = Eigen::MatrixXd::Zero(p, hidden_units);
  b1_ = Eigen::VectorXd::Zero(hidden_units);
  W2_ = Eigen::MatrixXd::Zero(hidden_units, k);
  b2_ = Eigen::VectorXd::Zero(k);
}

std::unique_ptr<BackConstraint> MlpBackConstraint::clone() const {
  return std::make_unique<MlpBackConstraint>(*this);
}

std::string MlpBackConstraint::name() const { return "mlp(H=" + std::to_string(hidden_units()) + ")"; }

Index MlpBackConstraint::num_params() const {
  return W1_.size() + b1_.size() + W2_.size() + b2_.size();
}

Eigen::VectorXd MlpBackConstraint::params() const {
  Eigen::VectorXd p(num_params());
  p << W1_.reshaped(), b1_, W2_.reshaped(), b2_;
  return p;
}

void MlpBackConstraint::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, num_params());
  Index at = 0;
  auto take = [&](auto& m) {
    m.reshaped() = p.segment(at, m.size());
    at += m.size();
  };
  take(W1_);
  take(b1_);
  take(W2_);
  take(b2_);
}

std::vector<std::string> MlpBackConstraint::param_names() const {
  std::vector<std::string> names;
  const std::string prefix = "mlp" + std::to_string(dims_.front()) + ".";
  append_entry_names(names, prefix + "W1", W1_.rows(), W1_.cols());
  append_entry_names(names, prefix + "b1", b1_.size());
  append_entry_names(names, prefix + "W2", W2_.rows(), W2_.cols());
  append_entry_names(names, prefix + "b2", b2_.size());
  return names;
}

Eigen::MatrixXd MlpBackConstraint::hidden(const Eigen::MatrixXd& F) const {
  return ((F * W1_).rowwise() + b1_.transpose()).array().tanh().matrix();
}

Eigen::MatrixXd MlpBackConstraint::do_map() const { return (hidden(F_) * W2_).rowwise() + b2_.transpose(); }

void MlpBackConstraint::do_gradient(const Eigen::MatrixXd& G, Eigen::Ref<Eigen::VectorXd> dparams) const {
  const Eigen::MatrixXd Hd = hidden(F_);
  const Eigen::MatrixXd dZ1 = ((G * W2_.transpose()).array() * (1.0 - Hd.array().square())).matrix();
  Index at = 0;
  auto add = [&](const Eigen::MatrixXd& g) {
    dparams.segment(at, g.size()) += g.reshaped();
    at += g.size();
  };
  add(F_.transpose() * dZ1);
  add(dZ1.colwise().sum().transpose());
  add(Hd.transpose() * G);
  add(G.colwise().sum().transpose());
}

void MlpBackConstraint::fit(const Eigen::MatrixXd& X0) {
  if (X0.rows() != F_.rows()) throw Error(name() + ": fit target has the wrong number of rows");
  std::mt19937 rng(seed_);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double w_scale = 1.0 / std::sqrt(static_cast<double>(F_.cols()));
  for (Index i = 0; i < W1_.size(); ++i) W1_.data()[i] = w_scale * normal(rng);
  for (Index i = 0; i < b1_.size(); ++i) b1_[i] = normal(rng);
  Eigen::MatrixXd A(F_.rows(), W1_.cols() + 1);
  A << hidden(F_), Eigen::VectorXd::Ones(F_.rows());
  Eigen::MatrixXd target(F_.rows(), static_cast<Index>(dims_.size()));
  for (std::size_t j = 0; j < dims_.size(); ++j) target.col(j) = X0.col(dims_[j]);
  const Eigen::MatrixXd sol = A.colPivHouseholderQr().solve(target);
  W2_ = sol.topRows(W1_.cols());
  b2_ = sol.bottomRows(1).transpose();
}

Eigen::MatrixXd MlpBackConstraint::map_new(const Eigen::MatrixXd& features) const {
  if (features.cols() != F_.cols())
    throw Error(name() + ": new features have " + std::to_string(features.cols()) +
                " columns, expected " + std::to_string(F_.cols()));
  return (hidden(features) * W2_).rowwise() + b2_.transpose();
}

}  // namespace tclvm::constraints
