// The kernel registry: the spec grammar, its errors, save/load through the registry, and a
// kernel added from this file alone (register_kernel) that the grammar then composes.
#include <catch2/catch.hpp>
#include <map>

#include "compute/backend.h"
#include "covariance/registry.h"
#include "covariance/rbf.h"
#include "harness.h"
#include "support/backends.h"

using namespace tclvm::covariance;
using Catch::Matchers::Contains;
using tclvm::test::check_all_gradients;
using tclvm::test::cpu_backend;
using tclvm::test::test_backends;

namespace {

// Records in memory: what a model file's Archive does, without a file.
class MemoryRecords final : public RecordWriter, public RecordReader {
 public:
  void put(const std::string& n, const Eigen::MatrixXd& v) override { m_[n] = v; }
  void put(const std::string& n, std::int64_t v) override { i_[n] = v; }
  void put(const std::string& n, const std::string& v) override { s_[n] = v; }
  bool has(const std::string& n) const override { return m_.count(n) || i_.count(n) || s_.count(n); }
  Eigen::VectorXd vector(const std::string& n) const override { return m_.at(n).reshaped(); }
  std::int64_t integer(const std::string& n) const override { return i_.at(n); }
  std::string string(const std::string& n) const override { return s_.at(n); }
  std::string source() const override { return "memory"; }

 private:
  std::map<std::string, Eigen::MatrixXd> m_;
  std::map<std::string, std::int64_t> i_;
  std::map<std::string, std::string> s_;
};

Eigen::MatrixXd block(const Covariance& k, const Eigen::MatrixXd& X) {
  auto& b = cpu_backend();
  const auto Xd = b.upload(X);
  auto K = b.allocate(X.rows(), X.rows());
  k.square(b, Xd, K);
  return b.download(K);
}

// A kernel this file adds: k(x, x') = variance (x . x')^2, a degree-2 polynomial. Its blocks
// are backend gemms and Hadamard products; diag and its gradient run on the host.
class Poly2 final : public Covariance {
 public:
  explicit Poly2(Index q, double variance = 1) : q_(q), variance_(variance) {}
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Poly2>(*this); }
  std::string name() const override { return "poly2"; }
  Index input_dim() const override { return q_; }
  Index num_params() const override { return 1; }
  Eigen::VectorXd params() const override { return Eigen::VectorXd::Constant(1, std::log(variance_)); }
  void set_params(const Eigen::VectorXd& p) override { variance_ = std::exp(p[0]); }
  std::vector<std::string> param_names() const override { return {"poly2.variance"}; }

 protected:
  // Its square block is its cross block (the default), so it writes four functions.
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override {
    b.gemm(tclvm::compute::Transpose::No, tclvm::compute::Transpose::Yes, 1, X, Z, 0, K);
    DeviceMatrix S = b.allocate(K.rows(), K.cols());
    b.copy(K, S);
    b.hadamard(S, K);
    b.scale(variance_, K);
  }
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override {
    const Eigen::MatrixXd x = b.download(X);
    b.write(variance_ * x.rowwise().squaredNorm().array().square().matrix(), d);
  }
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override {
    // L = sum G .* v S.^2, S = X Z^T: dL/dS = 2 v G .* S, dX = dL/dS Z, dZ = dL/dS^T X.
    DeviceMatrix S = b.allocate(X.rows(), Z.rows());
    b.gemm(tclvm::compute::Transpose::No, tclvm::compute::Transpose::Yes, 1, X, Z, 0, S);
    DeviceMatrix T = b.allocate(S.rows(), S.cols());
    b.copy(c.G, T);
    b.hadamard(S, T);
    c.dparams[0] += variance_ * b.dot(T, S);
    if (c.dX) b.gemm(tclvm::compute::Transpose::No, tclvm::compute::Transpose::No, 2 * variance_, T, Z, 1, *c.dX);
    if (c.dZ) b.gemm(tclvm::compute::Transpose::Yes, tclvm::compute::Transpose::No, 2 * variance_, T, X, 1, *c.dZ);
  }
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override {
    const Eigen::MatrixXd x = b.download(X), gh = b.download(c.G);
    const Eigen::ArrayXd s = x.rowwise().squaredNorm().array();
    c.dparams[0] += variance_ * (gh.col(0).array() * s.square()).sum();
    if (c.dX) b.axpy(1, b.upload(((4 * variance_ * gh.col(0).array() * s).matrix().asDiagonal() * x).eval()), *c.dX);
  }

 private:
  Index q_;
  double variance_;
};

}  // namespace

TEST_CASE("kernel specs build the registry's kernels, nested", "[covariance][registry]") {
  auto k = make_covariance("sum(rbf,bias,white)", 3);
  CHECK(k->name() == "sum(rbf,bias,white)");
  CHECK(k->params().isApprox(Eigen::Vector4d(0, 0, 0, -2)));  // GPmat's initial values, in log
  CHECK(make_covariance(" sum( product(rbf , linear), white ) ", 2)->name() == "sum(product(rbf,linear),white)");
  CHECK(make_covariance("rbf,white", 2)->name() == "sum(rbf,white)");  // format 1's top-level list
  CHECK(make_covariance("rbfard", 4)->num_params() == 2 + 4);
  CHECK(make_covariance("sum(product(rbf,periodic),white)", 1)->num_params() == 5);
  // The same spec gives the same block as the classes by hand.
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(5, 2);
  CHECK(block(*make_covariance("rbf", 2), X) == block(Rbf(2, 1.0, 1.0), X));
}

TEST_CASE("a bad kernel spec names where it goes wrong and what was expected", "[covariance][registry][errors]") {
  CHECK_THROWS_WITH(make_covariance("sum(rbf,,white)", 2), Contains("character 9") && Contains("expected a kernel name"));
  CHECK_THROWS_WITH(make_covariance("sum(rbf,matern7)", 2), Contains("unknown kernel 'matern7'") && Contains("rbfard"));
  CHECK_THROWS_WITH(make_covariance("rbf(white)", 2), Contains("rbf takes no arguments"));
  CHECK_THROWS_WITH(make_covariance("sum", 2), Contains("sum needs its parts"));
  CHECK_THROWS_WITH(make_covariance("sum(rbf,white", 2), Contains("expected ',' or ')'"));
  CHECK_THROWS_WITH(make_covariance("rbf)", 2), Contains("unexpected ')'"));
  CHECK_THROWS_WITH(make_covariance("", 2), Contains("expected a kernel name"));
  CHECK_THROWS_WITH(make_covariance("periodic", 3), Contains("input dimension 1"));
  CHECK_THROWS_WITH(make_covariance("transition", 1), Contains("transition sets"));
  CHECK_THROWS_WITH(make_covariance("rbf", 0), Contains("input dimension must be >= 1"));
  // Nested past the grammar's depth or longer than its length (a damaged model file's
  // mapping.kernel, 50000 levels deep, ran the stack out): refused, the spec quoted short.
  const auto nested = [](int depth) {
    std::string t;
    for (int i = 0; i < depth; ++i) t += "sum(";
    t += "rbf";
    for (int i = 0; i < depth; ++i) t += ")";
    return t;
  };
  CHECK(make_covariance(nested(32), 2)->num_params() == 2);
  CHECK_THROWS_WITH(make_covariance(nested(33), 2), Contains("parts nested more than 32 deep"));
  CHECK_THROWS_WITH(make_covariance(nested(50000), 2),
                    Contains("longer than 4096 characters") && Contains("... (250003 characters)"));
  CHECK_THROWS_WITH(make_covariance("sum(" + std::string(5000, ' ') + "rbf)", 2), Contains("longer than 4096"));
}

TEST_CASE("a covariance saves itself and loads through the registry", "[covariance][registry]") {
  auto k = make_covariance("sum(product(rbfard,linear),periodic_cos,white)", 1);
  Eigen::VectorXd p(k->num_params());
  for (Eigen::Index i = 0; i < p.size(); ++i) p[i] = 0.1 * double(i) - 0.3;
  k->set_params(p);
  MemoryRecords r;
  k->save(r, "similarity.");
  CHECK(r.string("similarity.kind") == "sum");
  CHECK(r.string("similarity.part1.kind") == "periodic");  // format 1's kind, with its embedding
  CHECK(r.integer("similarity.part1.embedding") == 1);
  auto back = load_covariance(r, "similarity.", 1);
  CHECK(back->name() == k->name());
  CHECK(back->params() == k->params());
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(6, 1);
  CHECK(block(*back, X) == block(*k, X));

  MemoryRecords bad;
  bad.put("x.kind", std::string("nope"));
  CHECK_THROWS_WITH(load_covariance(bad, "x.", 1), Contains("memory: x.kind") && Contains("unknown kernel 'nope'"));

  // Composites nested past the spec grammar's depth in the records: refused by name.
  MemoryRecords deep;
  std::string at = "x.";
  for (int i = 0; i < 40; ++i, at += "part0.") {
    deep.put(at + "kind", std::string("sum"));
    deep.put(at + "parts", std::int64_t{1});
  }
  deep.put(at + "kind", std::string("bias"));
  deep.put(at + "params", Eigen::MatrixXd::Zero(1, 1));
  CHECK_THROWS_WITH(load_covariance(deep, "x.", 1), Contains("parts nested more than 32 deep"));
}

TEST_CASE("a kernel added from a test file alone composes through the registry", "[covariance][registry][gradient]") {
  if (!std::count_if(kernel_registry().begin(), kernel_registry().end(), [](auto& e) { return e.name == "poly2"; }))
    register_kernel({"poly2", "variance (x . x')^2",
                     [](Index q, Parts) -> std::unique_ptr<Covariance> { return std::make_unique<Poly2>(q); }});
  CHECK_THROWS_WITH(register_kernel({"poly2", "", [](Index q, Parts) -> std::unique_ptr<Covariance> {
                                       return std::make_unique<Poly2>(q);
                                     }}),
                    Contains("already registered"));
  CHECK(kernel_names().find("poly2") != std::string::npos);
  auto k = make_covariance("sum(product(poly2,rbf),white)", 2);
  CHECK(k->param_names()[0] == "poly2.variance");
  for (auto* b : test_backends()) check_all_gradients(*b, *k, 5, 4, 31);
  MemoryRecords r;
  k->save(r, "k.");
  CHECK(load_covariance(r, "k.", 2)->params() == k->params());
}
