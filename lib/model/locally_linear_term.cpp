#include "model/locally_linear_term.h"

#include "util/error.h"

namespace tclvm::model {

void LocallyLinearTerm::save(Archive& a) const {
  const std::string p = name() + ".";
  a.put(p + "kind", kind());
  a.put(p + "sigma2", prior_.sigma2());
  std::vector<std::int64_t> dims(prior_.dims().begin(), prior_.dims().end());
  a.put_ints(p + "dims", dims);
  for (std::size_t k = 0; k < dims.size(); ++k) {
    const auto& W = prior_.weights()[k];
    std::vector<std::int64_t> rows, cols;
    Eigen::MatrixXd values(W.nonZeros(), 1);
    Index n = 0;
    for (Index c = 0; c < W.outerSize(); ++c)
      for (priors::SparseMatrix::InnerIterator it(W, c); it; ++it) {
        rows.push_back(it.row());
        cols.push_back(it.col());
        values(n++, 0) = it.value();
      }
    const std::string w = p + "W" + std::to_string(k) + ".";
    a.put(w + "size", std::int64_t(W.rows()));
    a.put_ints(w + "rows", rows);
    a.put_ints(w + "cols", cols);
    a.put(w + "values", values);
  }
}

std::unique_ptr<LocallyLinearTerm> LocallyLinearTerm::load(const Archive& a) {
  const std::string p = "lle.";
  const auto dims64 = a.ints(p + "dims");
  std::vector<int> dims(dims64.begin(), dims64.end());
  std::vector<priors::SparseMatrix> weights;
  for (std::size_t k = 0; k < dims.size(); ++k) {
    const std::string w = p + "W" + std::to_string(k) + ".";
    const Index n = a.integer(w + "size");
    const auto rows = a.ints(w + "rows"), cols = a.ints(w + "cols");
    const Eigen::VectorXd values = a.vector(w + "values");
    if (rows.size() != cols.size() || static_cast<Index>(rows.size()) != values.size())
      throw Error(a.source() + ": " + w + "rows/cols/values have different lengths");
    std::vector<Eigen::Triplet<double>> t;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      if (rows[i] < 0 || rows[i] >= n || cols[i] < 0 || cols[i] >= n)
        throw Error(a.source() + ": " + w + "entry " + std::to_string(i) + " outside the " +
                    std::to_string(n) + " x " + std::to_string(n) + " matrix");
      t.emplace_back(rows[i], cols[i], values[i]);
    }
    priors::SparseMatrix W(n, n);
    W.setFromTriplets(t.begin(), t.end());
    weights.push_back(std::move(W));
  }
  return std::make_unique<LocallyLinearTerm>(
      priors::LocallyLinearPrior(std::move(dims), std::move(weights), a.scalar(p + "sigma2")));
}

}  // namespace tclvm::model
