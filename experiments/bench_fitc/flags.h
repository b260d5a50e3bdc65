#pragma once
// bench_fitc's flags, read and checked in one place: the lists split and every entry
// checked before anything is timed.
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tclvm::bench_fitc {

struct Flags {
  std::optional<std::string> data;           // --data (none: $TCLVM_DATA, else the generated stand-in)
  std::vector<std::string> devices;          // --device, in the order given ("default" among them)
  std::string train_device;                  // --train-device (empty: the fastest timed)
  std::vector<std::pair<long, long>> sizes;  // --sizes, (N, M) each
  std::vector<std::string> scaling_devices;  // --scaling-device (empty: the fastest timed)
  int reps = 30;
  long iterations = 1000, scaling_iterations = 0;
  bool no_scaling = false;
};

// The exit code when the run ends here (--help: 0, a flag the parser refuses: 2, printed
// with the options), else nullopt. A list entry that is not one (an empty device, a size
// that is not N:M) throws tclvm::Error naming the flag.
std::optional<int> parse_flags(int argc, char** argv, Flags& flags);

}  // namespace tclvm::bench_fitc
