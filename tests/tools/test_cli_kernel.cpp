// tclvm train --kernel: a spec of the registry's grammar reaches the model, its file and
// `tclvm info`; a bad spec fails before any data is read, naming where it goes wrong.
#include <catch2/catch.hpp>

#include "run_tclvm.h"
#include "support/paths.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;

TEST_CASE("tclvm train --kernel trains and saves a nested kernel spec", "[cli][train][kernel]") {
  const auto dir = tclvm::test::temp_dir("cli-kernel");
  const std::string model = (dir / "k.tclvm").string();
  const std::string spec = "sum(product(rbfard,linear),bias,white)";
  const auto r = run_tclvm({"train", "--kernel", spec, "--iterations", "5", "-M", "20", "--out", model});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("kernel " + spec));
  const auto info = run_tclvm({"info", model});
  INFO(info.out << info.err);
  CHECK(info.status == 0);
  CHECK_THAT(info.out, Contains("kernel " + spec + ":") && Contains("rbfard.inverse_width") && Contains("linear.variance"));
  // The model file rebuilds the kernel from its spec: resuming trains on.
  const auto more = run_tclvm({"train", "--resume", model, "--iterations", "8", "--out", model});
  INFO(more.out << more.err);
  CHECK(more.status == 0);
  tclvm::test::check_tclvm_refuses({"train", "--resume", model, "--kernel", "rbf", "--out", model},
                                   Contains("--kernel cannot be given with --resume") && Contains("keeps its own kernel"));
}

TEST_CASE("tclvm train --kernel rejects a bad spec naming the place and the known kernels", "[cli][train][kernel]") {
  tclvm::test::check_tclvm_refuses({"train", "--kernel", "sum(rbf,,white)", "--out", "x.tclvm"},
                                   Contains("kernel 'sum(rbf,,white)' at character 9: expected a kernel name"));
  tclvm::test::check_tclvm_refuses({"train", "--kernel", "sum(rbf,cubic)", "--out", "x.tclvm"},
                                   Contains("unknown kernel 'cubic'") && Contains("rbfard"));
}
