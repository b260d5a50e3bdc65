// The command line under hostile use (issues #10, #18): resume accounting checked on the
// iteration count and the iterates, flags that contradict the resumed model, numeric flag
// ranges, and outputs that cannot or must not be written, all refused before training.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "compute/make_backend.h"
#include "model/latent_variable_model.h"
#include "run_tclvm.h"
#include "support/paths.h"
#include "support/text.h"
#include "util/safe_file.h"

using Catch::Matchers::Contains;
using tclvm::test::run_tclvm;
namespace fs = std::filesystem;

namespace {
std::unique_ptr<tclvm::model::LatentVariableModel> load(const std::string& path) {
  static auto cpu = tclvm::compute::make_backend("cpu");
  return tclvm::model::LatentVariableModel::load(*cpu, path);
}
const std::vector<std::string> kSmall = {"-M", "20", "--checkpoint-every", "10", "--device", "cpu"};
std::vector<std::string> train(std::vector<std::string> args) {
  args.insert(args.begin(), "train");
  args.insert(args.end(), kSmall.begin(), kSmall.end());
  return args;
}
}  // namespace

TEST_CASE("tclvm train --resume continues to the asked total with the uninterrupted iterates", "[cli][train][resume]") {
  const auto dir = tclvm::test::temp_dir("cli-resume");
  const std::string straight = (dir / "straight.tclvm").string(), part = (dir / "part.tclvm").string();
  const auto a = run_tclvm(train({"--iterations", "30", "--out", straight}));
  INFO(a.out << a.err);
  REQUIRE(a.status == 0);
  const auto b = run_tclvm(train({"--iterations", "20", "--out", part}));
  REQUIRE(b.status == 0);
  CHECK(load(part)->training.iterations == 20);
  const auto c = run_tclvm({"train", "--resume", part, "--iterations", "30", "--checkpoint-every", "10", "--device", "cpu", "--out", part});
  INFO(c.out << c.err);
  REQUIRE(c.status == 0);
  CHECK_THAT(c.out, Contains("resuming " + part + " at iteration 20"));
  CHECK_THAT(c.out, Contains("iterations: asked for 30 in total, 30 done (20 of them before this run)"));
  const auto s = load(straight), r = load(part);
  CHECK(r->training.iterations == 30);
  CHECK(r->params() == s->params());  // bit for bit the uninterrupted run's iterates
  CHECK(r->training.objective == s->training.objective);
  CHECK_THAT(run_tclvm({"info", part}).out, Contains("training: 30 iterations"));

  // Asking for no more than is done changes nothing and says so.
  const std::string before = tclvm::test::read_all(part);
  const auto d = run_tclvm({"train", "--resume", part, "--iterations", "30", "--checkpoint-every", "10", "--device", "cpu", "--out", part});
  CHECK(d.status == 1);
  CHECK_THAT(d.err, Contains("--iterations 30 is the total to reach") && Contains("has done 30 already"));
  CHECK_THAT(d.out, !Contains("objective 0 -> inf"));
  CHECK(tclvm::test::read_all(part) == before);

  // Flags that describe another model are refused, not ignored.
  for (const auto& [flag, value, says] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"--latent-dim", "5", "--latent-dim 5 contradicts the model being resumed"},
           {"--inducing", "7", "--inducing 7 contradicts"},
           {"--approx", "full", "--approx full contradicts"},
           {"--beta", "5", "--beta 5 contradicts"},
           {"--dynamics", "gp", "--dynamics cannot be given with --resume"},
           {"--data", "x.amc", "--data cannot be given with --resume"}}) {
    const auto e = run_tclvm({"train", "--resume", part, "--iterations", "40", flag, value, "--device", "cpu", "--out", part});
    INFO(flag);
    CHECK(e.status == 1);
    CHECK_THAT(e.err, Contains(says));
  }
  const auto same = run_tclvm({"train", "--resume", part, "--iterations", "31", "--latent-dim", "3", "--checkpoint-every", "10", "--device", "cpu", "--out", part});
  CHECK(same.status == 0);  // agreeing with the model is fine
  CHECK(tclvm::test::read_all(part) != before);
}

TEST_CASE("tclvm numeric flags out of range are refused naming the flag", "[cli][hostile]") {
  const auto dir = tclvm::test::temp_dir("cli-flags");
  const std::string out = (dir / "m.tclvm").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"train", "--iterations", "3000000000", "--out", out}, "--iterations 3000000000: must be in [1, 2147483647]"},
      {{"train", "--iterations", "0", "--out", out}, "--iterations 0: must be in"},
      {{"train", "--seed", "-1", "--out", out}, "--seed -1: must be in [0, 4294967295]"},
      {{"train", "--beta", "1e-300", "--out", out}, "--beta 1e-300: must be in [1e-8, 1e8]"},
      {{"train", "--beta", "nan", "--out", out}, "--beta nan"},
      {{"train", "--checkpoint-every", "-1", "--out", out}, "--checkpoint-every -1: must be >= 0"},
      // -1 is the config's "not given": typed, it is refused like -5 (it was taken as the default).
      {{"train", "--restart-every", "-1", "--out", out}, "--restart-every -1: must be >= 0"},
      // Every parameter fixed: NLopt's "empty parameter vector" named neither --fix nor the cause.
      {{"train", "--fix", "*", "-M", "5", "--iterations", "2", "--device", "cpu", "--out", out},
       "every parameter of the model is held fixed"},
      {{"train", "--dynamics", "gp", "--dynamics-inducing", "5", "--out", out},
       "--dynamics-inducing applies to --dynamics gp-fitc (the FITC dynamics), not --dynamics gp"},
      {{"export", "--fps", "1e-308", "--amc", "x.amc", "--bvh", out}, "--fps 1e-308: must be at least 0.01 frames a second"},
      {{"info", "--fps", "nan", "x.amc"}, "--fps nan: must be > 0 and finite"},
      {{"generate", "--seed", "-1", "--out", out}, "--seed -1: must be in"},
      {{"generate", "--fps", "1000", "--out", out}, "--fps 1000: must be in [10, 240]"},
      {{"simulate", "--model", out, "--from", "walk", "--bvh", out, "--steps", "2000000000"}, "--steps 2000000000: must be >= 1 and at most 1000000"},
      {{"info", "--fps", "-30", "x.amc"}, "--fps -30: must be > 0 and finite, at most 10000"},
      {{"info", "--fps", "1e300", "x.amc"}, "at most 10000"},
      // The value as the user typed it: std::to_string would print 1e-300 as 0.000000.
      {{"info", "--fps", "-1e-9", "x.amc"}, "--fps -1e-09: must be > 0"},
      {{"export", "--scale", "-2.5e-7", "--amc", "x.amc", "--bvh", out}, "--scale -2.5e-07: must be > 0"},
      {{"generate", "--noise", "7.25", "--out", out}, "--noise 7.25: must be in [0, 5] degrees"},
      {{"export", "--fps", "nan", "--amc", "x.amc", "--bvh", out}, "--fps nan: must be > 0 and finite"},
      {{"view", "--fps", "nan", "x.bvh", "--out", out}, "--fps nan: must be > 0 and finite"},
      {{"view", "--fps", "-1", "x.bvh", "--out", out}, "--fps -1: must be > 0"},
      {{"view", "--fps", "inf", "x.bvh", "--out", out}, "--fps inf: must be > 0 and finite"},
      {{"reconstruct", "--model", out, "--asf", "x.asf", "--amc", "x.amc", "--missing", "leg", "--from", "2", "--out", out,
        "--iterations", "0"}, "--iterations 0: must be in [1, 2147483647]"},
      {{"reconstruct", "--model", out, "--asf", "x.asf", "--amc", "x.amc", "--missing", "leg", "--from", "2", "--out", out,
        "--iterations", "3000000000"}, "--iterations 3000000000: must be in [1, 2147483647]"},
      {{"generate", "--walks", "-1", "--out", out}, "--walks -1: must be in [0, 99]"},
      {{"generate", "--runs", "100", "--out", out}, "--runs 100: must be in [0, 99]"},
      {{"generate", "--walks", "0", "--runs", "0", "--out", out}, "--walks 0 --runs 0: at least one trial"},
      {{"generate", "--subjects", "0", "--out", out}, "--subjects 0: must be in [1, 20]"},
  };
  for (const auto& [args, says] : cases) {
    const auto r = run_tclvm(args);
    INFO(args[0] << " " << args[1] << " " << args[2] << ": " << r.err);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(says));
    CHECK_THAT(r.err, !Contains("LbfgsOptions") && !Contains("generate_gait:"));
  }
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("tclvm train checks --out before training and never replaces a non-file", "[cli][hostile][writes]") {
  const auto dir = tclvm::test::temp_dir("cli-out");
  const auto missing = run_tclvm({"train", "--iterations", "5", "--out", (dir / "no" / "m.tclvm").string()});
  CHECK(missing.status == 1);
  CHECK_THAT(missing.err, Contains("--out") && Contains("does not exist"));
  CHECK_THAT(missing.out, !Contains("iter "));  // refused before the first iteration
  const auto folder = run_tclvm({"train", "--iterations", "5", "--out", dir.string()});
  CHECK(folder.status == 1);
  CHECK_THAT(folder.err, Contains("is a directory"));
  const auto device = run_tclvm({"train", "--iterations", "5", "--out", "/dev/null"});
  CHECK(device.status == 1);
  CHECK_THAT(device.err, Contains("not a regular file"));
  CHECK(fs::is_character_file("/dev/null"));
  // A second training on an output another one holds is refused at once.
  const std::string out = (dir / "busy.tclvm").string();
  {
    const tclvm::OutputLock held(out);
    const auto busy = run_tclvm({"train", "--iterations", "5", "--out", out});
    CHECK(busy.status == 1);
    CHECK_THAT(busy.err, Contains("is being written by another process"));
  }
  CHECK_FALSE(fs::exists(out + ".lock"));
  const auto ok = run_tclvm(train({"--iterations", "10", "--out", out}));
  CHECK(ok.status == 0);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  CHECK(left == std::vector<std::string>{"busy.tclvm"});  // no temporary or lock file stays
}

TEST_CASE("tclvm info on a directory or an inconsistent model names the file", "[cli][hostile]") {
  const auto dir = tclvm::test::temp_dir("cli-info");
  const auto d = run_tclvm({"info", (dir / "x.tclvm").string()});
  CHECK(d.status == 1);
  CHECK_THAT(d.err, Contains((dir / "x.tclvm").string()));
  fs::create_directory(dir / "m.tclvm");
  const auto isdir = run_tclvm({"info", (dir / "m.tclvm").string()});
  CHECK(isdir.status == 1);
  CHECK_THAT(isdir.err, Contains((dir / "m.tclvm").string() + ": is a directory"));
}

// Found by fuzzing: an --out folder that is a file (or under one) gave std::filesystem's
// "cannot create directories: Not a directory [m.tclvm]"; now the flag and what is wrong.
TEST_CASE("commands writing into an --out folder refuse a file there by name", "[cli][hostile][writes]") {
  const auto dir = tclvm::test::temp_dir("cli-out-folder");
  const std::string file = (dir / "plain.txt").string();
  std::ofstream(file) << "not a folder\n";
  const std::string drivers = TCLVM_DRIVERS_DIR;
  const std::vector<std::pair<tclvm::test::Run, std::string>> runs = {
      {run_tclvm({"generate", "--out", file}), "--out " + file + ": is a file, not a folder"},
      {run_tclvm({"generate", "--out", file + "/sub"}), "--out " + file + "/sub: '" + file + "' is a file, not a folder"},
      {tclvm::test::run_program(drivers + "/figures", {"--figure", "3", "--out", file}), "--out " + file + ": is a file"},
      {tclvm::test::run_program(drivers + "/crossval", {"--out", file, "--trials", "1"}), "--out " + file + ": is a file"}};
  for (const auto& [r, message] : runs) {
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Contains(message));
  }
  CHECK(tclvm::test::read_all(file) == "not a folder\n");
}
