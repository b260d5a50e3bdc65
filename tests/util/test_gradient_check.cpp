#include <catch2/catch.hpp>

#include "util/gradient_check.h"

using tclvm::check_gradient;

TEST_CASE("gradient check passes a correct gradient", "[util][gradient]") {
  auto f = [](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
    if (g) *g = Eigen::VectorXd{{2 * t[0] * t[1], t[0] * t[0] + std::cos(t[1])}};
    return t[0] * t[0] * t[1] + std::sin(t[1]);
  };
  auto r = check_gradient(f, Eigen::VectorXd{{0.7, -1.3}});
  INFO(r.report());
  CHECK(r.ok);
  CHECK(r.max_error < 1e-7);
}

TEST_CASE("gradient check catches a deliberately wrong term", "[util][gradient]") {
  auto f = [](const Eigen::VectorXd& t, Eigen::VectorXd* g) {
    if (g) *g = Eigen::VectorXd{{2 * t[0] * t[1], t[0] * t[0]}};  // missing cos(t1)
    return t[0] * t[0] * t[1] + std::sin(t[1]);
  };
  tclvm::GradientCheckOptions opt;
  opt.names = {"a", "b"};
  auto r = check_gradient(f, Eigen::VectorXd{{0.7, -1.3}}, opt);
  CHECK_FALSE(r.ok);
  REQUIRE(r.failures.size() == 1);
  CHECK(r.failures[0].name == "b");
  CHECK(r.report().find("FAILED") != std::string::npos);
}
