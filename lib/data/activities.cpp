#include "data/activities.h"

#include <cstdlib>
#include <set>
#include <sstream>

#include "util/error.h"

namespace tclvm::data {

namespace {
int parse_number(const std::string& text, const std::string& token) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < 0 || v > 9999)
    throw Error("--activities: '" + token + "': '" + text + "' is not a trial number");
  return static_cast<int>(v);
}

// The number after the last '_' of a trial name ("35_07" -> 7), or -1.
int trial_number(const std::string& name) {
  const auto u = name.rfind('_');
  if (u == std::string::npos || u + 1 >= name.size()) return -1;
  char* end = nullptr;
  const long v = std::strtol(name.c_str() + u + 1, &end, 10);
  return *end == '\0' ? static_cast<int>(v) : -1;
}
}  // namespace

std::map<int, std::string> parse_activity_map(const std::string& spec) {
  std::map<int, std::string> map;
  std::istringstream words(spec);
  std::string token;
  while (words >> token) {
    const auto colon = token.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == token.size())
      throw Error("--activities: '" + token + "' is not ACTIVITY:TRIALS (e.g. walk:01-16,28 run:17-26)");
    const std::string activity = token.substr(0, colon);
    std::istringstream items(token.substr(colon + 1));
    std::string item;
    while (std::getline(items, item, ',')) {
      const auto dash = item.find('-');
      const int lo = parse_number(item.substr(0, dash), token);
      const int hi = dash == std::string::npos ? lo : parse_number(item.substr(dash + 1), token);
      if (hi < lo) throw Error("--activities: '" + token + "': range " + item + " runs backwards");
      for (int n = lo; n <= hi; ++n) {
        const auto [it, fresh] = map.emplace(n, activity);
        if (!fresh && it->second != activity)
          throw Error("--activities: trial " + std::to_string(n) + " is both " + it->second + " and " + activity);
      }
    }
  }
  if (map.empty()) throw Error("--activities: no ACTIVITY:TRIALS given");
  return map;
}

std::vector<int> apply_activity_map(Dataset& dataset, const std::map<int, std::string>& map) {
  std::set<int> present;
  int relabelled = 0;
  for (auto& t : dataset.trials) {
    const int n = trial_number(t.name);
    present.insert(n);
    if (auto it = map.find(n); it != map.end()) {
      t.activity = it->second;
      ++relabelled;
    }
  }
  if (relabelled == 0) {
    std::string names;
    for (const auto& t : dataset.trials) names += (names.empty() ? "" : " ") + t.name;
    throw Error("--activities names none of the data's trials (trials: " + names + ")");
  }
  std::vector<int> absent;
  for (const auto& [n, activity] : map)
    if (!present.count(n)) absent.push_back(n);
  return absent;
}

}  // namespace tclvm::data
