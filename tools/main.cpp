// tclvm: the command-line entry point. Dispatches to one subcommand per tools/cmd_*.cpp.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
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
  std::fprintf(out, "usage: tclvm COMMAND [options]   (tclvm COMMAND --help for its options)\n"
                    "       tclvm --version\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
}

// Edit distance (insertions, deletions, substitutions, adjacent swaps), for "did you mean".
static std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The command a mistyped name most likely meant: a unique prefix, else the nearest within
// a third of its length; nullptr when nothing is close.
static const Command* nearest(const std::string& name) {
  const Command* best = nullptr;
  int prefixes = 0;
  for (const auto& c : kCommands)
    if (!name.empty() && std::string(c.name).rfind(name, 0) == 0) best = &c, ++prefixes;
  if (prefixes == 1) return best;
  best = nullptr;
  std::size_t best_d = std::max<std::size_t>(1, name.size() / 3) + 1;
  for (const auto& c : kCommands)
    if (const std::size_t d = distance(name, c.name); d < best_d) best = &c, best_d = d;
  return best;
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
  if (name == "--version" || name == "-V" || name == "version") {
    std::printf("tclvm %s (%s)\n", TCLVM_VERSION, TCLVM_BUILD_KIND);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (name == c.name) {
      try {
        return c.run(Args(argv + 2, argv + argc));
      } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "tclvm %s: error: out of memory: a size given in a file or a flag is too large "
                     "for this machine\n", c.name);
        return 1;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "tclvm %s: error: %s\n", c.name, e.what());
        return 1;
      }
    }
  }
  if (const Command* c = nearest(name))
    std::fprintf(stderr, "tclvm: unknown command '%s'; did you mean '%s'?\n\n", name.c_str(), c->name);
  else
    std::fprintf(stderr, "tclvm: unknown command '%s'\n\n", name.c_str());
  usage(stderr);
  return 2;
}
