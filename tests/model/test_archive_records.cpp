// The model archive's records in memory: listing, prefixes, and the message of an accessor
// asked for the wrong type or a missing record; and a model's per-term values.
#include <catch2/catch.hpp>

#include "compute/make_backend.h"
#include "model/archive.h"
#include "model/latent_variable_model.h"
#include "support/random.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;
using Catch::Matchers::Contains;

TEST_CASE("archive records: a list of labels, a line each, reads back as written", "[model][archive]") {
  Archive a;
  a.put_lines("walks", {"walk", "run", "walk fast"});
  a.put_lines("none", {});
  a.put_lines("one", {"x"});
  CHECK(a.string("walks") == "walk\nrun\nwalk fast");
  CHECK(a.lines("walks") == std::vector<std::string>{"walk", "run", "walk fast"});
  CHECK(a.lines("none").empty());
  CHECK(a.lines("one") == std::vector<std::string>{"x"});
  const Archive b = Archive::parse(a.bytes(), "bytes");
  CHECK(b.lines("walks") == a.lines("walks"));
  // A label holding a line break would read back as two: refused when written.
  CHECK_THROWS_WITH(a.put_lines("bad", {"ok", "two\nlines"}), Contains("'bad'") && Contains("line 1 holds a line break"));
  CHECK_FALSE(a.has("bad"));
  CHECK_THROWS_WITH(a.lines("missing"), Contains("missing"));
}

TEST_CASE("archive records: listing by name and by prefix", "[model][archive]") {
  Archive a;
  a.put("mapping.kernel", std::string("rbf"));
  a.put("mapping.log_beta", 1.5);
  a.put("latent.X", Eigen::MatrixXd::Ones(3, 2));
  a.put_ints("dynamics.sequence_starts", {0, 10});
  a.put("mappingless", std::int64_t(7));
  CHECK(a.names() == std::vector<std::string>{"dynamics.sequence_starts", "latent.X", "mapping.kernel",
                                              "mapping.log_beta", "mappingless"});
  CHECK(a.names_with_prefix("mapping.") == std::vector<std::string>{"mapping.kernel", "mapping.log_beta"});
  CHECK(a.names_with_prefix("none.").empty());
  CHECK(a.has("latent.X"));
  CHECK_FALSE(a.has("latent"));
  CHECK(a.matrix("latent.X").rows() == 3);
  CHECK(a.vector("latent.X").size() == 6);
  CHECK(a.ints("dynamics.sequence_starts") == std::vector<std::int64_t>{0, 10});
  CHECK(a.integer("mappingless") == 7);
}

TEST_CASE("archive records: a wrong type or a missing record is named with what it holds", "[model][archive]") {
  Archive a;
  a.put("mapping.kernel", std::string("rbf"));
  a.put("latent.X", Eigen::MatrixXd::Ones(3, 2));
  a.put_ints("starts", {0, 10});
  CHECK_THROWS_WITH(a.matrix("mapping.kernel"), Contains("record 'mapping.kernel' is a string, expected a float64 array"));
  CHECK_THROWS_WITH(a.string("latent.X"), Contains("record 'latent.X' is a float64 array, expected a string"));
  CHECK_THROWS_WITH(a.scalar("starts"), Contains("is an int64 array, expected a float64 array"));
  CHECK_THROWS_WITH(a.scalar("latent.X"), Contains("record 'latent.X' has 6 values, expected 1"));
  CHECK_THROWS_WITH(a.integer("starts"), Contains("record 'starts' has 2 values, expected 1"));
  CHECK_THROWS_WITH(a.vector("latent.Z"), Contains("<memory>: record 'latent.Z' is missing"));
}

TEST_CASE("a model's term values add up to its objective", "[model]") {
  auto cpu = compute::make_backend("cpu");
  ModelConfig c;
  c.latent_dim = 2;
  c.inducing = 5;
  c.mapping.approx = Approximation::Fitc;
  Eigen::MatrixXd Y = test::gaussian_matrix(20, 4, 11);
  Y.rowwise() -= Y.colwise().mean();
  LatentVariableModel m(*cpu, c, Y, {});
  const double objective = m.objective(m.params(), nullptr);
  const auto terms = m.term_values();
  REQUIRE(!terms.empty());
  double sum = 0;
  for (const auto& [name, value] : terms) {
    INFO(name);
    CHECK(std::isfinite(value));
    sum += value;
  }
  CHECK(terms.front().first == "mapping");
  CHECK(sum == Approx(objective).epsilon(1e-12));
}
