// tclvm: the command-line entry point. Dispatches to one subcommand per tools/cmd_*.cpp.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.h"

namespace tclvm::cli {
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Args&);
};

// The subcommands, in the order `tclvm --help` lists them.
static const std::vector<Command> kCommands = {
    {"devices", "list the compute backends: CPU, OpenCL platforms and devices (fp64, units, memory)", &run_devices},
    {"info", "summary of an ASF, AMC or BVH file (bones, DOFs, channels, frames)", &run_info},
    {"export", "write an ASF/AMC motion as BVH (Blender and other tools)", &run_export},
    {"generate", "write the generated gait (walks, runs) as ASF/AMC files with ground truth", &run_generate},
    {"resample", "keep every Nth frame of an AMC file, renumbered from 1", &run_resample},
    {"train", "fit a GP-LVM (FITC or exact) with L-BFGS and write a model file", &run_train},
    {"simulate", "motion (BVH) from a model's mixture of activity dynamics, e.g. a run turning into a walk", &run_simulate},
    {"explore", "a browser page (one HTML file) to move through a model's latent space and watch the pose", &run_explore},
    {"view", "a browser page playing one or two BVH/AMC motions as skeletons side by side", &run_view},
    {"reconstruct", "fill in removed joints of an ASF/AMC trial with a trained model (the authors' procedure)", &run_reconstruct},
};

static void usage(std::FILE* out) {
  std::fprintf(out, "usage: tclvm COMMAND [options]   (tclvm COMMAND --help for its options)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}
}  // namespace tclvm::cli

int main(int argc, char** argv) {
  using namespace tclvm::cli;
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(stdout);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (name == c.name) {
      try {
        return c.run(Args(argv + 2, argv + argc));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "tclvm %s: error: %s\n", c.name, e.what());
        return 1;
      }
    }
  }
  std::fprintf(stderr, "tclvm: unknown command '%s'\n", name.c_str());
  usage(stderr);
  return 2;
}
