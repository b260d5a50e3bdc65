// tclvm devices: the compute backends of this machine: the CPU reference and every OpenCL
// platform and device, with double-precision support, compute units and memory, and which
// one --device's default (TCLVM_DEVICE, else the faster backend) picks.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "compute/make_backend.h"
#include "model/device_choice.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::cli {

int run_devices(const Args& args) {
  po::options_description opts("tclvm devices: list the CPU backend and the OpenCL platforms and devices");
  bool check = false;
  opts.add_options()("help,h", "this help")
      ("check", po::bool_switch(&check), "also create the default backend (builds the OpenCL kernels) and describe it; for auto, list the choices made so far");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(opts).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw Error(std::string(e.what()) + "; accepted: --help, --check");
  }
  if (vm.count("help")) {
    std::cout << opts << "\nselect one with --device SPEC or TCLVM_DEVICE=SPEC, SPEC: auto | cpu | opencl | opencl:PLATFORM:DEVICE\n";
    return 0;
  }
  std::fputs(compute::device_report().c_str(), stdout);
  if (!check) return 0;
  if (compute::default_backend_choice().spec != "auto") {
    std::printf("default backend: %s\n", compute::make_backend("")->description().c_str());
    return 0;
  }
  // auto is decided per model (model/device_choice.h): show what has been decided so far.
  std::string opencl;
  try {
    opencl = "the OpenCL backend builds as: " + compute::make_backend("opencl")->description();
  } catch (const Error& e) {
    opencl = std::string("no OpenCL backend, so auto is cpu: ") + e.what();
  }
  std::printf("default backend: auto, chosen per model when a command builds it; %s\n", opencl.c_str());
  const std::string path = model::device_cache_path();
  int n = 0;
  for (const auto& c : model::cached_device_choices()) {
    if (n++ == 0) std::printf("choices cached in %s (model shape -> device, timings):\n", path.c_str());
    std::printf("  %s -> %s %s\n", c.model_shape.c_str(), c.spec.c_str(), c.timings.c_str());
  }
  if (n == 0) std::printf("no choice cached yet (%s)\n", path.c_str());
  return 0;
}

}  // namespace tclvm::cli
