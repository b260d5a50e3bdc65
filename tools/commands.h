#pragma once
// The subcommands of `tclvm`: each takes the arguments after its name and returns the
// process exit code. Each lives in its own tools/cmd_<name>.cpp.
#include <string>
#include <vector>

namespace tclvm::cli {
using Args = std::vector<std::string>;
int run_devices(const Args& args);  // cmd_devices.cpp
int run_train(const Args& args);  // cmd_train.cpp
int run_info(const Args& args);      // cmd_info.cpp
int run_export(const Args& args);    // cmd_export.cpp
int run_generate(const Args& args);  // cmd_generate.cpp
int run_resample(const Args& args);  // cmd_resample.cpp
int run_simulate(const Args& args);  // cmd_simulate.cpp
int run_explore(const Args& args);   // cmd_explore.cpp
int run_view(const Args& args);      // cmd_view.cpp
int run_reconstruct(const Args& args);  // cmd_reconstruct.cpp
}  // namespace tclvm::cli
