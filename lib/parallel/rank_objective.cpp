#include "parallel/rank_objective.h"

#include "priors/gpdm_prior.h"
#include "util/error.h"

namespace tclvm::parallel {

ModelShape ModelShape::of(model::LatentVariableModel& m) {
  const auto unsupported = [](const std::string& what) {
    return Error("training over MPI ranks splits the data by rows; " + what +
                 " links rows across the split and is not supported there. Over MPI ranks tclvm trains the FITC "
                 "mapping (any --kernel, tied or --free-inducing points, with or without the hyperprior) with the "
                 "N(0, I) latent prior, --no-latent-prior or the FITC GPDM dynamics (--dynamics gp-fitc), any "
                 "--back-constraint (evaluated on rank 0), --fix and --resume with any number of ranks; train this "
                 "model in one process (without mpirun)");
  };
  model::GpMapping& g = m.mapping();
  if (g.config().approx != model::Approximation::Fitc) throw unsupported("the exact GP mapping (--approx full)");
  if (g.learns_scales())
    throw Error("training over MPI ranks: learned output scales (--learn-scales) are not split across ranks yet; "
                "train this model in one process (without mpirun)");
  ModelShape s;
  std::int64_t offset = m.X().size() + g.num_params();  // of the terms after the mapping
  for (std::size_t t = 1; t < m.terms().size(); ++t) {
    model::ObjectiveTerm& term = *m.terms()[t];
    if (const auto* prior = dynamic_cast<const model::GaussianPrior*>(&term)) {
      s.x_prior_variance = prior->variance();
    } else if (auto* gpdm = dynamic_cast<model::GpdmPrior*>(&term)) {
      if (gpdm->config().approx != model::Approximation::Fitc)
        throw unsupported("the exact GP dynamics (--dynamics gp; --dynamics gp-fitc splits by sequences)");
      s.dynamics = DynamicsShape::of(*gpdm, offset);
    } else {
      throw unsupported(term.kind() == "locally_linear" ? std::string("the locally linear (LLE) prior")
                                                        : "the '" + term.name() + "' term");
    }
    offset += term.num_params();
  }
  s.N = m.X().rows();
  s.q = m.X().cols();
  s.M = g.Z().rows();
  for (const Index i : g.tied_indices()) s.tied.push_back(i);
  s.kernel = g.config().kernel;
  s.hyperprior = g.config().hyperprior;
  s.jitter = g.likelihood().jitter();
  // Fixed ones included (DistributedObjective packs them), every latent column explicit:
  // rank 0 maps the back-constrained ones (DistributedObjective::map_back_constraints).
  s.num_params = m.latent_layout_size();
  s.mapping_params = (s.tied.empty() ? s.M * s.q : 0) + g.kernel().num_params() + 1;
  std::int64_t expected = s.N * s.q + s.mapping_params;
  if (s.dynamics)
    for (const auto& a : s.dynamics->activities) expected += a.num_free;
  if (s.num_params != expected)
    throw Error("training over MPI ranks: the model has " + std::to_string(s.num_params) +
                " parameters where its layout gives " + std::to_string(expected));
  return s;
}

RankObjective::RankObjective(compute::Backend& backend, const ModelShape& shape, const Eigen::MatrixXd& Y,
                             Index row_begin, likelihood::RowShare& share, const RowShareFactory& dynamics_shares)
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
  if (shape.dynamics) {
    if (!dynamics_shares) throw Error("RankObjective: a model with dynamics needs their row shares");
    dynamics_ = std::make_unique<RankDynamics>(backend, *shape.dynamics, shape.N, shape.q, row_begin, n_, dynamics_shares);
  }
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
  // The mapping's own layout: [Z | kernel log-params | log beta], the last two after Z (if
  // free) in theta.
  const Index shared_at = N * q + (tied ? 0 : Mq), shared = shape_.mapping_params - (tied ? 0 : Mq);
  mapping_params_.resize(Mq + shared);
  mapping_params_.head(Mq) = Eigen::Map<const Eigen::VectorXd>(Z_.data(), Mq);
  mapping_params_.tail(shared) = theta.segment(shared_at, shared);
  mapping_->set_params(mapping_params_);
  Eigen::VectorXd none;
  if (!grad)
    return mapping_->evaluate(X_, nullptr, none) + (prior_ ? prior_->evaluate(X_, nullptr, none) : 0.0) +
           (dynamics_ ? dynamics_->evaluate(theta, X_, nullptr, nullptr) : 0.0);

  grad->setZero(theta.size());
  dX_.setZero(n_, q);
  dmapping_.resize(mapping_params_.size());
  double value = mapping_->evaluate(X_, &dX_, dmapping_);
  if (prior_) value += prior_->evaluate(X_, &dX_, none);
  if (dynamics_) value += dynamics_->evaluate(theta, X_, &dX_, grad);
  Eigen::Map<Eigen::MatrixXd> dXall(grad->data(), N, q);
  dXall.middleRows(row_begin_, n_) += dX_;  // += : the dynamics' inducing rows may be there already
  const Eigen::Map<const Eigen::MatrixXd> dZ(dmapping_.data(), M, q);
  if (tied)  // Z = X[tied]: its gradient reaches those rows of X (on every rank: the parts add)
    for (Index j = 0; j < M; ++j) dXall.row(shape_.tied[j]) += dZ.row(j);
  else
    grad->segment(N * q, Mq) = dmapping_.head(Mq);
  grad->segment(shared_at, shared) = dmapping_.tail(shared);
  return value;
}

void RankObjective::record_jitters(model::LatentVariableModel& m) {
  m.mapping().likelihood().set_jitter(mapping_->likelihood().jitter());
  if (!dynamics_) return;
  auto* prior = m.find_term<model::GpdmPrior>();
  if (!prior) throw Error("RankObjective::record_jitters: the model has no dynamics, the ranks do");
  const std::vector<double> j = dynamics_->jitters();
  for (std::size_t k = 0; k < j.size(); ++k)
    prior->activity_mapping(shape_.dynamics->activities[k].name).likelihood().set_jitter(j[k]);
}

bool RankObjective::jitter_grew() {
  return mapping_->likelihood().jitter_grew() || (dynamics_ && dynamics_->jitter_grew());
}

}  // namespace tclvm::parallel
