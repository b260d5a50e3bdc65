#include "data/dataset.h"

#include <algorithm>

#include "util/error.h"

namespace tclvm::data {

int Sequences::sequence_of(long row) const {
  if (row < 0 || starts.empty() || row >= starts.back())
    throw Error("Sequences::sequence_of: row " + std::to_string(row) + " outside 0.." +
                std::to_string(starts.empty() ? -1 : starts.back() - 1));
  const auto it = std::upper_bound(starts.begin(), starts.end(), row);
  return static_cast<int>(it - starts.begin()) - 1;
}

int Dataset::dim() const {
  if (trials.empty()) return 0;
  const auto d = trials.front().Y.cols();
  for (const auto& t : trials)
    if (t.Y.cols() != d)
      throw Error("Dataset: trial " + t.name + " has " + std::to_string(t.Y.cols()) + " columns but " + trials.front().name +
                  " has " + std::to_string(d));
  return static_cast<int>(d);
}

long Dataset::frame_count() const {
  long n = 0;
  for (const auto& t : trials) n += t.Y.rows();
  return n;
}

const Trial& Dataset::find(const std::string& name) const {
  for (const auto& t : trials)
    if (t.name == name) return t;
  std::string names;
  for (const auto& t : trials) names += (names.empty() ? "" : ", ") + t.name;
  throw Error("no trial named '" + name + "' in the data set (it has: " + names + ")");
}

Sequences Dataset::concatenate() const {
  Sequences s;
  const int D = dim();
  s.Y.resize(frame_count(), D);
  s.starts.push_back(0);
  for (const auto& t : trials) {
    s.Y.middleRows(s.starts.back(), t.Y.rows()) = t.Y;
    s.starts.push_back(s.starts.back() + t.Y.rows());
    s.names.push_back(t.name);
    s.activities.push_back(t.activity);
  }
  return s;
}

}  // namespace tclvm::data
