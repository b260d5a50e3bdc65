#include <catch2/catch.hpp>

#include <cmath>

#include "data/normalisation.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::data;
using Catch::Matchers::Contains;

TEST_CASE("normalisation: bias is the column mean, scale 1/std with N-1", "[normalisation]") {
  Eigen::MatrixXd Y(4, 2);
  Y << 1, 10, 2, 20, 3, 30, 4, 60;
  const Normalisation n = Normalisation::fit(Y);
  CHECK(n.bias(0) == 2.5);
  CHECK(n.bias(1) == 30);
  CHECK(n.scale(0) == Approx(1.0 / std::sqrt(5.0 / 3.0)).epsilon(1e-15));
  CHECK(n.scale(1) == Approx(1.0 / std::sqrt((400.0 + 100 + 0 + 900) / 3.0)).epsilon(1e-15));
  CHECK(n.constant_columns.empty());
  const Eigen::MatrixXd Z = n.apply(Y);
  CHECK(Z.colwise().mean().norm() < 1e-15);
  // Normalised columns have unit N-1 variance.
  for (int j = 0; j < 2; ++j) CHECK(Z.col(j).squaredNorm() / 3.0 == Approx(1.0).epsilon(1e-14));
  CHECK((n.undo(Z) - Y).cwiseAbs().maxCoeff() < 1e-13);
}

TEST_CASE("normalisation: a constant column gets scale 1, not inf", "[normalisation]") {
  Eigen::MatrixXd Y(3, 3);
  Y << 0.1, 1, 5, 0.1, 2, 5, 0.1, 4, 5;  // 0.1 * 3 / 3 is not exactly 0.1: still constant
  const Normalisation n = Normalisation::fit(Y);
  CHECK(n.scale(0) == 1.0);
  CHECK(n.scale(2) == 1.0);
  CHECK(n.constant_columns == std::vector<int>{0, 2});
  const Eigen::MatrixXd Z = n.apply(Y);
  CHECK(Z.allFinite());
  CHECK(Z.col(2).isZero(0));
  CHECK((n.undo(Z) - Y).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("normalisation: errors name the shapes", "[normalisation]") {
  CHECK_THROWS_WITH(Normalisation::fit(Eigen::MatrixXd::Ones(1, 4)), Contains("at least 2 rows") && Contains("1 x 4"));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Ones(3, 2);
  bad(1, 1) = std::nan("");
  CHECK_THROWS_WITH(Normalisation::fit(bad), Contains("non-finite"));
  const Normalisation n = Normalisation::fit(Eigen::MatrixXd::Random(5, 3));
  CHECK_THROWS_WITH(n.apply(Eigen::MatrixXd::Zero(2, 4)), Contains("2 x 4") && Contains("3 columns"));
  CHECK_THROWS_WITH(n.undo(Eigen::MatrixXd::Zero(2, 2)), Contains("undo") && Contains("2 x 2"));
}

TEST_CASE("normalisation: finite but huge values are refused naming column and row", "[normalisation][hostile]") {
  Eigen::MatrixXd Y = Eigen::MatrixXd::Random(6, 3);
  Y(4, 1) = 1e200;  // its square overflows: scale 0, and un-normalising gives NaN
  CHECK_THROWS_WITH(Normalisation::fit(Y), Contains("column 1") && Contains("row 4") && Contains("not a finite"));
  Y(4, 1) = std::nan("");
  CHECK_THROWS_WITH(Normalisation::fit(Y), Contains("column 1") && Contains("non-finite value") && Contains("row 4"));
  Y(4, 1) = 1e150;  // large but its square is finite: accepted, and undo is finite
  const Normalisation n = Normalisation::fit(Y);
  CHECK(n.undo(n.apply(Y)).allFinite());
}
