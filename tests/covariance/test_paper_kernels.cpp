// The paper's transition similarity (eq. 6) and periodic covariance (section 6.1): values
// against the formulas evaluated naively, and gradients against finite differences.
#include <catch2/catch.hpp>
#include <cmath>

#include "covariance/periodic.h"
#include "covariance/composite.h"
#include "covariance/rbf.h"
#include "covariance/transition.h"
#include "harness.h"
#include "support/backends.h"

using namespace tclvm::covariance;
using tclvm::test::check_all_gradients;
using tclvm::test::test_backends;
using Eigen::MatrixXd;

TEST_CASE("transition similarity equals eq. 6 evaluated term by term", "[covariance][transition]") {
  const std::vector<std::vector<double>> sets = {{3, 10, 17}, {6, 14}};
  const double iw = 0.2, var = 1.5;
  const TransitionSimilarity k(sets, iw, var);
  MatrixXd t(6, 1), s(4, 1);
  t << 0, 3, 4.5, 10, 12, 20;
  s << 6, 7, 3, 15;
  auto rbf = [&](double a, double c) { return std::exp(-0.5 * iw * (a - c) * (a - c)); };
  MatrixXd ref(6, 4);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j) {
      double sum = 0;  // sum_m sum_l delta_ml k(t_i, t^_m) k(t_j, t^_l)
      for (const auto& a : sets)
        for (double m : a)
          for (double l : a) sum += rbf(t(i, 0), m) * rbf(s(j, 0), l);
      ref(i, j) = var * sum;
    }
  for (auto* b : test_backends()) {
    INFO(b->name());
    auto K = b->allocate(6, 4);
    k.cross(*b, b->upload(t), b->upload(s), K);
    CHECK((b->download(K) - ref).cwiseAbs().maxCoeff() <= 1e-13 * ref.cwiseAbs().maxCoeff());
    auto Ks = b->allocate(6, 6), d = b->allocate(6, 1);
    k.square(*b, b->upload(t), Ks);
    k.diag(*b, b->upload(t), d);
    const MatrixXd S = b->download(Ks);
    CHECK((S - S.transpose()).cwiseAbs().maxCoeff() == 0);
    CHECK((b->download(d) - S.diagonal()).cwiseAbs().maxCoeff() <= 1e-13 * S.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("periodic covariance is an RBF on the unit circle and periodic in the phase", "[covariance][periodic]") {
  const double iw = 1.7, var = 0.9;
  MatrixXd p(5, 1), q(3, 1);
  p << 0, 0.5, 2, 3.5, 6;
  q << 0.1, 0.1 + 2 * M_PI, -4;
  for (auto e : {Periodic::Embedding::Circle, Periodic::Embedding::Cos, Periodic::Embedding::Sin}) {
    const Periodic k(e, iw, var);
    MatrixXd ref(5, 3);
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 3; ++j) {
        const double dc = std::cos(p(i, 0)) - std::cos(q(j, 0)), ds = std::sin(p(i, 0)) - std::sin(q(j, 0));
        const double r2 = e == Periodic::Embedding::Circle ? dc * dc + ds * ds
                          : e == Periodic::Embedding::Cos  ? dc * dc
                                                           : ds * ds;
        ref(i, j) = var * std::exp(-0.5 * iw * r2);
      }
    for (auto* b : test_backends()) {
      INFO(b->name() << " " << k.name());
      auto K = b->allocate(5, 3);
      k.cross(*b, b->upload(p), b->upload(q), K);
      const MatrixXd got = b->download(K);
      CHECK((got - ref).cwiseAbs().maxCoeff() <= 1e-13);
      CHECK(std::abs(got(2, 0) - got(2, 1)) <= 1e-13);  // phi and phi + 2 pi agree
    }
  }
}

TEST_CASE("transition and periodic gradients match finite differences", "[covariance][gradient]") {
  const TransitionSimilarity tr({{3, 10, 17}, {6, 14}}, 0.3, 1.2);
  const Periodic circle(Periodic::Embedding::Circle, 1.4, 0.8);
  const Periodic cosk(Periodic::Embedding::Cos, 0.9, 1.1);
  const Periodic sink(Periodic::Embedding::Sin, 2.1, 0.7);
  const Rbf rbf(1, 0.05, 1.0);
  auto sum = make_sum({&tr, &rbf});
  auto prod = make_product({&circle, &rbf});
  for (auto* b : test_backends()) {
    check_all_gradients(*b, tr, 6, 4, 31, 1e-6, 0, 20);
    check_all_gradients(*b, *sum, 5, 3, 32, 1e-6, 0, 20);
    for (const Covariance* c : std::initializer_list<const Covariance*>{&circle, &cosk, &sink, prod.get()})
      check_all_gradients(*b, *c, 6, 4, 33, 1e-6, -4, 4);
  }
}
