#include "common/validation.h"

#include <algorithm>

#include "util/error.h"

namespace tclvm::experiments {

std::vector<data::MissingDataProtocol> validation_tasks(const data::MissingDataProtocol& p, int count) {
  if (count < 1) throw Error("--validation-trials " + std::to_string(count) + ": must be >= 1");
  std::vector<int> held;
  for (int i = static_cast<int>(p.training.trials.size()) - 1; i >= 0 && static_cast<int>(held.size()) < count; --i)
    if (p.training.trials[i].activity == p.test.activity) held.push_back(i);
  if (static_cast<int>(held.size()) < count)
    throw Error("--validation-trials " + std::to_string(count) + ": the training set has only " +
                std::to_string(held.size()) + " trials of the test's activity (" + p.test.activity + ")");
  data::Dataset rest;
  rest.skeleton = p.training.skeleton;
  for (int i = 0; i < static_cast<int>(p.training.trials.size()); ++i)
    if (std::find(held.begin(), held.end(), i) == held.end()) rest.trials.push_back(p.training.trials[i]);
  if (rest.trials.empty()) throw Error("--validation-trials " + std::to_string(count) + ": no training trials would remain");
  std::vector<data::MissingDataProtocol> tasks;
  for (int i : held) {
    const data::Trial& t = p.training.trials[i];
    tasks.push_back(data::make_missing_data(p.source + ", validation on " + t.name, rest, t, t.Y.rows() / 2 + 1));
  }
  return tasks;
}

}  // namespace tclvm::experiments
