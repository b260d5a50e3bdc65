#pragma once
// Activity labels by trial number, as the command line gives them:
//   "walk:01-16,28,30-34 run:17-26"
// Each trial named "<subject>_NN" or "gen_NN" is matched by its number NN.
#include <map>
#include <string>
#include <vector>

#include "data/dataset.h"

namespace tclvm::data {

// trial number -> activity. Throws naming the token on bad syntax, a reversed range or a
// trial given two activities.
std::map<int, std::string> parse_activity_map(const std::string& spec);

// Relabels the trials the map names; trials it does not name keep their labels. A map
// may label more trials than the data holds (all of a subject's trials, say) and returns
// the numbers it named that are absent; it throws, listing the data's trials, when it
// names none of them (a typo, not a superset).
std::vector<int> apply_activity_map(Dataset& dataset, const std::map<int, std::string>& map);

}  // namespace tclvm::data
