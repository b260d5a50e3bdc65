#include "parallel/rank_dynamics.h"

#include <cmath>

#include "likelihood/fitc_likelihood.h"
#include "model/kernel_spec.h"
#include "util/error.h"

namespace tclvm::parallel {

DynamicsShape DynamicsShape::of(model::GpdmPrior& prior, std::int64_t offset) {
  const model::DynamicsConfig& c = prior.config();
  if (c.approx != model::Approximation::Fitc)
    throw Error("DynamicsShape: only FITC dynamics split across ranks (the exact GP links every pair)");
  DynamicsShape s;
  s.offset = offset;
  s.difference = c.difference;
  s.start_variance = c.start_variance;
  s.kernel = c.kernel;
  s.hyperprior = c.hyperprior;
  s.sequences = prior.sequences();
  for (const std::string& name : prior.activities()) {
    model::GpMapping& gp = prior.activity_mapping(name);
    const auto& pairs = prior.activity_pairs(name);
    Activity a;
    a.name = name;
    for (const Index j : gp.tied_indices()) a.inducing_rows.push_back(pairs.at(static_cast<std::size_t>(j)).first);
    a.M = gp.tied() ? static_cast<std::int64_t>(gp.tied_indices().size()) : gp.Z().rows();
    a.params = gp.params();
    const model::FixedParameters& held = prior.activity_held(name);
    a.num_free = held.num_free();
    // The ranks take the free entries as the head of params (evaluate() below): say so
    // here, should the prior ever hold out another set.
    const auto names = gp.param_names();
    if (held.free_names(names) != std::vector<std::string>(names.begin(), names.begin() + a.num_free))
      throw Error("DynamicsShape: the dynamics GP of '" + name + "' optimises parameters that are not a head of its list");
    a.jitter = gp.likelihood().jitter();
    s.activities.push_back(std::move(a));
  }
  return s;
}

RankDynamics::RankDynamics(compute::Backend& backend, const DynamicsShape& shape, Index N, Index q, Index row_begin,
                           Index rows, const RowShareFactory& shares)
    : backend_(backend), shape_(shape), N_(N), q_(q), row_begin_(row_begin) {
  const Index row_end = row_begin + rows;
  for (const model::Sequence& s : shape_.sequences) {
    const Index end = s.start + s.length;
    if (end <= row_begin || s.start >= row_end) continue;  // another rank's
    if (s.start < row_begin || end > row_end)
      throw Error("training over MPI ranks: the " + s.activity + " sequence at rows [" + std::to_string(s.start) +
                  ", " + std::to_string(end) + ") is split between ranks (this one holds rows [" +
                  std::to_string(row_begin) + ", " + std::to_string(row_end) +
                  ")); the dynamics need whole sequences per rank");
    sequences_.push_back({s.start - row_begin, s.length, s.activity});
  }
  const std::vector<model::ActivityPairs> mine = model::activity_pairs(sequences_);
  for (std::size_t k = 0; k < shape_.activities.size(); ++k) {
    const DynamicsShape::Activity& sa = shape_.activities[k];
    Activity a;
    a.k = k;
    for (const auto& p : mine)
      if (p.name == sa.name) a.pairs = p.pairs;
    a.share = shares(sa.shared_terms_rank);
    a.jitter = sa.jitter;
    const Index nk = sa.params.size() - (sa.inducing_rows.empty() ? sa.M * q : 0) - 1;
    if (a.pairs.empty()) {  // every rank takes part in every activity's sums, with no pairs of it if need be
      a.kernel = model::make_kernel(shape_.kernel, q);
      a.Zd = backend.allocate(sa.M, q);
    } else {
      model::GpMappingConfig c;
      c.approx = model::Approximation::Fitc;
      c.kernel = shape_.kernel;
      c.hyperprior = shape_.hyperprior;
      c.beta = std::exp(sa.params[sa.params.size() - 1]);
      a.gp = std::make_unique<model::GpMapping>(backend, c, Eigen::MatrixXd::Zero(static_cast<Index>(a.pairs.size()), q),
                                                q, Eigen::MatrixXd::Zero(sa.M, q), std::vector<Index>{});
      a.gp->set_row_share(a.share.get());
      a.gp->likelihood().set_jitter(sa.jitter);
    }
    a.params.resize(sa.M * q + nk + 1);
    activities_.push_back(std::move(a));
  }
}

double RankDynamics::evaluate(const Eigen::VectorXd& theta, const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                              Eigen::VectorXd* grad) {
  const Eigen::Map<const Eigen::MatrixXd> Xall(theta.data(), N_, q_);
  double value = model::start_points(sequences_, X, shape_.start_variance, dX);
  Index o = shape_.offset;
  for (Activity& a : activities_) {
    const DynamicsShape::Activity& sa = shape_.activities[a.k];
    const Index M = sa.M, Mq = M * q_;
    const bool tied = !sa.inducing_rows.empty();
    // Rank 0's parameters of this GP, the optimised head from theta; here Z is always a
    // parameter of the GP, so tied inducing inputs come first, read from X.
    Eigen::VectorXd p1 = sa.params;
    p1.head(sa.num_free) = theta.segment(o, sa.num_free);
    if (tied) {
      Eigen::Map<Eigen::MatrixXd> Z(a.params.data(), M, q_);
      for (Index j = 0; j < M; ++j) Z.row(j) = Xall.row(sa.inducing_rows[static_cast<std::size_t>(j)]);
      a.params.tail(p1.size()) = p1;
    } else {
      a.params = p1;
    }
    if (!a.gp) {
      const Index nk = a.params.size() - Mq - 1;
      a.kernel->set_params(a.params.segment(Mq, nk));
      backend_.write(Eigen::Map<const Eigen::MatrixXd>(a.params.data(), M, q_), a.Zd);
      if (likelihood::FitcLikelihood::take_part_without_rows(backend_, *a.share, a.Zd, *a.kernel, a.jitter, q_,
                                                             dX != nullptr))
        a.jitter_grew = true;
      o += sa.num_free;
      continue;
    }
    a.gp->set_params(a.params);
    model::gather_pairs(a.pairs, X, shape_.difference, a.Xin, a.Xout);
    a.gp->set_outputs(a.Xout);
    if (!dX) {
      Eigen::VectorXd none;
      value += a.gp->evaluate(a.Xin, nullptr, none);
      o += sa.num_free;
      continue;
    }
    a.dXin.setZero(a.Xin.rows(), q_);
    a.dparams.resize(a.params.size());
    value += a.gp->evaluate(a.Xin, &a.dXin, a.dparams);
    model::scatter_pair_gradient(a.pairs, a.dXin, a.gp->output_gradient(), shape_.difference, *dX);
    if (tied) {
      Eigen::Map<Eigen::MatrixXd> dXall(grad->data(), N_, q_);
      const Eigen::Map<const Eigen::MatrixXd> dZ(a.dparams.data(), M, q_);
      for (Index j = 0; j < M; ++j) dXall.row(sa.inducing_rows[static_cast<std::size_t>(j)]) += dZ.row(j);
    }
    grad->segment(o, sa.num_free) += a.dparams.segment(tied ? Mq : 0, sa.num_free);
    o += sa.num_free;
  }
  return value;
}

std::vector<double> RankDynamics::jitters() {
  std::vector<double> j;
  for (Activity& a : activities_) j.push_back(a.gp ? a.gp->likelihood().jitter() : a.jitter);
  return j;
}

bool RankDynamics::jitter_grew() {
  for (Activity& a : activities_)
    if (a.gp ? a.gp->likelihood().jitter_grew() : a.jitter_grew) return true;
  return false;
}

}  // namespace tclvm::parallel
