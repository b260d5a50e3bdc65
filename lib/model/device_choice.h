#pragma once
// --device auto, the default: which backend evaluates *this* model fastest on this machine.
//
// Which backend is faster depends on the machine (PoCL compiles the fused FITC passes for
// the CPU it runs on; a GPU changes everything), on the build (the CPU backend's Eigen code
// is portable SSE2 unless -DTCLVM_NATIVE=ON) and on the model's shape (N, M, the terms).
// A fixed default is wrong somewhere, so the model is timed: one objective + gradient on
// the CPU backend and on the first OpenCL device with double precision, in alternation
// (time_alternately); OpenCL wins when it is at least 1.5x faster (near a tie the CPU
// backend, the reference, keeps the model).
// The answer is cached per machine, build, kernel sources and model shape under the user's cache
// folder ($XDG_CACHE_HOME/tclvm, else ~/.cache/tclvm), so it costs a few seconds once,
// and so that a resumed training picks the same device as the run it continues.
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "model/latent_variable_model.h"

namespace tclvm::model {

struct DeviceTiming {
  std::string spec;     // "cpu", "opencl:0:0"
  double ms = 0;        // fastest wall time of one objective + gradient (0: not timed; time_alternately)
  std::string failure;  // why this device was not usable (empty: it was)
};

struct DeviceChoice {
  std::string spec;                    // the device the model now runs on
  std::string reason;                  // one line for the user: what was compared, or why not
  std::vector<DeviceTiming> timings;   // empty when read from the cache or not compared
  bool from_cache = false;
  bool automatic = false;              // chosen by auto (else named by --device or TCLVM_DEVICE)
};

// "" -> $TCLVM_DEVICE when set, else "auto". Any other spec is returned unchanged.
std::string resolve_device_spec(const std::string& spec);

// For a spec that resolves to "auto": `backend` must be a CPU backend holding `m`. Times m
// on each candidate (cached as above) and, when another device wins, moves m onto it
// (through its archive, so the parameters are bit for bit the same) and replaces backend.
// For any other spec: nothing moves; the choice says the device was named.
// Never throws for a device that fails: that device is reported in timings and skipped.
DeviceChoice place_on_fastest_device(const std::string& spec, std::unique_ptr<compute::Backend>& backend,
                                     std::unique_ptr<LatentVariableModel>& m);

// The backend a spec asks for, "auto" as the CPU backend (place_on_fastest_device moves
// the model once it is built): so a command makes its backend, builds or loads its model,
// then places it.
std::unique_ptr<compute::Backend> make_backend_for_model(const std::string& spec);

// The fastest wall times (ms) of a and b, timed in alternating turns a a, b b, a a, b b, ...:
// up to max_pairs pairs, fewer once budget_s seconds have been spent (at least one).
// - Each turn times the second of two calls: a device is timed as it runs in training, right
//   after an evaluation of its own (the first call builds the OpenCL kernels and buffers and
//   wakes PoCL's threads; right after the other device's, one evaluation took 20-40 % longer).
// - Alternation puts a change of the machine's load on both devices alike; timed in two
//   blocks, it fell on one of them.
// - The fastest turn is what a device can do: on two shared cores PoCL's second thread is at
//   times kept from its core for a whole evaluation (README: 3 timings in 25 took 12 ms, not
//   7), and a median of a few turns swung with it.
// b may be null (a alone); an exception from b is b's failure (b_failure; b is timed no
// further), one from a propagates.
struct AlternateTiming {
  std::vector<double> a, b;  // every timed call, in order (b empty when b was not timed)
  std::string b_failure;
  double a_ms() const { return fastest(a); }  // the fastest turns (0 when none)
  double b_ms() const { return fastest(b); }
 private:
  static double fastest(const std::vector<double>& v) { return v.empty() ? 0 : *std::min_element(v.begin(), v.end()); }
};
AlternateTiming time_alternately(const std::function<void()>& a, const std::function<void()>* b, int max_pairs = 7,
                                 double budget_s = 3.0);

// The cache file (for `tclvm devices` and the tests).
std::string device_cache_path();

// What the cache holds, for `tclvm devices --check`: every line any machine wrote.
struct CachedChoice {
  std::string model_shape, spec, timings;
};
std::vector<CachedChoice> cached_device_choices();

// What the cache keys a choice by: the model's shape (N, D, q, M, kernel, terms), without
// parameter values. Exposed for the tests.
std::string model_shape_key(const LatentVariableModel& m);

}  // namespace tclvm::model
