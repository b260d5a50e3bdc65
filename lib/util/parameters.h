#pragma once
// What the components with a parameter vector share (covariances, objective terms,
// back-constraints): set_params' size check, and the vector of a list of parts as their
// vectors one after another (a sum of kernels, a set of back-constraints), so that each
// composite walks its parts in one place.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "util/error.h"

namespace tclvm {

// tclvm::Error "<who>.set_params: got N parameters, expected n" unless p has n entries.
inline void check_param_count(const std::string& who, const Eigen::VectorXd& p, Eigen::Index n) {
  if (p.size() != n)
    throw Error(who + ".set_params: got " + std::to_string(p.size()) + " parameters, expected " +
                std::to_string(n));
}

// Appends "<name>[i,j]" for every entry of a rows x cols matrix, in column-major order (the
// order of its values in a parameter vector), or "<name>[i]" for every entry of a vector.
inline void append_entry_names(std::vector<std::string>& names, const std::string& name, Eigen::Index rows,
                               Eigen::Index cols) {
  for (Eigen::Index j = 0; j < cols; ++j)
    for (Eigen::Index i = 0; i < rows; ++i)
      names.push_back(name + "[" + std::to_string(i) + "," + std::to_string(j) + "]");
}
inline void append_entry_names(std::vector<std::string>& names, const std::string& name, Eigen::Index size) {
  for (Eigen::Index i = 0; i < size; ++i) names.push_back(name + "[" + std::to_string(i) + "]");
}

// parts: a range of (smart) pointers to components with num_params(), params() and
// param_names().
template <class Parts>
Eigen::Index total_params(const Parts& parts) {
  Eigen::Index n = 0;
  for (const auto& p : parts) n += p->num_params();
  return n;
}

template <class Parts>
Eigen::VectorXd concatenated_params(const Parts& parts) {
  Eigen::VectorXd v(total_params(parts));
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    v.segment(at, p->num_params()) = p->params();
    at += p->num_params();
  }
  return v;
}

template <class Parts>
std::vector<std::string> concatenated_names(const Parts& parts) {
  std::vector<std::string> names;
  for (const auto& p : parts)
    for (auto& n : p->param_names()) names.push_back(std::move(n));
  return names;
}

}  // namespace tclvm
