#include "bench_fitc/flags.h"

#include <boost/program_options.hpp>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "compute/make_backend.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::bench_fitc {

namespace {

// A comma-separated list; an empty entry is an error naming the flag.
std::vector<std::string> split(const std::string& list, const char* flag) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) throw Error(std::string(flag) + ": empty entry in '" + list + "'");
    out.push_back(item);
  }
  if (out.empty()) throw Error(std::string(flag) + ": empty list");
  return out;
}

// A device list: each entry a spec make_backend takes, or "default" (a device that is not
// there is timed as unavailable; a misspelt one is refused: it ran as "unavailable", exit 0).
std::vector<std::string> device_specs(const std::string& list, const char* flag) {
  std::vector<std::string> out = split(list, flag);
  for (const std::string& d : out) {
    if (d == "default") continue;
    try {
      compute::parse_device_spec(d);
    } catch (const Error& e) {
      throw Error(std::string(flag) + ": " + e.what() + " (or default: the device a command picks)");
    }
  }
  return out;
}

// --sizes: "N:M,N:M", both positive integers.
std::vector<std::pair<long, long>> parse_sizes(const std::string& list) {
  std::vector<std::pair<long, long>> sizes;
  for (const std::string& nm : split(list, "--sizes")) {
    const auto colon = nm.find(':');
    char* end = nullptr;
    const long N = colon == std::string::npos ? 0 : std::strtol(nm.c_str(), &end, 10);
    const bool n_ok = end == nm.c_str() + colon;
    const long M = n_ok ? std::strtol(nm.c_str() + colon + 1, &end, 10) : 0;
    if (!n_ok || *end || N < 1 || M < 1)
      throw Error("--sizes: '" + nm + "' is not N:M with two positive integers (e.g. 1000000:500)");
    sizes.emplace_back(N, M);
  }
  return sizes;
}

}  // namespace

std::optional<int> parse_flags(int argc, char** argv, Flags& f) {
  po::options_description opts("bench_fitc: FITC objective+gradient timings");
  std::string data, devices = "cpu,opencl", sizes = "10000:100,10000:500,100000:100,100000:500", scaling_devices;
  opts.add_options()("help,h", "this help")
      ("data", po::value(&data), "CMU-35 folder (default $TCLVM_DATA, else a generated stand-in)")
      ("device", po::value(&devices)->default_value(devices),
       "comma-separated device specs to time: cpu | opencl | opencl:PLATFORM:DEVICE | default (the device a "
       "command gets without --device, timed as it comes)")
      ("reps", po::value(&f.reps)->default_value(f.reps), "evaluations per median")
      ("iterations", po::value(&f.iterations)->default_value(f.iterations), "L-BFGS iterations to time (0: skip)")
      ("train-device", po::value(&f.train_device), "device spec for the L-BFGS run (default: the faster of --device)")
      ("no-scaling", po::bool_switch(&f.no_scaling), "skip the scaling runs")
      ("sizes", po::value(&sizes)->default_value(sizes), "scaling runs: comma-separated N:M (e.g. 1000000:500)")
      ("scaling-device", po::value(&scaling_devices), "comma-separated device specs for the scaling runs (default: the fastest timed)")
      ("scaling-iterations", po::value(&f.scaling_iterations)->default_value(f.scaling_iterations),
       "L-BFGS iterations to train in each scaling run after its timing (0: none), so that its peak memory "
       "includes the optimiser's");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "bench_fitc: " << e.what() << "\n" << opts;
    return 2;
  }
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (f.reps < 1) throw Error("--reps " + std::to_string(f.reps) + " must be at least 1 (evaluations per median)");
  if (f.iterations < 0) throw Error("--iterations " + std::to_string(f.iterations) + " must be >= 0 (0: skip)");
  if (f.scaling_iterations < 0)
    throw Error("--scaling-iterations " + std::to_string(f.scaling_iterations) + " must be >= 0 (0: none)");
  if (vm.count("data")) f.data = data;
  f.devices = device_specs(devices, "--device");
  f.sizes = parse_sizes(sizes);
  if (!scaling_devices.empty()) f.scaling_devices = device_specs(scaling_devices, "--scaling-device");
  return std::nullopt;
}

}  // namespace tclvm::bench_fitc
