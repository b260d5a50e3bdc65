#include "common/driver.h"

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "util/error.h"

namespace tclvm::experiments {

int run_driver(const std::string& driver, int (*run)(int, char**), int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << driver << ": error: " << e.what() << "\n";
    return 1;
  }
}

std::vector<int> parse_int_list(const std::string& flag, const std::string& text, int lo, int hi) {
  const auto bad = [&](const std::string& item, const std::string& why) {
    return Error("--" + flag + " " + text + ": expected a comma-separated list of integers or ranges A-B in [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + item + "'" + why);
  };
  const auto number = [&](const std::string& item, const std::string& part) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || v < lo || v > hi) throw bad(item, "");
    return v;
  };
  std::vector<int> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    const std::size_t dash = item.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(number(item, item));
      continue;
    }
    const int a = number(item, item.substr(0, dash)), b = number(item, item.substr(dash + 1));
    if (a > b) throw bad(item, " (a range's first end is the smaller)");
    for (int v = a; v <= b; ++v) out.push_back(v);
  }
  if (out.empty()) throw Error("--" + flag + ": empty list");
  return out;
}

std::optional<std::string> parse_procedure_list(const std::string& text, std::set<infer::Procedure>& procedures) {
  const std::string accepted = infer::accepted_procedures() + ", all";
  std::stringstream list(text);
  for (std::string r; std::getline(list, r, ',');) {
    if (r == "all") {
      for (const infer::Procedure p : infer::all_procedures()) procedures.insert(p);
    } else if (const auto p = infer::find_procedure(r)) {
      procedures.insert(*p);
    } else {
      return "--reconstruction " + text + ": '" + r + "' is not one of " + accepted;
    }
  }
  if (procedures.empty()) return "--reconstruction is empty; accepted: " + accepted;
  return std::nullopt;
}

std::filesystem::path experiments_script(const std::string& name) {
  std::vector<std::filesystem::path> roots;
  if (const char* s = std::getenv("TCLVM_SOURCE_DIR")) roots.emplace_back(s);
  roots.emplace_back(std::filesystem::current_path());
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) roots.push_back(exe.parent_path().parent_path().parent_path());
  for (const auto& r : roots)
    if (std::filesystem::exists(r / "experiments" / name)) return r / "experiments" / name;
  return {};
}

void run_plot_script(const std::string& name, const std::vector<std::string>& args, const std::filesystem::path& png) {
  const std::filesystem::path script = experiments_script(name);
  if (script.empty()) {
    std::cout << "plot: experiments/" << name << " not found (set TCLVM_SOURCE_DIR to the source tree)\n";
    return;
  }
  std::string line = "python3 '" + script.string() + "'";
  for (const auto& a : args) line += " '" + a + "'";
  // The script finds an interpreter with numpy and matplotlib itself (tools/numpy_python.py)
  // and says so when there is none.
  if (std::system(line.c_str()) == 0)
    std::cout << "plot: " << png.string() << "\n";
  else
    std::cout << "plot: not made; once numpy and matplotlib are installed, run: " << line << "\n";
}

std::optional<int> parse_driver_flags(const std::string& driver, int argc, const char* const* argv,
                                      const boost::program_options::options_description& opts,
                                      boost::program_options::variables_map& vm) {
  namespace po = boost::program_options;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).run(), vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << driver << ": " << e.what() << "\n\n" << opts << "\n";
    return 2;
  }
  return std::nullopt;
}

}  // namespace tclvm::experiments
