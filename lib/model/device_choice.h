#pragma once
// --device auto, the default: which backend evaluates *this* model fastest on this machine.
//
// Which backend is faster depends on the machine (PoCL compiles the fused FITC passes for
// the CPU it runs on; a GPU changes everything), on the build (the CPU backend's Eigen code
// is portable SSE2 unless -DTCLVM_NATIVE=ON) and on the model's shape (N, M, the terms).
// A fixed default is wrong somewhere, so the model is timed: one objective + gradient on
// the CPU backend and on the first OpenCL device with double precision; OpenCL wins when it
// is at least 1.5x faster (near a tie the CPU backend, the reference, keeps the model).
// The answer is cached per machine, build, kernel sources and model shape under the user's cache
// folder ($XDG_CACHE_HOME/tclvm, else ~/.cache/tclvm), so it costs a second or two once,
// and so that a resumed training picks the same device as the run it continues.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "model/latent_variable_model.h"

namespace tclvm::model {

struct DeviceTiming {
  std::string spec;     // "cpu", "opencl:0:0"
  double ms = 0;        // median wall time of one objective + gradient (0: not timed)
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
