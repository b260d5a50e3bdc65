#pragma once
// Range checks of numeric options, each message naming the flag as the command line spells
// it ("--seed -1: must be in [0, 4294967295]"): the CLI, the experiment drivers and the
// training config (whose messages name flags, Python's keywords being the same names) share
// them, so that one flag reads the same everywhere.
#include <string>

namespace tclvm {

// tclvm::Error "--FLAG VALUE: must be in [lo, hi]" (plus " (why)" when given) unless
// lo <= value <= hi.
void check_flag_range(const std::string& flag, long long value, long long lo, long long hi,
                      const std::string& why = "");

// A seed read into a wider integer (so that -1 is refused rather than wrapped), as the
// unsigned seed the random generators take; tclvm::Error naming --FLAG outside [0, 2^32 - 1].
unsigned seed_from_flag(long long value, const std::string& flag = "seed");

}  // namespace tclvm
