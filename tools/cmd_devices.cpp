// tclvm devices: the compute backends of this machine: the CPU reference and every OpenCL
// platform and device, with double-precision support, compute units and memory, and which
// one --device's default (TCLVM_DEVICE, else the faster backend) picks.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "compute/make_backend.h"
#include "util/error.h"

namespace po = boost::program_options;

namespace tclvm::cli {

int run_devices(const Args& args) {
  po::options_description opts("tclvm devices: list the CPU backend and the OpenCL platforms and devices");
  bool check = false;
  opts.add_options()("help,h", "this help")
      ("check", po::bool_switch(&check), "also create the default backend (builds the OpenCL kernels) and describe it");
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
  if (check) std::printf("default backend: %s\n", compute::make_backend("")->description().c_str());
  return 0;
}

}  // namespace tclvm::cli
