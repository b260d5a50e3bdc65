// A training's digits do not depend on the CPU: Table 1's model (q = 3, M = 100) trained
// for 100 iterations on three generated subjects (2757 rows, so that Eigen's products block
// their inner dimension) ends at the objective and gradient recorded here, bit for bit, on
// both backends. Before util/eigen_blocking.h fixed Eigen's blocking, its panels came from
// the CPU's L1 size: with a 48 KiB L1 (an AMD EPYC of the AVX-512 kind) this training ended
// elsewhere on both backends (OpenCL's M x M algebra is Eigen's on the host), and the same
// binary trained Table 1 to other digits there than on an AVX2 EPYC (README, Performance).
// PoCL's own code generation did not move them (AVX2 and AVX-512 kernels: the same bits);
// the number of its compute units does (the fused passes' partial sums), so OpenCL's bits
// are checked where it has the two of this project's machines.
// When a change of the code moves these bits it moves the README's digits too: regenerate
// those, then record these (the failure prints the new values).
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "compute/opencl/opencl_backend.h"
#include "data/generated.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "support/backends.h"
#include "support/skip.h"

using namespace tclvm;

namespace {

struct Bits {
  double objective, gradient_norm2, first, last;
};

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

Bits trained(compute::Backend& b) {
  synth::GaitOptions three;
  three.subjects = 3;
  const data::MissingDataProtocol p = data::generated_missing_data(three);
  const data::Sequences train = p.training.concatenate();
  const std::vector<model::Index> lengths = train.lengths();
  const model::Normalisation norm{p.normalisation.bias.transpose(), p.normalisation.scale.transpose()};
  auto m = model::build_model(b, model::ModelSpec::published_table1(3, 100), p.normalisation.apply(train.Y), norm,
                              model::make_sequences(lengths, train.activities));
  // A first evaluation's sums may round alike in both orders; a training's path takes up
  // the first bit that differs.
  optimise::TrainOptions o;
  o.lbfgs.max_iterations = 100;
  optimise::train(*m, o);
  Eigen::VectorXd g;
  const double f = m->objective(m->params(), &g);
  return {f, g.squaredNorm(), g[0], g[g.size() - 1]};
}

void check_bits(const Bits& got, const Bits& recorded) {
  INFO("got objective " << hex(got.objective) << ", |g|^2 " << hex(got.gradient_norm2) << ", g[0] " << hex(got.first)
                        << ", g[last] " << hex(got.last));
  CHECK(got.objective == recorded.objective);
  CHECK(got.gradient_norm2 == recorded.gradient_norm2);
  CHECK(got.first == recorded.first);
  CHECK(got.last == recorded.last);
}

bool native_build() {
#if defined(__AVX__)
  return true;  // -march=native (TCLVM_NATIVE): Eigen sums with this CPU's own vectors
#else
  return false;
#endif
}

}  // namespace

TEST_CASE("the CPU backend trains to the recorded bits on every CPU", "[portable][cpu]") {
  if (native_build()) TCLVM_SKIP("a native build (TCLVM_NATIVE) sums with this CPU's own vectors");
  check_bits(trained(tclvm::test::cpu_backend()),
             {0x1.a9ccf0407ef32p+16, 0x1.278ab098244f8p+34, -0x1.37170cb7630ecp+6, 0x1.73e48fb63e264p+9});
}

TEST_CASE("the OpenCL backend trains to the recorded bits on every CPU", "[portable][opencl]") {
  if (native_build()) TCLVM_SKIP("a native build (TCLVM_NATIVE) sums with this CPU's own vectors");
  TCLVM_REQUIRE_OPENCL_BACKEND(cl);
  // The fused passes add their rows in compute units x 4 partial sums (opencl/tuning.cpp):
  // the bits were recorded with 2 units, this project's machines' two cores.
  const auto* device = dynamic_cast<const compute::OpenClBackend*>(cl);
  REQUIRE(device);
  if (device->compute_units() != 2)
    TCLVM_SKIP("the device has " << device->compute_units()
                                 << " compute units; the recorded bits are 2 units' (their partial sums)");
  check_bits(trained(*cl), {0x1.a979e4b8b8148p+16, 0x1.dc3d43c7fbee8p+31, -0x1.5e1b6544a89ffp+5, 0x1.73eb4b5920bafp+9});
}
