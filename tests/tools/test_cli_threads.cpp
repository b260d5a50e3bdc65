// $TCLVM_THREADS (util/concurrent_tasks.h): with the objective's terms at once (the default)
// and one after another (1), a training writes the same model file byte for byte, on the
// suite's device; a bad value is refused, named.
#include <catch2/catch.hpp>

#include <filesystem>

#include "run_tclvm.h"
#include "support/env.h"
#include "support/paths.h"
#include "support/text.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;

namespace {
tclvm::test::Run train(const std::string& out) {
  return run_tclvm({"train", "--iterations", "15", "-M", "20", "--dynamics", "gp-fitc", "--dynamics-diff",
                    "--dynamics-inducing", "12", "--back-constraint", "mlp:5", "--activities", "walk:1-8 run:9-12",
                    "--out", out});
}
}  // namespace

TEST_CASE("TCLVM_THREADS: terms at once and in turn train to the same file, a bad value is refused", "[cli][threads]") {
  const auto dir = tclvm::test::temp_dir("cli-threads");
  const std::string at_once = (dir / "at_once.tclvm").string(), in_turn = (dir / "in_turn.tclvm").string();
  tclvm::test::ScopedEnv threads("TCLVM_THREADS");
  threads.unset();
  const auto a = train(at_once);
  INFO(a.out << a.err);
  REQUIRE(a.status == 0);
  threads.set("1");
  const auto b = train(in_turn);
  INFO(b.out << b.err);
  REQUIRE(b.status == 0);
  CHECK(tclvm::test::read_all(at_once) == tclvm::test::read_all(in_turn));
  threads.set("two");
  const auto bad = train((dir / "bad.tclvm").string());
  tclvm::test::check_refused(bad, Contains("$TCLVM_THREADS must be 1") && Contains("got 'two'"));
  CHECK_FALSE(std::filesystem::exists(dir / "bad.tclvm"));
  std::filesystem::remove_all(dir);
}
