// Both backends' fused FITC passes (OpenCL: kernels/fitc_*.cl, at 32, 24 and 48 rows a step;
// CPU: cpu/fitc_passes.cpp, at its default block and at 16 rows a block) against the CPU backend's unfused stages: value
// and every gradient block to 1e-10 relative at awkward sizes (N not a multiple of a row
// step or block, M = 1, M > N, q = 1..6), free and coincident (tied) inducing points, the
// three kernels the passes take; and what one evaluation moves between host and device, counted.
#include <catch2/catch.hpp>

#include "compute/cpu/cpu_backend.h"
#include "compute/make_backend.h"
#include "covariance/rbf_ard.h"
#include "likelihood/fitc_likelihood.h"
#include "likelihood_helpers.h"
#include "support/backends.h"
#include "support/concurrency_setting.h"
#include "support/env.h"

using namespace tclvm;
using namespace tclvm::test;

namespace {

struct Case {
  Eigen::Index N, M, q, D;
  bool tied;  // Z = the first M rows of X (needs M <= N)
  int kernel;  // 0 sum(rbf,bias,white), 1 sum(rbf,white), 2 rbfard
};

std::unique_ptr<covariance::Covariance> make_kernel(int which, Eigen::Index q) {
  if (which == 0) return rbf_bias_white(static_cast<int>(q), 1.7, 0.9, 0.15, 0.02);
  if (which == 1) {
    covariance::Rbf r(q, 0.8, 1.3);
    covariance::White w(q, 0.05);
    return covariance::make_sum({&r, &w});
  }
  Eigen::VectorXd scales = Eigen::VectorXd::LinSpaced(q, 0.5, 2.0);
  return std::make_unique<covariance::RbfArd>(q, 1.1, 0.7, scales);
}

double rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

// An OpenCL backend whose passes take `rows` rows a step (TCLVM_FITC_TUNING while it is made:
// the program is built with it), or null without a device.
std::unique_ptr<compute::Backend> opencl_with_rows(int rows) {
  if (!opencl_backend()) return nullptr;
  ScopedEnv tuning("TCLVM_FITC_TUNING");
  tuning.set("rows=" + std::to_string(rows));
  return compute::make_backend("opencl");
}

// Every backend's passes: the CPU's at its default block and at 16 rows (many blocks, a
// partial last one), and OpenCL's where a device exists, at its default step (32 rows: 4 row
// groups, fitc_matvec's accumulators for all 4 at once) and at 24 and 48 (3 groups, 1 at a
// time; 6, 2 at a time).
std::vector<std::pair<std::string, compute::Backend*>> fused_backends() {
  static compute::CpuBackend small_blocks(compute::CpuFitcOptions{true, 16});
  static const std::unique_ptr<compute::Backend> cl24 = opencl_with_rows(24), cl48 = opencl_with_rows(48);
  std::vector<std::pair<std::string, compute::Backend*>> v = {{"cpu", &cpu_backend()}, {"cpu rows=16", &small_blocks}};
  if (compute::Backend* cl = opencl_backend()) v.emplace_back("opencl", cl);
  if (cl24) v.emplace_back("opencl rows=24", cl24.get());
  if (cl48) v.emplace_back("opencl rows=48", cl48.get());
  return v;
}

}  // namespace

TEST_CASE("fused FITC passes agree with the CPU backend's unfused stages to 1e-10", "[likelihood][fitc]") {
  if (!opencl_backend()) WARN("no OpenCL device (" << opencl_unavailable_reason() << "): the CPU passes only");
  const std::vector<Case> cases = {
      {37, 5, 1, 3, false, 0},  {100, 1, 2, 4, false, 0}, {20, 33, 3, 5, false, 0},  {64, 16, 4, 1, false, 1},
      {257, 40, 6, 7, true, 0}, {95, 12, 5, 9, true, 2},  {300, 37, 3, 59, false, 0}, {33, 9, 2, 2, false, 2},
  };
  for (const auto& [label, fused] : fused_backends()) {
    for (const Case& c : cases) {
      INFO(label << ": N " << c.N << " M " << c.M << " q " << c.q << " D " << c.D << (c.tied ? " tied" : " free") << " kernel "
                << c.kernel);
      Eigen::MatrixXd X, Y;
      make_data(c.N, c.q, c.D, static_cast<unsigned>(c.N + c.M), X, Y);
      const Eigen::MatrixXd Z = c.tied ? Eigen::MatrixXd(X.topRows(c.M))
                                       : Eigen::MatrixXd(1.2 * Eigen::MatrixXd::Random(c.M, c.q));
      auto k = make_kernel(c.kernel, c.q);
      compute::Backend& ref = unfused_cpu_backend();
      likelihood::FitcLikelihood lc(ref, Y), lo(*fused, Y);
      LikelihoodProblem pc{&ref, &lc, k.get(), c.N, c.M, c.q, true};
      LikelihoodProblem po{fused, &lo, k.get(), c.N, c.M, c.q, true};
      const Eigen::VectorXd t = pc.pack(X, Z, std::log(40.0));
      Eigen::VectorXd gc, go;
      const double vc = pc(t, &gc), vo = po(t, &go);
      CHECK(lo.fused());
      CHECK_FALSE(lc.fused());
      CHECK(std::abs(vo - vc) <= 1e-10 * std::abs(vc));
      const Eigen::Index nx = c.N * c.q, nz = c.M * c.q, np = k->num_params();
      CHECK(rel(go.head(nx), gc.head(nx)) <= 1e-10);                 // dX
      CHECK(rel(go.segment(nx, nz), gc.segment(nx, nz)) <= 1e-10);   // dZ
      CHECK(rel(go.segment(nx + nz, np), gc.segment(nx + nz, np)) <= 1e-10);  // kernel parameters
      CHECK(std::abs(go[nx + nz + np] - gc[nx + nz + np]) <= 1e-10 * std::abs(gc[nx + nz + np]));  // log beta
      // dL/dY (the GPDM's outputs are latent points), and the posterior prediction uses.
      Eigen::MatrixXd dYc, dYo, Wc, Qc, Wo, Qo;
      compute::DeviceMatrix Xc = ref.upload(X), Zc = ref.upload(Z), Xo = fused->upload(X), Zo = fused->upload(Z),
                            dXc = ref.allocate(c.N, c.q), dXo = fused->allocate(c.N, c.q);
      likelihood::LikelihoodGradient g1, g2;
      g1.dY = &dYc, g2.dY = &dYo;
      g1.dX = &dXc, g2.dX = &dXo;
      lc.evaluate(Xc, &Zc, *k, std::log(40.0), &g1);
      lo.evaluate(Xo, &Zo, *k, std::log(40.0), &g2);
      CHECK(rel(Eigen::Map<Eigen::VectorXd>(dYo.data(), dYo.size()), Eigen::Map<Eigen::VectorXd>(dYc.data(), dYc.size())) <=
            1e-10);
      lc.posterior(Wc, Qc);
      lo.posterior(Wo, Qo);
      CHECK((Wo - Wc).cwiseAbs().maxCoeff() <= 1e-9 * Wc.cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("a fused FITC evaluation moves only M-sized results and makes no N x M buffer", "[likelihood][fitc][opencl]") {
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  const Eigen::Index N = 2613, M = 100, q = 3, D = 59;  // the Table 1 shape
  Eigen::MatrixXd X, Y;
  make_data(N, q, D, 3, X, Y);
  auto k = rbf_bias_white(3, 1.5, 1.0, 0.1, 0.01);
  likelihood::FitcLikelihood lik(*cl, Y);
  compute::DeviceMatrix Xd = cl->upload(X), Zd = cl->upload(X.topRows(M)), dX = cl->allocate(N, q),
                        dZ = cl->allocate(M, q);
  likelihood::LikelihoodGradient g;
  g.dX = &dX, g.dZ = &dZ;
  lik.evaluate(Xd, &Zd, *k, std::log(100.0), &g);  // the first evaluation makes the workspace
  cl->reset_counts();
  lik.evaluate(Xd, &Zd, *k, std::log(100.0), &g);
  const compute::BackendCounts n = cl->counts();
  INFO("uploads " << n.uploads << " (" << n.bytes_up << " B), downloads " << n.downloads << " (" << n.bytes_down
                  << " B), buffers made " << n.allocations << ", launches " << n.launches);
  REQUIRE(lik.fused());
  // Less than one N x D matrix crosses in all (the unfused stages download N-vectors and
  // CLBlast runs over N x M blocks): the factors up, the M x M / M x D sums down.
  CHECK(n.bytes_up + n.bytes_down < static_cast<long>(N * D * sizeof(double)));
  // The counts of this revision, so that a regression shows: the two buffers made are the
  // sum kernel's temporaries for K_uu and diag K_ff (covariance/composite.cpp: M x M and N x 1),
  // the downloads beyond the passes' two are K_uu and the covariance's diag-gradient sums;
  // the uploads include the passes' two factor buffers and the K_uu gradient, not L_uu^-1
  // (only the unfused stages read it from the device).
  // The downloads are the waits: K_uu (X and Z's NaN check read with it: covariance::
  // CheckedInputs::Answer::Later), the two passes' sums (the gradient pass's with the diag
  // gradient's sum(g) that rbf, bias and white share: FitcPassGradient::sum_g_reduced), and
  // K_uu's gradient contraction, the bias sum and white trace read with it (queued before it:
  // Backend::sum_and_trace_later, answered after the contraction's read, a wait only if not
  // done by then).
  CHECK(n.allocations <= 2);
  CHECK(n.uploads <= 6);
  CHECK(n.downloads <= 4);
  CHECK(n.launches <= 40);
}

TEST_CASE("FITC's host algebra on two threads gives the bits of one", "[likelihood][fitc]") {
  // combine() solves for c and forms A^-1 at once (util/concurrent_tasks.h); with the tasks
  // off they run one after the other. Every output must be the same to the last bit.
  const Eigen::Index N = 300, M = 40, q = 3, D = 7;
  Eigen::MatrixXd X, Y;
  make_data(N, q, D, 11, X, Y);
  auto k = rbf_bias_white(3, 1.5, 1.0, 0.1, 0.01);
  for (compute::Backend* b : test_backends()) {
    INFO("backend " << b->name());
    struct Out {
      double value, dlog_beta;
      Eigen::MatrixXd dX, dZ;
      Eigen::VectorXd dparams;
    };
    const auto run = [&](bool concurrent) {
      ConcurrencySetting s(concurrent);
      likelihood::FitcLikelihood lik(*b, Y);
      compute::DeviceMatrix Xd = b->upload(X), Zd = b->upload(X.topRows(M)), dX = b->allocate(N, q),
                            dZ = b->allocate(M, q);
      b->fill(0, dX);
      b->fill(0, dZ);
      likelihood::LikelihoodGradient g;
      g.dX = &dX, g.dZ = &dZ;
      Out o;
      o.value = lik.evaluate(Xd, &Zd, *k, std::log(100.0), &g);
      o.dlog_beta = g.dlog_beta;
      o.dparams = g.dparams;
      o.dX = b->download(dX);
      o.dZ = b->download(dZ);
      return o;
    };
    const Out one = run(false), two = run(true);
    CHECK(one.value == two.value);
    CHECK(one.dlog_beta == two.dlog_beta);
    CHECK((one.dparams.array() == two.dparams.array()).all());
    CHECK((one.dX.array() == two.dX.array()).all());
    CHECK((one.dZ.array() == two.dZ.array()).all());
  }
}
