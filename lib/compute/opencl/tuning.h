#pragma once
// CLBlast kernel parameters for the devices tclvm runs on. CLBlast ships tuned values for
// many GPUs but only generic ones for an unknown device such as PoCL's CPU device; its
// tuners (clblast_tuner_xgemm ..., Debian's clblast-utils) find better ones, which are kept
// here as a table: a default row (CLBlast's own built-in values) and per-device rows.
//
// A user file overrides the table: $TCLVM_CLBLAST_TUNING=<file>, one row per line:
//     # comment
//     <device-name substring>  <CLBlast kernel>  <precision 32|64>  NAME=VALUE ...
// e.g. "pthread  Xgemm  64  GEMMK=0 KREG=1 KWG=32 ...". Rows of the file come before the
// built-in rows; the first row whose substring occurs in the device name wins, per kernel.
// $TCLVM_CLBLAST_TUNING=off applies nothing (CLBlast's defaults; for before/after timings).
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include <map>
#include <string>
#include <vector>

namespace tclvm::compute {

struct TuningRow {
  std::string device_match;  // substring of CL_DEVICE_NAME; "*" matches every device
  std::string kernel;        // CLBlast kernel family: "Xgemm", "XgemmDirect", "Xgemv", ...
  int precision = 64;
  std::map<std::string, std::size_t> parameters;  // empty: CLBlast's built-in values
  std::string origin;  // "built-in" or "file:line"
};

// The rows compiled into tclvm.
const std::vector<TuningRow>& builtin_tuning_table();

// Parses a user file (format above); throws tclvm::ParseError naming file and line.
std::vector<TuningRow> read_tuning_file(const std::string& path);

// Applies the first matching row per kernel to the device with clblast::OverrideParameters.
// Returns a one-line summary ("Xgemm: built-in pthread row; XgemmDirect: CLBlast default").
std::string apply_tuning(cl_device_id device, const std::string& device_name);

// Launch geometry and knobs of the fused FITC passes (kernels/fitc_*.cl), per device class.
struct FitcTuning {
  std::string device_match;  // substring of CL_DEVICE_NAME, or "gpu" / "cpu" (the device type), or "*"
  int rows = 32;             // TCLVM_FITC_ROWS: rows per step of a work-item (a multiple of 8)
  int items_per_unit = 4;    // work-items, each with its own partial sums, per compute unit
  int local = 1;             // work-group size
  bool fused = true;         // false: the likelihood's unfused stages (before/after timings)
  std::string origin;        // "built-in ..." or "$TCLVM_FITC_TUNING"
};
const std::vector<FitcTuning>& builtin_fitc_tuning();
// The first built-in row for the device, with $TCLVM_FITC_TUNING applied over it: words
// "rows=R items=I local=L fused=0|1" (throws tclvm::Error naming a bad word).
FitcTuning fitc_tuning(const std::string& device_name, bool is_gpu);

}  // namespace tclvm::compute
