#include "parallel/model_split.h"

#include "util/error.h"

namespace tclvm::parallel {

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
  }
  std::vector<std::int64_t> ints{shape.N, shape.q, shape.M, shape.num_params, shape.hyperprior ? 1 : 0, Y.cols()};
  w.broadcast(ints);
  w.broadcast(shape.tied);
  w.broadcast(shape.kernel);
  double reals[2] = {shape.x_prior_variance, shape.jitter};
  w.broadcast(reals, 2);
  w.broadcast(row_starts);
  shape.N = ints[0], shape.q = ints[1], shape.M = ints[2], shape.num_params = ints[3];
  shape.hyperprior = ints[4] != 0;
  shape.x_prior_variance = reals[0], shape.jitter = reals[1];
  ModelSplit s;
  s.row_starts = std::move(row_starts);
  const Eigen::MatrixXd mine = w.scatter_rows(Y, s.row_starts, static_cast<Eigen::Index>(ints[5]));
  s.row_share = std::make_unique<MpiRowShare>(w);
  s.share = std::make_unique<RankObjective>(backend, shape, mine, s.row_starts[w.rank()], *s.row_share);
  s.objective = std::make_unique<DistributedObjective>(w, *s.share, shape.num_params);
  if (m && !m->fixed().empty()) s.objective->hold_fixed(m->fixed(), m->full_params());
  return s;
}

}  // namespace tclvm::parallel
