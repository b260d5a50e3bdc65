#pragma once
// Activity labels by trial number, as the command line gives them:
//   "walk:01-16,28,30-34 run:17-26"
// Each trial named "<subject>_NN" or "gen_NN" is matched by its number NN.
#include <map>
#include <string>

#include "data/dataset.h"

namespace tclvm::data {

// trial number -> activity. Throws naming the token on bad syntax, a reversed range or a
// trial given two activities.
std::map<int, std::string> parse_activity_map(const std::string& spec);

// Relabels the trials the map names; throws listing the data's trials when the map names
// a trial that is not in the data set. Trials it does not name keep their labels.
void apply_activity_map(Dataset& dataset, const std::map<int, std::string>& map);

}  // namespace tclvm::data
