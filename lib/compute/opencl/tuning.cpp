#include "compute/opencl/tuning.h"

#include <clblast.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "compute/fitc_passes.h"
#include "util/error.h"

namespace tclvm::compute {

const std::vector<TuningRow>& builtin_tuning_table() {
  static const std::vector<TuningRow> table = {
      // PoCL's CPU device ("pthread-<cpu>"), from clblast_tuner_xgemm -precision 64
      // -m 512 -n 512 -k 512 (its fixed set of 578 configurations) on a 2-core Xeon
      // (skylake-avx512): 10.2 ms = 26 GFLOP/s at 512^3.
      {"pthread",
       "Xgemm",
       64,
       {{"GEMMK", 0}, {"KREG", 1}, {"KWG", 32}, {"KWI", 2}, {"MDIMA", 8}, {"MDIMC", 8}, {"MWG", 64},
        {"NDIMB", 8}, {"NDIMC", 8}, {"NWG", 64}, {"SA", 0}, {"SB", 0}, {"STRM", 0}, {"STRN", 0},
        {"VWM", 4}, {"VWN", 4}},
       "built-in PoCL-CPU row"},
      // The same device, clblast_tuner_xgemm_direct (46 configurations): 23.4 ms at 512^3.
      // CLBlast uses the direct kernel for small products (k = q, the cross-block shape).
      {"pthread",
       "XgemmDirect",
       64,
       {{"KWID", 2}, {"MDIMAD", 8}, {"MDIMCD", 8}, {"NDIMBD", 8}, {"NDIMCD", 8}, {"PADA", 1}, {"PADB", 1},
        {"VWMD", 2}, {"VWND", 1}, {"WGD", 32}},
       "built-in PoCL-CPU row"},
      // Default row, last so that device rows win: CLBlast's own parameters.
      {"*", "Xgemm", 64, {}, "built-in default"},
      {"*", "XgemmDirect", 64, {}, "built-in default"},
  };
  return table;
}

std::vector<TuningRow> read_tuning_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("CLBlast tuning file '" + path + "' (from TCLVM_CLBLAST_TUNING) cannot be read");
  std::vector<TuningRow> rows;
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (auto h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream ss(line);
    TuningRow r;
    if (!(ss >> r.device_match)) continue;  // blank or comment
    std::string precision;
    if (!(ss >> r.kernel >> precision))
      throw ParseError(path, number, "expected '<device substring> <kernel> <32|64> NAME=VALUE...', got '" + line + "'");
    if (precision != "32" && precision != "64")
      throw ParseError(path, number, "precision must be 32 or 64, got '" + precision + "'");
    r.precision = std::stoi(precision);
    std::string kv;
    while (ss >> kv) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == kv.size())
        throw ParseError(path, number, "expected NAME=VALUE, got '" + kv + "'");
      const std::string value = kv.substr(eq + 1);
      if (value.find_first_not_of("0123456789") != std::string::npos)
        throw ParseError(path, number, "value of " + kv.substr(0, eq) + " must be a non-negative integer, got '" + value + "'");
      r.parameters[kv.substr(0, eq)] = std::stoul(value);
    }
    r.origin = path + ":" + std::to_string(number);
    rows.push_back(std::move(r));
  }
  return rows;
}

std::string apply_tuning(cl_device_id device, const std::string& device_name) {
  const char* env = std::getenv("TCLVM_CLBLAST_TUNING");
  if (env && std::string(env) == "off") return "CLBlast tuning: off (CLBlast's defaults)";
  std::vector<TuningRow> rows;
  if (env && *env) rows = read_tuning_file(env);
  for (const auto& r : builtin_tuning_table()) rows.push_back(r);
  std::set<std::pair<std::string, int>> done;
  std::string summary = "CLBlast tuning:";
  for (const auto& r : rows) {
    if (r.device_match != "*" && device_name.find(r.device_match) == std::string::npos) continue;
    if (!done.insert({r.kernel, r.precision}).second) continue;  // an earlier row won
    summary += " " + r.kernel + "/" + std::to_string(r.precision) + " from " + r.origin +
               (r.device_match == "*" ? "" : " ('" + r.device_match + "')") + ";";
    if (r.parameters.empty()) continue;
    const auto precision = r.precision == 64 ? clblast::Precision::kDouble : clblast::Precision::kSingle;
    std::unordered_map<std::string, std::size_t> p(r.parameters.begin(), r.parameters.end());
    const auto status = clblast::OverrideParameters(device, r.kernel, precision, p);
    if (status != clblast::StatusCode::kSuccess)
      throw Error("CLBlast rejected the tuning row for " + r.kernel + " from " + r.origin +
                  " (status " + std::to_string(static_cast<int>(status)) +
                  "; every parameter of the kernel must be given)");
  }
  return summary;
}

const std::vector<FitcTuning>& builtin_fitc_tuning() {
  static const std::vector<FitcTuning> table = {
      // PoCL's CPU device: a work-group runs on one thread, so one work-item per group and
      // a few per core (load balance over the row steps); 32 rows per step keep a step's
      // workspace (6 x 32 x M doubles) in L2 for M up to ~500.
      {"pthread", 32, 4, 1, true, "built-in PoCL-CPU row"},
      {"cpu", 32, 4, 1, true, "built-in CPU row"},
      // A GPU needs many more work-items; untuned here (no GPU on this project's machine).
      {"gpu", 32, 64, 32, true, "built-in GPU row (untuned)"},
      {"*", 32, 4, 1, true, "built-in default"},
  };
  return table;
}

FitcTuning fitc_tuning(const std::string& device_name, bool is_gpu) {
  FitcTuning t;
  for (const auto& r : builtin_fitc_tuning()) {
    const bool match = r.device_match == "*" || (r.device_match == "gpu" && is_gpu) ||
                       (r.device_match == "cpu" && !is_gpu) || device_name.find(r.device_match) != std::string::npos;
    if (match) {
      t = r;
      break;
    }
  }
  const FitcTuningWords words = fitc_tuning_words();  // compute/fitc_passes.h: one parser for both backends
  if (!words.any()) return t;
  t.rows = words.rows.value_or(t.rows);
  t.items_per_unit = words.items.value_or(t.items_per_unit);
  t.local = words.local.value_or(t.local);
  t.fused = words.fused.value_or(t.fused);
  t.origin += " + $TCLVM_FITC_TUNING";
  return t;
}

}  // namespace tclvm::compute
