// Every Backend operation: OpenClBackend equals CpuBackend on random inputs (normwise
// relative error <= 1e-10), at awkward sizes (n = 1, sizes that are not multiples of the
// work-group size, q = 1..5, q above the kernels' 8-dimension chunk).
#include <catch2/catch.hpp>
#include <random>

#include "support/backends.h"
#include "support/random.h"

using namespace tclvm::compute;
using tclvm::test::cpu_backend;
using tclvm::test::opencl_backend;
using Eigen::MatrixXd;
using tclvm::test::uniform_matrix;
using Eigen::VectorXd;

namespace {
constexpr double kTol = 1e-10;

double rel(const MatrixXd& a, const MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  if (a.size() == 0) return 0;
  const double scale = b.cwiseAbs().maxCoeff();
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return scale == 0 ? diff : diff / scale;
}

// Runs op on both backends from the same host inputs; compares the named outputs.
struct Pair {
  Backend& cpu = cpu_backend();
  Backend& cl = *opencl_backend();
};

#define REQUIRE_OPENCL() TCLVM_REQUIRE_OPENCL_BACKEND(cl_or_skip)
}  // namespace

TEST_CASE("OpenCL matches CPU: memory operations", "[compute][opencl]") {
  REQUIRE_OPENCL();
  Pair p;
  std::mt19937 g(1);
  for (auto [r, c] : {std::pair<Index, Index>{1, 1}, {67, 3}, {130, 129}}) {
    const MatrixXd A = uniform_matrix(g, r, c);
    auto d = p.cl.upload(A);
    CHECK(p.cl.download(d) == A);
    const MatrixXd B = uniform_matrix(g, r, c);
    p.cl.write(B, d);
    CHECK(p.cl.download(d) == B);
    auto e = p.cl.allocate(r, c);
    p.cl.copy(d, e);
    CHECK(p.cl.download(e) == B);
    p.cl.fill(2.5, e);
    CHECK(p.cl.download(e) == MatrixXd::Constant(r, c, 2.5));
  }
  // A block of a larger host matrix (outer stride != rows) uploads as itself.
  const MatrixXd big = uniform_matrix(g, 10, 10);
  CHECK(p.cl.download(p.cl.upload(big.block(2, 3, 4, 5))) == big.block(2, 3, 4, 5));
}

TEST_CASE("OpenCL matches CPU: gemm, syrk, gemv, trsm", "[compute][opencl]") {
  REQUIRE_OPENCL();
  Pair p;
  std::mt19937 g(2);
  for (auto [m, n, k] : {std::tuple<Index, Index, Index>{1, 1, 1}, {67, 3, 5}, {130, 65, 1}, {33, 100, 70},
                        {5, 3, 500}, {1, 1, 100}, {7, 9, 1003}}) {  // the last three: k-sliced gemm
    for (Transpose ta : {Transpose::No, Transpose::Yes})
      for (Transpose tb : {Transpose::No, Transpose::Yes}) {
        const MatrixXd A = ta == Transpose::No ? uniform_matrix(g, m, k) : uniform_matrix(g, k, m);
        const MatrixXd B = tb == Transpose::No ? uniform_matrix(g, k, n) : uniform_matrix(g, n, k);
        const MatrixXd C = uniform_matrix(g, m, n);
        MatrixXd out[2];
        int i = 0;
        for (Backend* b : {&p.cpu, &p.cl}) {
          auto Cd = b->upload(C);
          b->gemm(ta, tb, 1.5, b->upload(A), b->upload(B), -0.5, Cd);
          out[i++] = b->download(Cd);
        }
        INFO("gemm " << m << "x" << n << "x" << k << " ta " << int(ta) << " tb " << int(tb));
        CHECK(rel(out[1], out[0]) <= kTol);
      }
    // beta = 0 ignores NaN in C.
    {
      const MatrixXd A = uniform_matrix(g, m, k), B = uniform_matrix(g, k, n);
      auto Cd = p.cl.upload(MatrixXd::Constant(m, n, NAN));
      p.cl.gemm(Transpose::No, Transpose::No, 1, p.cl.upload(A), p.cl.upload(B), 0, Cd);
      CHECK(rel(p.cl.download(Cd), A * B) <= kTol);
    }
    for (Transpose t : {Transpose::No, Transpose::Yes}) {
      const MatrixXd A = t == Transpose::No ? uniform_matrix(g, m, k) : uniform_matrix(g, k, m);
      const MatrixXd C0 = uniform_matrix(g, m, m), C = C0 + C0.transpose();
      MatrixXd out[2];
      int i = 0;
      for (Backend* b : {&p.cpu, &p.cl}) {
        auto Cd = b->upload(C);
        b->syrk(t, 0.7, b->upload(A), 0.3, Cd);
        out[i++] = b->download(Cd);
      }
      INFO("syrk " << m << "x" << k);
      CHECK(rel(out[1], out[0]) <= kTol);
      CHECK(out[1] == out[1].transpose());  // both triangles written
      {  // beta = 0 ignores NaN in C
        auto Cd = p.cl.upload(MatrixXd::Constant(m, m, NAN));
        p.cl.syrk(t, 0.7, p.cl.upload(A), 0, Cd);
        const MatrixXd ref = t == Transpose::No ? MatrixXd(0.7 * A * A.transpose()) : MatrixXd(0.7 * A.transpose() * A);
        CHECK(rel(p.cl.download(Cd), ref) <= kTol);
      }
      const MatrixXd x = uniform_matrix(g, t == Transpose::No ? k : m, 1), y = uniform_matrix(g, t == Transpose::No ? m : k, 1);
      const MatrixXd Ag = uniform_matrix(g, m, k);
      i = 0;
      for (Backend* b : {&p.cpu, &p.cl}) {
        auto yd = b->upload(y);
        b->gemv(t, 1.2, b->upload(Ag), b->upload(x), 0.4, yd);
        out[i++] = b->download(yd);
      }
      INFO("gemv " << m << "x" << k);
      CHECK(rel(out[1], out[0]) <= kTol);
      {  // beta = 0 ignores NaN in y
        auto yd = p.cl.upload(MatrixXd::Constant(y.rows(), 1, NAN));
        p.cl.gemv(t, 1.2, p.cl.upload(Ag), p.cl.upload(x), 0, yd);
        const MatrixXd ref = t == Transpose::No ? MatrixXd(1.2 * Ag * x) : MatrixXd(1.2 * Ag.transpose() * x);
        CHECK(rel(p.cl.download(yd), ref) <= kTol);
      }
      MatrixXd L = uniform_matrix(g, m, m).triangularView<Eigen::Lower>();
      L.diagonal().array() += m;  // well conditioned
      const MatrixXd B = uniform_matrix(g, m, n);
      i = 0;
      for (Backend* b : {&p.cpu, &p.cl}) {
        auto Bd = b->upload(B);
        b->trsm_lower(t, b->upload(L), Bd);
        out[i++] = b->download(Bd);
      }
      INFO("trsm " << m << "x" << n);
      CHECK(rel(out[1], out[0]) <= kTol);
    }
  }
}

TEST_CASE("OpenCL matches CPU: element-wise operations and reductions", "[compute][opencl]") {
  REQUIRE_OPENCL();
  Pair p;
  std::mt19937 g(3);
  for (auto [r, c] : {std::pair<Index, Index>{1, 1}, {1, 7}, {67, 3}, {200, 129}, {5000, 2}}) {
    const MatrixXd A = uniform_matrix(g, r, c), B = uniform_matrix(g, r, c), vc = uniform_matrix(g, c, 1), vr = uniform_matrix(g, r, 1);
    const MatrixXd S = uniform_matrix(g, r, r);
    MatrixXd out[2][6];
    double sc[2][4];
    int i = 0;
    for (Backend* b : {&p.cpu, &p.cl}) {
      auto Ad = b->upload(A), Bd = b->upload(B);
      b->axpy(-0.7, Ad, Bd);
      out[i][0] = b->download(Bd);
      b->scale(1.3, Bd);
      out[i][1] = b->download(Bd);
      b->hadamard(Ad, Bd);
      out[i][2] = b->download(Bd);
      b->scale_columns(b->upload(vc), Bd);
      b->scale_rows(b->upload(vr), Bd);
      out[i][3] = b->download(Bd);
      auto o = b->allocate(c, 1);
      b->column_dots(Ad, Bd, o);
      out[i][4] = b->download(o);
      auto Sd = b->upload(S);
      b->add_diagonal(0.9, Sd);
      out[i][5] = b->download(Sd);
      sc[i][0] = b->sum(Bd);
      sc[i][1] = b->dot(Ad, Bd);
      sc[i][2] = b->trace(Sd);
      sc[i][3] = b->all_finite(Ad);
      ++i;
    }
    INFO(r << "x" << c);
    for (int k = 0; k < 6; ++k) CHECK(rel(out[1][k], out[0][k]) <= kTol);
    for (int k = 0; k < 3; ++k)
      CHECK(std::abs(sc[1][k] - sc[0][k]) <= kTol * std::max(1.0, std::abs(sc[0][k])));
    CHECK(sc[1][3] == 1);
    MatrixXd bad = A;
    bad(r - 1, c - 1) = NAN;
    CHECK_FALSE(p.cl.all_finite(p.cl.upload(bad)));
    bad(r - 1, c - 1) = -INFINITY;
    CHECK_FALSE(p.cl.all_finite(p.cl.upload(bad)));
  }
}

TEST_CASE("OpenCL matches CPU: fused squared-exponential kernels", "[compute][opencl]") {
  REQUIRE_OPENCL();
  Pair p;
  std::mt19937 g(4);
  struct Size { Index n, m, q; };
  for (Size s : {Size{1, 1, 1}, Size{1, 5, 2}, Size{7, 1, 3}, Size{67, 13, 4}, Size{130, 65, 5},
                 Size{1000, 3, 1}, Size{40, 9, 11}, Size{9000, 70, 2}}) {  // the last: 3 row blocks
    const MatrixXd X = uniform_matrix(g, s.n, s.q), Z = uniform_matrix(g, s.m, s.q), G = uniform_matrix(g, s.n, s.m);
    VectorXd w = (uniform_matrix(g, s.q, 1).array() + 1.5).matrix();
    const double var = 0.8;
    MatrixXd K[2], dX[2], dZ[2], dXs[2];
    VectorXd dw[2];
    double dv[2];
    int i = 0;
    for (Backend* b : {&p.cpu, &p.cl}) {
      auto Xd = b->upload(X), Zd = b->upload(Z), Gd = b->upload(G);
      auto Kd = b->allocate(s.n, s.m);
      b->sqexp_cross(Xd, Zd, w, var, Kd);
      K[i] = b->download(Kd);
      auto dXd = b->upload(MatrixXd::Ones(s.n, s.q)), dZd = b->upload(MatrixXd::Ones(s.m, s.q));
      dw[i] = VectorXd::Ones(s.q);
      dv[i] = 1;
      b->sqexp_contract(Xd, Zd, w, var, Gd, &dXd, &dZd, &dw[i], &dv[i]);
      dX[i] = b->download(dXd);
      dZ[i] = b->download(dZd);
      // square block, dX aliasing dZ
      auto Gs = b->upload(MatrixXd(G.leftCols(std::min(s.n, s.m)).topRows(std::min(s.n, s.m))));
      auto Xs = b->upload(MatrixXd(X.topRows(std::min(s.n, s.m))));
      auto both = b->upload(MatrixXd::Zero(Xs.rows(), s.q));
      b->sqexp_contract(Xs, Xs, w, var, Gs, &both, &both, nullptr, nullptr);
      dXs[i] = b->download(both);
      ++i;
    }
    INFO("n " << s.n << " m " << s.m << " q " << s.q);
    CHECK(rel(K[1], K[0]) <= kTol);
    CHECK(rel(dX[1], dX[0]) <= kTol);
    CHECK(rel(dZ[1], dZ[0]) <= kTol);
    CHECK(rel(dw[1], dw[0]) <= kTol);
    CHECK(std::abs(dv[1] - dv[0]) <= kTol * std::abs(dv[0]));
    CHECK(rel(dXs[1], dXs[0]) <= kTol);
  }
}

// Every profile but the squared exponential (which is sqexp_*, above).
const Profile kProfiles[] = {{Profile::Kind::Matern32}, {Profile::Kind::Matern52}, {Profile::Kind::RationalQuadratic, 0.7}};
const char* label(const Profile& p) {
  return p.kind == Profile::Kind::Matern32 ? "matern32" : p.kind == Profile::Kind::Matern52 ? "matern52" : "ratquad";
}

TEST_CASE("OpenCL matches CPU: stationary profiles at awkward sizes", "[compute][opencl][profile]") {
  REQUIRE_OPENCL();
  Backend& cpu = cpu_backend();
  Backend& cl = *opencl_backend();
  std::mt19937 g(7);
  struct Size {
    Index n, m, q;
  };
  for (const Size s : {Size{1, 1, 1}, Size{7, 5, 3}, Size{13, 17, 2}, Size{70, 9, 5}, Size{33, 3, 9}}) {
    const MatrixXd X = uniform_matrix(g, s.n, s.q), Z = uniform_matrix(g, s.m, s.q), G = uniform_matrix(g, s.n, s.m), Gs = uniform_matrix(g, s.n, s.n);
    VectorXd w = (uniform_matrix(g, s.q, 1).array() + 1.5).matrix();
    for (const Profile& p : kProfiles) {
      INFO(label(p) << " n " << s.n << " m " << s.m << " q " << s.q);
      MatrixXd K[2], dX[2], dZ[2], dS[2];
      VectorXd dw[2];
      double dv[2] = {0, 0}, da[2] = {0, 0};
      Backend* bs[2] = {&cpu, &cl};
      for (int i = 0; i < 2; ++i) {
        Backend& b = *bs[i];
        const auto Xd = b.upload(X), Zd = b.upload(Z);
        auto Kd = b.allocate(s.n, s.m);
        b.stationary_cross(p, Xd, Zd, w, 1.3, Kd);
        K[i] = b.download(Kd);
        auto dXd = b.upload(MatrixXd::Ones(s.n, s.q)), dZd = b.upload(MatrixXd::Ones(s.m, s.q));
        dw[i] = VectorXd::Zero(s.q);
        b.stationary_contract(p, Xd, Zd, w, 1.3, b.upload(G), &dXd, &dZd, &dw[i], &dv[i], &da[i]);
        dX[i] = b.download(dXd);
        dZ[i] = b.download(dZd);
        // The square block: X is both arguments, one gradient matrix.
        auto both = b.upload(MatrixXd::Zero(s.n, s.q));
        b.stationary_contract(p, Xd, Xd, w, 1.3, b.upload(Gs), &both, &both, nullptr, nullptr, nullptr);
        dS[i] = b.download(both);
      }
      CHECK(rel(K[1], K[0]) < 1e-12);
      CHECK(rel(dX[1], dX[0]) < 1e-10);
      CHECK(rel(dZ[1], dZ[0]) < 1e-10);
      CHECK(rel(dS[1], dS[0]) < 1e-10);
      CHECK(rel(dw[1], dw[0]) < 1e-10);
      CHECK(dv[1] == Approx(dv[0]).epsilon(1e-10));
      CHECK(da[1] == Approx(da[0]).epsilon(1e-10).margin(1e-12));
    }
  }
}
