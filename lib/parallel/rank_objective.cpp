#include "parallel/rank_objective.h"

#include "util/error.h"

namespace tclvm::parallel {

ModelShape ModelShape::of(model::LatentVariableModel& m) {
  const auto unsupported = [](const std::string& what) {
    return Error("training over MPI ranks splits the data by rows; " + what +
                 " links rows across the split and is not supported there. Over MPI ranks tclvm trains the FITC "
                 "mapping (any --kernel, tied or --free-inducing points, with or without the hyperprior) with the "
                 "N(0, I) latent prior or --no-latent-prior, --fix and --resume with any number of ranks; train this "
                 "model in one process (without mpirun)");
  };
  if (!m.back_constraints().empty()) throw unsupported("a back-constraint (--back-constraint)");
  model::GpMapping& g = m.mapping();
  if (g.config().approx != model::Approximation::Fitc) throw unsupported("the exact GP mapping (--approx full)");
  ModelShape s;
  for (std::size_t t = 1; t < m.terms().size(); ++t) {
    const auto* prior = dynamic_cast<const model::GaussianPrior*>(m.terms()[t].get());
    if (prior) {
      s.x_prior_variance = prior->variance();
      continue;
    }
    const std::string kind = m.terms()[t]->kind();
    throw unsupported(kind == "gpdm" ? std::string("the GPDM dynamics (--dynamics)")
                      : kind == "locally_linear" ? std::string("the locally linear (LLE) prior")
                                                 : "the '" + m.terms()[t]->name() + "' term");
  }
  s.N = m.X().rows();
  s.q = m.X().cols();
  s.M = g.Z().rows();
  for (const Index i : g.tied_indices()) s.tied.push_back(i);
  s.kernel = g.config().kernel;
  s.hyperprior = g.config().hyperprior;
  s.jitter = g.likelihood().jitter();
  s.num_params = m.full_num_params();  // fixed ones included: DistributedObjective packs them
  const std::int64_t expected = s.N * s.q + (s.tied.empty() ? s.M * s.q : 0) + g.kernel().num_params() + 1;
  if (s.num_params != expected)
    throw Error("training over MPI ranks: the model has " + std::to_string(s.num_params) +
                " parameters where its layout gives " + std::to_string(expected));
  return s;
}

RankObjective::RankObjective(compute::Backend& backend, const ModelShape& shape, const Eigen::MatrixXd& Y,
                             Index row_begin, likelihood::RowShare& share)
    : shape_(shape), row_begin_(row_begin), n_(Y.rows()) {
  if (row_begin < 0 || row_begin + n_ > shape.N)
    throw Error("RankObjective: rows [" + std::to_string(row_begin) + ", " + std::to_string(row_begin + n_) +
                ") outside the model's " + std::to_string(shape.N));
  model::GpMappingConfig c;
  c.approx = model::Approximation::Fitc;
  c.kernel = shape.kernel;
  c.hyperprior = shape.hyperprior;
  // Tied or free on rank 0, Z is a free input here: this rank may not hold the tied frames.
  mapping_ = std::make_unique<model::GpMapping>(backend, c, Y, shape.q, Eigen::MatrixXd::Zero(shape.M, shape.q),
                                                std::vector<Index>{});
  mapping_->set_row_share(&share);
  mapping_->likelihood().set_jitter(shape.jitter);
  if (shape.x_prior_variance > 0) prior_ = std::make_unique<model::GaussianPrior>(shape.x_prior_variance);
}

double RankObjective::evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad) {
  const Index N = shape_.N, q = shape_.q, M = shape_.M, Mq = M * q;
  if (theta.size() != shape_.num_params)
    throw Error("RankObjective: theta has " + std::to_string(theta.size()) + " entries, the model " +
                std::to_string(shape_.num_params));
  const Eigen::Map<const Eigen::MatrixXd> Xall(theta.data(), N, q);
  X_ = Xall.middleRows(row_begin_, n_);
  const bool tied = !shape_.tied.empty();
  Z_.resize(M, q);
  if (tied)
    for (Index j = 0; j < M; ++j) Z_.row(j) = Xall.row(shape_.tied[j]);
  else
    Z_ = Eigen::Map<const Eigen::MatrixXd>(theta.data() + N * q, M, q);
  // The mapping's own layout: [Z | kernel log-params | log beta], the last two as theta's tail.
  const Index shared = theta.size() - N * q - (tied ? 0 : Mq);
  mapping_params_.resize(Mq + shared);
  mapping_params_.head(Mq) = Eigen::Map<const Eigen::VectorXd>(Z_.data(), Mq);
  mapping_params_.tail(shared) = theta.tail(shared);
  mapping_->set_params(mapping_params_);
  Eigen::VectorXd none;
  if (!grad) return mapping_->evaluate(X_, nullptr, none) + (prior_ ? prior_->evaluate(X_, nullptr, none) : 0.0);

  dX_.setZero(n_, q);
  dmapping_.resize(mapping_params_.size());
  double value = mapping_->evaluate(X_, &dX_, dmapping_);
  if (prior_) value += prior_->evaluate(X_, &dX_, none);
  grad->setZero(theta.size());
  Eigen::Map<Eigen::MatrixXd> dXall(grad->data(), N, q);
  dXall.middleRows(row_begin_, n_) = dX_;
  const Eigen::Map<const Eigen::MatrixXd> dZ(dmapping_.data(), M, q);
  if (tied)  // Z = X[tied]: its gradient reaches those rows of X (on every rank: the parts add)
    for (Index j = 0; j < M; ++j) dXall.row(shape_.tied[j]) += dZ.row(j);
  else
    grad->segment(N * q, Mq) = dmapping_.head(Mq);
  grad->tail(shared) = dmapping_.tail(shared);
  return value;
}

}  // namespace tclvm::parallel
