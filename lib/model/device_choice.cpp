#include "model/device_choice.h"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "compute/devices.h"
#include "compute/embedded_kernels.h"
#include "compute/make_backend.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace tclvm::model {
namespace {

// FNV-1a: a hash that is the same in every build, so the cache survives a rebuild.
std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 1);
  return "unknown cpu";
}

// The binary that holds this code (the tclvm executable, a driver, or the Python module) by
// its size and modification time: a rebuild may change either backend's speed (the CPU
// backend's code is not in the kernel sources), so it is timed again once.
std::string build_identity() {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&fnv1a), &info) || !info.dli_fname) return "unknown build";
  std::error_code ec;
  const auto size = std::filesystem::file_size(info.dli_fname, ec);
  const auto when = std::filesystem::last_write_time(info.dli_fname, ec);
  return std::string(info.dli_fname) + ":" + std::to_string(size) + ":" +
         std::to_string(when.time_since_epoch().count());
}

// The machine as the timing saw it: its CPU, its OpenCL devices and drivers, and the
// kernel sources (new kernels may change the answer).
std::string machine_key(const std::vector<compute::DeviceInfo>& devices) {
  std::string m = cpu_model_name() + "|" + std::to_string(std::thread::hardware_concurrency());
  for (const auto& d : devices)
    m += "|" + d.spec() + " " + d.platform_name + " " + d.device_name + " " + d.driver_version + " " +
         std::to_string(d.compute_units);
  for (const auto& [name, src] : embedded_kernel_sources()) m += "|" + name + ":" + hex(fnv1a(src));
  m += "|" + build_identity();
  return hex(fnv1a(m));
}

// The OpenCL device "opencl" resolves to: the first with double precision.
std::string first_fp64_device(const std::vector<compute::DeviceInfo>& devices, std::string& why_none) {
  for (const auto& d : devices)
    if (d.fp64) return d.spec();
  why_none = devices.empty() ? "no OpenCL device on this machine" : "no OpenCL device with double precision";
  return "";
}

// One cache line: "<machine> <model key>\t<spec>\t<ms cpu>\t<ms other>".
struct CacheLine {
  std::string key, spec, rest;
};

std::vector<CacheLine> read_cache(const std::string& path) {
  std::vector<CacheLine> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    CacheLine c;
    if (!std::getline(s, c.key, '\t') || !std::getline(s, c.spec, '\t')) continue;  // not ours: ignored
    std::getline(s, c.rest);
    if (c.spec != "cpu" && c.spec.rfind("opencl:", 0) != 0) continue;
    lines.push_back(c);
  }
  return lines;
}

// Best effort: a cache that cannot be written costs a timing next time, nothing else.
std::string write_cache(const std::string& path, const CacheLine& entry) {
  try {
    std::filesystem::create_directories(std::filesystem::path(path).parent_path());
    std::string out;
    for (const auto& c : read_cache(path))
      if (c.key != entry.key) out += c.key + "\t" + c.spec + "\t" + c.rest + "\n";
    out += entry.key + "\t" + entry.spec + "\t" + entry.rest + "\n";
    write_file_atomically(path, out, "device cache");
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// One objective + gradient of m at its own parameters, as a timing callable.
std::function<void()> evaluation_of(LatentVariableModel& m) {
  return [&m, theta = Eigen::VectorXd(m.params()), grad = Eigen::VectorXd()]() mutable { m.objective(theta, &grad); };
}

// OpenCL must beat the CPU backend (the reference) by this factor to be chosen: near a tie
// the timing's noise would flip the choice from one first run to the next, and with it the
// last digits of everything trained (the backends sum in different orders).
constexpr double kClearlyFaster = 1.5;

}  // namespace

AlternateTiming time_alternately(const std::function<void()>& a, const std::function<void()>* b, int max_pairs,
                                 double budget_s) {
  using clock = std::chrono::steady_clock;
  AlternateTiming t;
  const auto ms_of = [](const std::function<void()>& f) {  // a turn: the second of two, timed
    f();
    const auto t0 = clock::now();
    f();
    return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  };
  const auto try_b = [&]() -> bool {  // b's failures are b's, reported, and end b's timing
    try {
      t.b.push_back(ms_of(*b));
      return true;
    } catch (const std::exception& e) {
      t.b_failure = e.what();
      t.b.clear();
      return false;
    }
  };
  bool with_b = b != nullptr;
  const auto start = clock::now();
  while (static_cast<int>(t.a.size()) < max_pairs) {
    t.a.push_back(ms_of(a));
    if (with_b) with_b = try_b();
    if (std::chrono::duration<double>(clock::now() - start).count() > budget_s) break;
  }
  return t;
}

namespace {
std::string format_factor(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gx", f);
  return buf;
}

std::string format_ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ms < 10 ? "%.2f ms" : "%.1f ms", ms);
  return buf;
}

}  // namespace

std::string resolve_device_spec(const std::string& spec) {
  if (!spec.empty()) return spec;
  if (const char* env = std::getenv("TCLVM_DEVICE"); env && *env) return env;
  return "auto";
}

std::unique_ptr<compute::Backend> make_backend_for_model(const std::string& spec) {
  const std::string s = resolve_device_spec(spec);
  return compute::make_backend(s == "auto" ? "cpu" : s);
}

std::string device_cache_path() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const std::string base = xdg && *xdg ? std::string(xdg) : std::string(home && *home ? home : "/tmp") + "/.cache";
  return base + "/tclvm/device-choice.txt";
}

std::vector<CachedChoice> cached_device_choices() {
  std::vector<CachedChoice> out;
  for (const auto& c : read_cache(device_cache_path())) {
    const auto space = c.key.find(' ');  // "<machine hash> <model shape>"
    if (space == std::string::npos) continue;
    std::string timings = c.rest;
    std::replace(timings.begin(), timings.end(), '\t', ' ');
    out.push_back({c.key.substr(space + 1), c.spec, timings});
  }
  return out;
}

std::string model_shape_key(const LatentVariableModel& m) {
  const auto& c = m.config();
  std::string k = "N" + std::to_string(m.X().rows()) + " D" + std::to_string(m.Y().cols()) + " q" +
                  std::to_string(c.latent_dim) + " " + to_string(c.mapping.approx) + " M" +
                  std::to_string(c.inducing) + (c.tie_inducing ? "t" : "f") + " " + c.mapping.kernel;
  for (const auto& t : m.terms()) k += " " + t->name() + ":" + std::to_string(t->num_params());
  for (const auto& bc : m.back_constraints().mappings()) k += " bc:" + bc->name();
  return k;
}

DeviceChoice place_on_fastest_device(const std::string& spec, std::unique_ptr<compute::Backend>& backend,
                                     std::unique_ptr<LatentVariableModel>& m) {
  DeviceChoice choice;
  const std::string s = resolve_device_spec(spec);
  if (s != "auto") {
    choice.spec = s;
    choice.reason = spec.empty() ? "named by TCLVM_DEVICE" : "named by --device";
    return choice;
  }
  choice.automatic = true;
  if (backend->name() != "cpu")
    throw Error("place_on_fastest_device: the model must start on the CPU backend (it is on " + backend->name() + ")");
  std::string why_none;
  const auto devices = compute::list_opencl_devices();  // enumerated once: it loads the ICDs
  const std::string other = first_fp64_device(devices, why_none);
  if (other.empty()) {
    choice.spec = "cpu";
    choice.reason = "auto: cpu, the only backend (" + why_none + ")";
    return choice;
  }
  const std::string path = device_cache_path();
  const std::string key = machine_key(devices) + " " + model_shape_key(*m);
  std::string winner;
  for (const auto& c : read_cache(path))
    if (c.key == key && (c.spec == "cpu" || c.spec == other)) {
      winner = c.spec;
      choice.from_cache = true;
      choice.reason = "auto: " + winner + ", chosen for this model and machine when timed (" + c.rest +
                      "; cached in " + path + ")";
    }
  std::unique_ptr<compute::Backend> other_backend;
  std::unique_ptr<LatentVariableModel> other_model;
  const auto move_to_other = [&]() -> std::string {  // empty, or why the device cannot take the model
    try {
      other_backend = compute::make_backend(other);
      other_model = LatentVariableModel::from_archive(*other_backend, m->to_archive());
      return "";
    } catch (const std::exception& e) {
      other_model.reset();
      other_backend.reset();
      return e.what();
    }
  };
  if (!choice.from_cache) {
    DeviceTiming cpu{"cpu", 0, ""};
    DeviceTiming dev{other, 0, move_to_other()};
    const std::function<void()> on_cpu = evaluation_of(*m);
    const std::function<void()> on_other = other_model ? evaluation_of(*other_model) : std::function<void()>();
    const AlternateTiming t = time_alternately(on_cpu, other_model ? &on_other : nullptr);
    cpu.ms = t.a_ms();
    if (dev.failure.empty()) dev.failure = t.b_failure;
    if (dev.failure.empty()) dev.ms = t.b_ms();
    choice.timings = {cpu, dev};
    if (!dev.failure.empty()) {
      choice.spec = "cpu";
      choice.reason = "auto: cpu (" + other + " failed on this model: " + dev.failure + ")";
      other_model.reset();
      return choice;  // not cached: the failure may be passing (memory, a driver)
    }
    winner = dev.ms * kClearlyFaster < cpu.ms ? other : "cpu";
    const std::string times = "cpu " + format_ms(cpu.ms) + ", " + other + " " + format_ms(dev.ms) +
                              " per objective + gradient";
    const std::string unsaved = write_cache(path, {key, winner, times});
    const std::string margin = format_factor(kClearlyFaster);
    choice.reason = "auto: " + winner +
                    (winner == "cpu" ? ", the reference, as " + other + " is not " + margin + " faster for this model ("
                                     : ", " + margin + " faster or more for this model (") +
                    times + ", timed now; " +
                    (unsaved.empty() ? "cached in " + path : "not cached: " + unsaved) + ")";
  } else if (winner != "cpu") {
    if (const std::string failure = move_to_other(); !failure.empty()) {
      choice.spec = "cpu";
      choice.reason = "auto: cpu (" + other + ", the cached choice, failed: " + failure + ")";
      return choice;
    }
  }
  choice.spec = winner;
  if (winner != "cpu") {
    m = std::move(other_model);  // the CPU model goes first: it refers to the CPU backend
    backend = std::move(other_backend);
  }
  return choice;
}

}  // namespace tclvm::model
