#pragma once
// An enum's names in one table, so that printing, parsing and the list of accepted values
// agree: the one parser behind model/options.h, the reconstruction procedure and the
// back-constraint kind. A table is constexpr Names<E, N>{{{E::A, "a"}, {E::B, "b"}}}.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "util/error.h"

namespace tclvm {

template <class E, std::size_t N>
using Names = std::array<std::pair<E, std::string_view>, N>;

template <class E, std::size_t N>
std::string name_of(const Names<E, N>& names, E value) {
  for (const auto& [e, name] : names)
    if (e == value) return std::string(name);
  throw Error("unnamed enum value " + std::to_string(static_cast<int>(value)));  // a table missing a row
}

// "a, b, c"
template <class E, std::size_t N>
std::string accepted_names(const Names<E, N>& names) {
  std::string accepted;
  for (const auto& [e, name] : names) accepted += (accepted.empty() ? "" : ", ") + std::string(name);
  return accepted;
}

template <class E, std::size_t N>
std::optional<E> find_name(const Names<E, N>& names, std::string_view text) {
  for (const auto& [e, name] : names)
    if (text == name) return e;
  return std::nullopt;
}

// tclvm::Error "<where> '<text>': accepted a, b, ..." for text that names no value.
template <class E, std::size_t N>
E parse_name(const Names<E, N>& names, const std::string& text, const std::string& where) {
  if (const auto e = find_name(names, text)) return *e;
  throw Error(where + " '" + text + "': accepted " + accepted_names(names));
}

}  // namespace tclvm
