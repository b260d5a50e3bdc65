#include "constraints/kernel_back_constraint.h"

#include "compute/cpu/cpu_backend.h"
#include "util/error.h"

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

KernelBackConstraint::KernelBackConstraint(const KernelBackConstraint& o)
    : BackConstraint(o.dims_), F_(o.F_), similarity_(o.similarity_->clone()), K_(o.K_), A_(o.A_), b_(o.b_) {}

std::unique_ptr<BackConstraint> KernelBackConstraint::clone() const {
  return std::make_unique<KernelBackConstraint>(*this);
}

std::string KernelBackConstraint::name() const { return "kernel(" + similarity_->name() + ")"; }

Eigen::VectorXd KernelBackConstraint::params() const {
  Eigen::VectorXd p(num_params());
  p << A_.reshaped(), b_;
  return p;
}

void KernelBackConstraint::set_params(const Eigen::VectorXd& p) {
  if (p.size() != num_params())
    throw Error(name() + ": expected " + std::to_string(num_params()) + " parameters, got " +
                std::to_string(p.size()));
  A_.reshaped() = p.head(A_.size());
  b_ = p.tail(b_.size());
}

std::vector<std::string> KernelBackConstraint::param_names() const {
  std::vector<std::string> names;
  const std::string prefix = "kbr" + std::to_string(dims_.front()) + ".";
  for (Index j = 0; j < A_.cols(); ++j)
    for (Index m = 0; m < A_.rows(); ++m)
      names.push_back(prefix + "a[" + std::to_string(m) + "," + std::to_string(j) + "]");
  for (Index j = 0; j < b_.size(); ++j) names.push_back(prefix + "b[" + std::to_string(j) + "]");
  return names;
}

void KernelBackConstraint::map(Eigen::MatrixXd& X) const {
  if (X.rows() != F_.rows())
    throw Error(name() + ": latent matrix has " + std::to_string(X.rows()) + " rows, mapping has " +
                std::to_string(F_.rows()) + " points");
  const Eigen::MatrixXd out = (K_ * A_).rowwise() + b_.transpose();
  for (std::size_t j = 0; j < dims_.size(); ++j) X.col(dims_[j]) = out.col(j);
}

void KernelBackConstraint::gradient(const Eigen::MatrixXd& dX, Eigen::Ref<Eigen::VectorXd> dparams) const {
  if (dparams.size() != num_params())
    throw Error(name() + ": gradient buffer has " + std::to_string(dparams.size()) +
                " entries, expected " + std::to_string(num_params()));
  Eigen::MatrixXd G(F_.rows(), static_cast<Index>(dims_.size()));
  for (std::size_t j = 0; j < dims_.size(); ++j) G.col(j) = dX.col(dims_[j]);
  dparams.head(A_.size()) += (K_.transpose() * G).reshaped();
  dparams.tail(b_.size()) += G.colwise().sum().transpose();
}

void KernelBackConstraint::fit(const Eigen::MatrixXd& X0) {
  if (X0.rows() != F_.rows()) throw Error(name() + ": fit target has the wrong number of rows");
  Eigen::MatrixXd target(F_.rows(), static_cast<Index>(dims_.size()));
  for (std::size_t j = 0; j < dims_.size(); ++j) target.col(j) = X0.col(dims_[j]);
  b_ = target.colwise().mean().transpose();
  target.rowwise() -= b_.transpose();
  Eigen::MatrixXd R = K_;
  R.diagonal().array() += 1e-6 * K_.diagonal().mean();
  A_ = R.ldlt().solve(target);
}

Eigen::MatrixXd KernelBackConstraint::map_new(const Eigen::MatrixXd& features) const {
  if (features.cols() != F_.cols())
    throw Error(name() + ": new features have " + std::to_string(features.cols()) +
                " columns, expected " + std::to_string(F_.cols()));
  return (similarity_block(*similarity_, features, F_) * A_).rowwise() + b_.transpose();
}

}  // namespace tclvm::constraints
