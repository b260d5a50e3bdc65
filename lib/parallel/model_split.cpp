#include "parallel/model_split.h"

#include <algorithm>

#include "util/error.h"

namespace tclvm::parallel {

namespace {
// Rank 0's dynamics shape (or none) onto every rank.
void broadcast(const MpiWorld& w, std::optional<DynamicsShape>& shape) {
  std::int64_t present = w.broadcast(static_cast<std::int64_t>(shape.has_value()));
  if (!present) return;
  if (!shape) shape.emplace();
  DynamicsShape& d = *shape;
  std::vector<std::int64_t> ints{d.offset, d.difference, d.hyperprior, static_cast<std::int64_t>(d.activities.size())};
  w.broadcast(ints);
  d.offset = ints[0], d.difference = ints[1] != 0, d.hyperprior = ints[2] != 0;
  w.broadcast(&d.start_variance, 1);
  w.broadcast(d.kernel);
  std::vector<std::int64_t> starts, lengths;
  std::string labels;  // one a line
  for (const auto& q : d.sequences) {
    starts.push_back(q.start);
    lengths.push_back(q.length);
    labels += q.activity + '\n';
  }
  w.broadcast(starts);
  w.broadcast(lengths);
  w.broadcast(labels);
  d.sequences.clear();
  for (std::size_t i = 0, at = 0; i < starts.size(); ++i) {
    const std::size_t nl = labels.find('\n', at);
    d.sequences.push_back({starts[i], lengths[i], labels.substr(at, nl - at)});
    at = nl + 1;
  }
  d.activities.resize(static_cast<std::size_t>(ints[3]));
  for (auto& a : d.activities) {
    w.broadcast(a.name);
    w.broadcast(a.inducing_rows);
    std::vector<std::int64_t> sizes{a.M, a.num_free, a.shared_terms_rank};
    w.broadcast(sizes);
    a.M = sizes[0], a.num_free = sizes[1], a.shared_terms_rank = sizes[2];
    Eigen::MatrixXd p = a.params;
    w.broadcast(p);
    a.params = p.col(0);
    w.broadcast(&a.jitter, 1);
  }
}

// Checked on rank 0, before any rank builds its share (rank_dynamics.h): no sequence
// crosses a rank boundary. And which rank adds each activity's shared terms: the one
// holding the activity's first pair.
void assign_dynamics(DynamicsShape& d, const std::vector<std::int64_t>& row_starts) {
  const auto rank_of = [&](std::int64_t row) {
    return static_cast<std::int64_t>(std::upper_bound(row_starts.begin(), row_starts.end(), row) - row_starts.begin()) - 1;
  };
  for (const model::Sequence& q : d.sequences)
    if (rank_of(q.start) != rank_of(q.start + q.length - 1))
      throw Error("split_model: rank " + std::to_string(rank_of(q.start + q.length - 1)) + "'s rows start at " +
                  std::to_string(row_starts[rank_of(q.start + q.length - 1)]) + ", inside the " + q.activity +
                  " sequence at rows [" + std::to_string(q.start) + ", " + std::to_string(q.start + q.length) +
                  "): the dynamics need whole sequences per rank");
  for (auto& a : d.activities)
    for (const model::Sequence& q : d.sequences)
      if (q.activity == a.name && q.length > 1) {
        a.shared_terms_rank = rank_of(q.start);
        break;
      }
}
}  // namespace

ModelSplit split_model(const MpiWorld& w, compute::Backend& backend, model::LatentVariableModel* m,
                       std::vector<std::int64_t> row_starts) {
  ModelShape shape;
  const Eigen::MatrixXd none;
  const Eigen::MatrixXd& Y = m ? m->Y() : none;
  if (w.root()) {
    if (!m) throw Error("split_model: rank 0 needs the model");
    shape = ModelShape::of(*m);
    if (static_cast<int>(row_starts.size()) != w.size() + 1 || row_starts.front() != 0 || row_starts.back() != Y.rows())
      throw Error("split_model: row starts for " + std::to_string(row_starts.size()) + " ranks do not split the " +
                  std::to_string(Y.rows()) + " rows over " + std::to_string(w.size()));
    if (shape.dynamics) assign_dynamics(*shape.dynamics, row_starts);
  }
  std::vector<std::int64_t> ints{shape.N, shape.q, shape.M, shape.num_params, shape.hyperprior ? 1 : 0, Y.cols(),
                                 shape.mapping_params};
  w.broadcast(ints);
  w.broadcast(shape.tied);
  w.broadcast(shape.kernel);
  double reals[2] = {shape.x_prior_variance, shape.jitter};
  w.broadcast(reals, 2);
  w.broadcast(row_starts);
  broadcast(w, shape.dynamics);
  shape.N = ints[0], shape.q = ints[1], shape.M = ints[2], shape.num_params = ints[3];
  shape.mapping_params = ints[6];
  shape.hyperprior = ints[4] != 0;
  shape.x_prior_variance = reals[0], shape.jitter = reals[1];
  ModelSplit s;
  s.row_starts = std::move(row_starts);
  const Eigen::MatrixXd mine = w.scatter_rows(Y, s.row_starts, static_cast<Eigen::Index>(ints[5]));
  s.row_share = std::make_unique<MpiRowShare>(w);
  const RowShareFactory dynamics_shares = [&w](std::int64_t rank) {
    return std::make_unique<MpiRowShare>(w, static_cast<int>(rank));
  };
  s.share = std::make_unique<RankObjective>(backend, shape, mine, s.row_starts[w.rank()], *s.row_share, dynamics_shares);
  s.objective = std::make_unique<DistributedObjective>(w, *s.share, shape.num_params);
  if (m && !m->back_constraints().empty()) s.objective->map_back_constraints(*m);
  if (m && !m->fixed().empty()) s.objective->hold_fixed(m->fixed(), m->full_params());
  return s;
}

}  // namespace tclvm::parallel
