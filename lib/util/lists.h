#pragma once
// Lists in messages: the names a flag accepts or a model knows, joined in one way, and the
// check that two lists meant to go together (items and their labels) have the same length.
#include <cstddef>
#include <string>
#include <vector>

#include "util/error.h"

namespace tclvm {

// "a, b, c" (or with another separator).
inline std::string join(const std::vector<std::string>& items, const std::string& separator = ", ") {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? separator : "") + items[i];
  return s;
}

// tclvm::Error "<where>: N <items> but M <labels>" unless n == m.
inline void require_paired(const std::string& where, std::size_t n, const std::string& items, std::size_t m,
                           const std::string& labels) {
  if (n != m)
    throw Error(where + ": " + std::to_string(n) + " " + items + " but " + std::to_string(m) + " " + labels);
}

}  // namespace tclvm
