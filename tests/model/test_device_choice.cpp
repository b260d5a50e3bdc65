// --device auto: the model is timed on the CPU backend and the first fp64 OpenCL device, the
// faster keeps it, the answer is cached (per machine, kernels and model shape), and nothing
// about the device can make the choice throw or change the model's numbers.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "compute/devices.h"
#include "compute/make_backend.h"
#include "model/device_choice.h"
#include "model/model_builder.h"
#include "support/opencl_devices.h"
#include "support/paths.h"
#include "support/skip.h"
#include "support/text.h"
#include "util/error.h"

using namespace tclvm;
using namespace tclvm::model;
using Catch::Contains;

namespace {

// A small published-Table-1 model (FITC mapping, MLP back-constraint, GPDM per activity).
std::unique_ptr<LatentVariableModel> small_model(compute::Backend& b) {
  Eigen::MatrixXd Y(70, 5);
  for (Index i = 0; i < 70; ++i)
    Y.row(i) << std::cos(0.3 * i), std::sin(0.3 * i), std::cos(0.6 * i), 0.1 * i / 70.0, std::sin(0.9 * i);
  Y.rowwise() -= Y.colwise().mean();
  return build_model(b, ModelSpec::published_table1(3, 12), Y, {}, make_sequences({30, 25, 15}, {"walk", "run", "walk"}));
}

// Sets an environment variable for one scope and puts the old value back.
struct ScopedEnv {
  std::string name, old;
  bool had;
  ScopedEnv(const char* n, const char* value) : name(n) {
    const char* o = std::getenv(n);
    had = o != nullptr;
    if (had) old = o;
    if (value) setenv(n, value, 1);
    else unsetenv(n);
  }
  ~ScopedEnv() {
    if (had) setenv(name.c_str(), old.c_str(), 1);
    else unsetenv(name.c_str());
  }
};

std::string fresh_cache_home(const std::string& tag) {
  return tclvm::test::temp_dir(("device_choice_" + tag).c_str()).string();
}

}  // namespace

TEST_CASE("auto times the two backends in alternating turns, each the second of two calls, and names a failing device",
          "[model][device]") {
  std::string calls;
  const std::function<void()> a = [&] { calls += 'a'; };
  const std::function<void()> b = [&] { calls += 'b'; };
  const AlternateTiming t = time_alternately(a, &b, 4, 60.0);
  CHECK(calls == "aabb" "aabb" "aabb" "aabb");  // four pairs of turns, one timing each
  CHECK(t.a.size() == 4);
  CHECK(t.b.size() == 4);
  CHECK(t.b_failure.empty());
  CHECK(t.a_ms() == *std::min_element(t.a.begin(), t.a.end()));
  CHECK(t.b_ms() == *std::min_element(t.b.begin(), t.b.end()));

  // b failing is b's failure: a is still timed, b no further.
  calls.clear();
  int b_calls = 0;
  const std::function<void()> b_fails_third = [&] {
    calls += 'b';
    if (++b_calls == 3) throw Error("device lost");
  };
  const AlternateTiming f = time_alternately(a, &b_fails_third, 4, 60.0);
  CHECK(calls == "aabb" "aab" "aa" "aa");  // b's third call throws
  CHECK(f.b_failure == "device lost");
  CHECK(f.b.empty());
  CHECK(f.b_ms() == 0);
  CHECK(f.a.size() == 4);

  // No b: a alone; an exception from a is not b's and propagates.
  calls.clear();
  CHECK(time_alternately(a, nullptr, 3, 60.0).a.size() == 3);
  CHECK(calls == "aa" "aa" "aa");
  const std::function<void()> a_fails = [] { throw Error("cpu broke"); };
  CHECK_THROWS_WITH(time_alternately(a_fails, &b, 3, 60.0), Contains("cpu broke"));

  // The budget ends the timing after at least one pair.
  calls.clear();
  CHECK(time_alternately(a, &b, 7, 0.0).a.size() == 1);
  CHECK(calls == "aabb");
}

TEST_CASE("the device spec defaults to TCLVM_DEVICE, else auto", "[model][device]") {
  {
    ScopedEnv env("TCLVM_DEVICE", nullptr);
    CHECK(resolve_device_spec("") == "auto");
    CHECK(compute::default_backend_choice().spec == "auto");
    CHECK(compute::make_backend("auto")->name() == "cpu");  // decided per model, later
  }
  ScopedEnv env("TCLVM_DEVICE", "opencl");
  CHECK(resolve_device_spec("") == "opencl");
  CHECK(resolve_device_spec("cpu") == "cpu");
  CHECK(make_backend_for_model("auto")->name() == "cpu");
  CHECK_THROWS_WITH(make_backend_for_model("gpu"), Contains("'gpu'") && Contains("auto, cpu, opencl"));
}

TEST_CASE("a named device is not timed and the model does not move", "[model][device]") {
  auto backend = compute::make_backend("cpu");
  auto m = small_model(*backend);
  const auto* before = m.get();
  const DeviceChoice c = place_on_fastest_device("cpu", backend, m);
  CHECK_FALSE(c.automatic);
  CHECK(c.timings.empty());
  CHECK(c.spec == "cpu");
  CHECK(m.get() == before);
  CHECK(c.reason == "named by --device");
}

TEST_CASE("auto times both backends, keeps the faster, caches it, and the model's numbers do not change",
          "[model][device]") {
  const ScopedEnv cache("XDG_CACHE_HOME", fresh_cache_home("auto").c_str());
  auto backend = compute::make_backend("cpu");
  auto m = small_model(*backend);
  const Eigen::VectorXd theta = m->params();
  Eigen::VectorXd g_cpu;
  const double f_cpu = m->objective(theta, &g_cpu);

  const DeviceChoice c = place_on_fastest_device("auto", backend, m);
  CHECK(c.automatic);
  if (!test::has_fp64_opencl_device()) {
    CHECK(c.spec == "cpu");
    CHECK_THAT(c.reason, Contains("only backend"));
    TCLVM_SKIP("no OpenCL device with double precision: nothing to compare the CPU backend with");
  }
  REQUIRE(c.timings.size() == 2);
  CHECK(c.timings[0].spec == "cpu");
  CHECK(c.timings[0].ms > 0);
  CHECK(c.timings[1].failure.empty());
  CHECK(c.timings[1].ms > 0);
  const bool opencl_faster = c.timings[1].ms * 1.5 < c.timings[0].ms;  // clearly faster, or the reference stays
  CHECK(c.spec == (opencl_faster ? c.timings[1].spec : std::string("cpu")));
  CHECK(backend->name() == c.spec);
  CHECK(&m->mapping().likelihood() != nullptr);
  CHECK_THAT(c.reason, Contains("timed now") && Contains("cached in") && Contains("per objective + gradient"));
  // Moved through the archive: the same parameters bit for bit, the same objective to the
  // backends' agreement.
  CHECK(m->params() == theta);
  Eigen::VectorXd g;
  const double f = m->objective(theta, &g);
  CHECK(f == Approx(f_cpu).epsilon(1e-10));
  CHECK((g - g_cpu).norm() <= 1e-8 * (1 + g_cpu.norm()));

  // The cache holds one line for this model, naming the winner.
  const std::string text = test::read_all(device_cache_path());
  CHECK_THAT(text, Contains(model_shape_key(*m)) && Contains("\t" + c.spec + "\t"));

  // A second command with the same model reads the cache and does not time.
  auto backend2 = compute::make_backend("cpu");
  auto m2 = small_model(*backend2);
  const ScopedEnv no_env("TCLVM_DEVICE", nullptr);
  const DeviceChoice again = place_on_fastest_device("", backend2, m2);  // "" with TCLVM_DEVICE unset: auto
  CHECK(again.automatic);
  CHECK(again.from_cache);
  CHECK(again.timings.empty());
  CHECK(again.spec == c.spec);
}

TEST_CASE("the cache is what decides once written, and a broken cache file is ignored", "[model][device]") {
  if (!test::has_fp64_opencl_device()) TCLVM_SKIP("no OpenCL device with double precision");
  const ScopedEnv cache("XDG_CACHE_HOME", fresh_cache_home("cache").c_str());
  auto backend = compute::make_backend("cpu");
  auto m = small_model(*backend);
  const DeviceChoice first = place_on_fastest_device("auto", backend, m);
  REQUIRE(first.timings.size() == 2);
  // Say the other device won: a later run must follow the cache, without timing.
  const std::string path = device_cache_path();
  std::string text = test::read_all(path);
  const std::string loser = first.spec == "cpu" ? first.timings[1].spec : "cpu";
  const auto at = text.find("\t" + first.spec + "\t");
  REQUIRE(at != std::string::npos);
  text.replace(at, first.spec.size() + 2, "\t" + loser + "\t");
  {
    std::ofstream out(path);
    out << "garbage without tabs\n\x01\x02 binary\tgpu:9\tx\n" << text;
  }
  auto backend2 = compute::make_backend("cpu");
  auto m2 = small_model(*backend2);
  const DeviceChoice cached = place_on_fastest_device("auto", backend2, m2);
  CHECK(cached.from_cache);
  CHECK(cached.timings.empty());
  CHECK(cached.spec == loser);
  CHECK(backend2->name() == loser);
  CHECK_THAT(cached.reason, Contains("cached in " + path));

  // Another model shape is not answered by this one's line: it is timed.
  Eigen::MatrixXd Y = Eigen::MatrixXd::Random(40, 3);
  auto backend3 = compute::make_backend("cpu");
  ModelSpec spec;
  spec.model.latent_dim = 2;
  spec.model.inducing = 8;
  auto m3 = build_model(*backend3, spec, Y, {}, make_sequences({40}, {"walk"}));
  CHECK(model_shape_key(*m3) != model_shape_key(*m2));
  const DeviceChoice other = place_on_fastest_device("auto", backend3, m3);
  CHECK_FALSE(other.from_cache);
  CHECK(other.timings.size() == 2);
}

TEST_CASE("a cache that cannot be written costs only the cache", "[model][device]") {
  if (!test::has_fp64_opencl_device()) TCLVM_SKIP("no OpenCL device with double precision");
  const std::string home = fresh_cache_home("unwritable");
  const std::string blocker = home + "/tclvm";
  std::ofstream(blocker) << "a file where the cache folder should be\n";
  const ScopedEnv cache("XDG_CACHE_HOME", home.c_str());
  auto backend = compute::make_backend("cpu");
  auto m = small_model(*backend);
  const DeviceChoice c = place_on_fastest_device("auto", backend, m);
  CHECK(c.timings.size() == 2);
  CHECK_THAT(c.reason, Contains("not cached"));
}

TEST_CASE("auto refuses a model that does not start on the CPU backend", "[model][device]") {
  if (!test::has_fp64_opencl_device()) TCLVM_SKIP("no OpenCL device with double precision");
  auto backend = compute::make_backend("opencl");
  auto m = small_model(*backend);
  CHECK_THROWS_WITH(place_on_fastest_device("auto", backend, m), Contains("must start on the CPU backend"));
}
