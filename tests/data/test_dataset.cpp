#include <catch2/catch.hpp>

#include "data/dataset.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::data;
using Catch::Matchers::Contains;

namespace {
Trial trial(const std::string& name, const std::string& activity, int rows, double base) {
  Trial t;
  t.name = name;
  t.activity = activity;
  t.Y = Eigen::MatrixXd::Constant(rows, 3, base);
  for (int r = 0; r < rows; ++r) t.Y(r, 0) = base + r;
  return t;
}
}  // namespace

TEST_CASE("dataset: concatenation keeps the sequence boundaries", "[dataset]") {
  Dataset d;
  d.trials = {trial("a", "walk", 4, 0), trial("b", "run", 2, 100), trial("c", "walk", 3, 200)};
  CHECK(d.dim() == 3);
  CHECK(d.frame_count() == 9);
  const Sequences s = d.concatenate();
  CHECK(s.Y.rows() == 9);
  CHECK(s.starts == std::vector<long>{0, 4, 6, 9});
  CHECK(s.names == std::vector<std::string>{"a", "b", "c"});
  CHECK(s.activities == std::vector<std::string>{"walk", "run", "walk"});
  CHECK(s.sequence_count() == 3);
  CHECK(s.length(1) == 2);
  CHECK(s.Y(4, 0) == 100);
  CHECK(s.Y(5, 0) == 101);
  CHECK(s.Y(8, 0) == 202);
  CHECK(s.sequence_of(0) == 0);
  CHECK(s.sequence_of(3) == 0);
  CHECK(s.sequence_of(4) == 1);
  CHECK(s.sequence_of(6) == 2);
  CHECK(s.sequence_of(8) == 2);
  CHECK_THROWS_WITH(s.sequence_of(9), Contains("row 9 outside 0..8"));
  CHECK(d.find("b").Y.rows() == 2);
  CHECK_THROWS_WITH(d.find("z"), Contains("'z'") && Contains("a, b, c"));
}

TEST_CASE("dataset: trials of different widths are an error", "[dataset]") {
  Dataset d;
  d.trials = {trial("a", "walk", 4, 0), trial("b", "run", 2, 0)};
  d.trials[1].Y = Eigen::MatrixXd::Zero(2, 5);
  CHECK_THROWS_WITH(d.dim(), Contains("trial b has 5 columns but a has 3"));
  CHECK_THROWS(d.concatenate());
}

TEST_CASE("dataset: an empty data set", "[dataset]") {
  Dataset d;
  CHECK(d.dim() == 0);
  const Sequences s = d.concatenate();
  CHECK(s.starts == std::vector<long>{0});
  CHECK(s.Y.rows() == 0);
}
