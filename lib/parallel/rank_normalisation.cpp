#include "parallel/rank_normalisation.h"

namespace tclvm::parallel {

namespace {
class MpiColumnReduction final : public data::ColumnReduction {
 public:
  explicit MpiColumnReduction(const MpiWorld& world) : world_(world) {}
  void sum(double* data, std::size_t n) override { world_.sum(data, n); }
  void max(double* data, std::size_t n) override { world_.max(data, n); }

 private:
  const MpiWorld& world_;
};
}  // namespace

data::Normalisation fit_normalisation(const MpiWorld& world, const Eigen::MatrixXd& mine) {
  MpiColumnReduction reduce(world);
  return data::Normalisation::fit_parts(mine, world.sum_before(mine.rows()), reduce);
}

}  // namespace tclvm::parallel
