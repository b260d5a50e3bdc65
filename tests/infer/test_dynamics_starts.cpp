// The dynamics' starts (infer/dynamics_starts.h): Viterbi's path is the cheapest of all
// paths of candidates, it follows the dynamics where the frames say nothing, and the
// reconstructions take it as their start.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "covariance/rbf.h"
#include "infer/dynamics_starts.h"
#include "infer/reconstruct.h"
#include "infer/reconstruct_fixture.h"

using namespace tclvm;
using namespace tclvm::infer;
using test::circle;
using test::exact_state;
using test::poses;

namespace {
// The circle model (reconstruct_fixture.h) and a test sequence near its training points (a
// tenth of a step on), whose frames from `from` on have the columns `hidden`.
struct Circle : test::CircleModel {
  DynamicsPredictive dyn{&forward, 1e-4, true};
  Eigen::MatrixXd Y;
  Observed obs;
  Circle(Index T, const std::vector<Index>& hidden, Index from)
      : Y(poses(circle(40, 0.1).topRows(T))), obs(Observed::missing_columns(T, 6, hidden, from)) {}
  // The score of a path of candidates (one index per frame): what Viterbi minimises.
  double path_cost(const Eigen::MatrixXd& cand, const std::vector<Index>& path) const {
    Eigen::MatrixXd X(path.size(), 2);
    double v = 0;
    for (std::size_t t = 0; t < path.size(); ++t) {
      X.row(t) = cand.row(path[t]);
      v += candidate_scores(mapping, 1e-4, Y.row(t), obs.mask.row(t), cand, 0)[path[t]];
    }
    return v + dynamics_negative_log_likelihood(dyn, X, nullptr);
  }
};
}  // namespace

TEST_CASE("dynamics starts: Viterbi's path is the cheapest of every path of candidates", "[infer][reconstruct]") {
  const Circle s(5, {0, 4}, 2);
  Eigen::MatrixXd cand(5, 2);  // every 8th training point
  for (Index j = 0; j < 5; ++j) cand.row(j) = s.Xtr.row(8 * j);
  const Eigen::MatrixXd X = dynamics_candidates(s.mapping, s.dyn, 1e-4, s.Y, s.obs, cand, 0);
  REQUIRE(X.rows() == 5);
  std::vector<Index> chosen;
  for (Index t = 0; t < 5; ++t) {
    Index c = -1;
    for (Index j = 0; j < 5; ++j)
      if ((cand.row(j) - X.row(t)).norm() == 0) c = j;
    REQUIRE(c >= 0);  // every start is a candidate
    chosen.push_back(c);
  }
  // All 5^5 paths, by brute force.
  double best = std::numeric_limits<double>::infinity();
  for (Index code = 0; code < 3125; ++code) {
    std::vector<Index> path;
    for (Index t = 0, c = code; t < 5; ++t, c /= 5) path.push_back(c % 5);
    best = std::min(best, s.path_cost(cand, path));
  }
  const double viterbi = s.path_cost(cand, chosen);
  INFO("Viterbi " << viterbi << ", the best of all paths " << best);
  CHECK(viterbi == Approx(best).epsilon(1e-12));
}

TEST_CASE("dynamics starts follow the dynamics where the frames say nothing, where each frame's best does not",
          "[infer][reconstruct]") {
  // Frames 5..11 have no column at all: every candidate scores alike, so each frame's own
  // best is the first candidate, a jump back round the circle; under the dynamics the path
  // goes on round it, a training point a frame.
  const Circle s(12, {0, 1, 2, 3, 4, 5}, 5);
  const Eigen::MatrixXd own = best_candidates(s.mapping, 1e-4, s.Y, s.obs, s.Xtr, 0);
  const Eigen::MatrixXd path = dynamics_candidates(s.mapping, s.dyn, 1e-4, s.Y, s.obs, s.Xtr, 0);
  for (Index t = 0; t < 12; ++t) {
    INFO("frame " << t);
    CHECK((path.row(t) - s.Xtr.row(t)).norm() == 0);
    if (t >= 5) CHECK((own.row(t) - s.Xtr.row(0)).norm() == 0);
  }
  // The procedures start there when asked.
  ReconstructionOptions o;
  o.noise_variance = 1e-4;
  o.latent_prior_variance = 0;
  o.iterations = 1;
  o.start_dynamics = &s.dyn;
  CHECK((reconstruct_authors(s.mapping, s.dyn, s.Y, s.obs, s.Xtr, o).start - path).norm() == 0);
  CHECK((reconstruct_points(s.mapping, s.Y, s.obs, s.Xtr, o).start - path).norm() == 0);
  o.start_dynamics = nullptr;
  CHECK((reconstruct_authors(s.mapping, s.dyn, s.Y, s.obs, s.Xtr, o).start - own).norm() == 0);
}

TEST_CASE("dynamics starts reject what they cannot use", "[infer][reconstruct][errors]") {
  const Circle s(6, {0}, 3);
  CHECK_THROWS_WITH(dynamics_candidates(s.mapping, {nullptr, 1e-4, true}, 1e-4, s.Y, s.obs, s.Xtr, 0),
                    Catch::Contains("no dynamics model"));
  Observed short_mask = Observed::missing_columns(4, 6, {0}, 2);
  CHECK_THROWS_WITH(dynamics_candidates(s.mapping, s.dyn, 1e-4, s.Y, short_mask, s.Xtr, 0),
                    Catch::Contains("the mask is 4x6, Y 6x6"));
  CHECK_THROWS_WITH(dynamics_candidates(s.mapping, s.dyn, 1e-4, s.Y, s.obs, Eigen::MatrixXd::Zero(3, 3), 0),
                    Catch::Contains("3 candidates of 3 dimensions"));
  CHECK(dynamics_candidates(s.mapping, s.dyn, 1e-4, s.Y.topRows(0), Observed::missing_columns(0, 6, {}, 0), s.Xtr, 0)
            .rows() == 0);
}
