#include "model/fixed_parameters.h"

#include <algorithm>

#include "util/error.h"

namespace tclvm::model {

bool name_matches(const std::string& pattern, const std::string& name) {
  // Iterative glob match with one backtrack point (the last '*'): linear in practice.
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

namespace {
// "dynamics.walk.log rbf.inverse_width" -> "dynamics.walk.rbf.inverse_width": a parameter
// answers to its name with or without the transform the optimiser sees it through.
std::string without_transform(std::string n) {
  for (std::size_t at; (at = n.find("log ")) != std::string::npos;) n.erase(at, 4);
  return n;
}

// The names for an error message; the latent coordinates X[i,d] folded into one line.
std::string listing(const std::vector<std::string>& names) {
  std::string s;
  std::size_t latent = 0;
  for (const auto& n : names) {
    if (n.rfind("X[", 0) == 0) {
      ++latent;
      continue;
    }
    s += "\n  " + n;
  }
  if (latent) s = "\n  X[i,d] (" + std::to_string(latent) + " latent coordinates)" + s;
  return s;
}
}  // namespace

void FixedParameters::fix(const std::string& pattern, const std::vector<std::string>& names) {
  if (pattern.empty()) throw Error("fix: an empty parameter name");
  std::size_t matched = 0;
  for (const auto& n : names)
    if (name_matches(pattern, n) || name_matches(pattern, without_transform(n))) {
      ++matched;
      if (fixed_set_.insert(n).second) fixed_.push_back(n);
    }
  if (!matched)
    throw Error("fix: no parameter is named '" + pattern + "' (a name or a glob with * and ?); the model's parameters:" +
                listing(names));
  index(names);
}

void FixedParameters::index(const std::vector<std::string>& names) {
  free_.clear();
  std::size_t found = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (fixed_set_.count(names[i])) ++found;
    else free_.push_back(static_cast<Eigen::Index>(i));
  }
  if (found != fixed_set_.size())
    for (const auto& f : fixed_)
      if (std::find(names.begin(), names.end(), f) == names.end())
        throw Error("fixed parameter '" + f + "' is not a parameter of the model (any more); its parameters:" +
                    listing(names));
}

std::vector<std::string> FixedParameters::free_names(const std::vector<std::string>& names) const {
  std::vector<std::string> free;
  for (const Eigen::Index i : free_) free.push_back(names[static_cast<std::size_t>(i)]);
  return free;
}

Eigen::VectorXd FixedParameters::gather(const Eigen::VectorXd& full) const {
  Eigen::VectorXd v(num_free());
  for (Eigen::Index k = 0; k < v.size(); ++k) v[k] = full[free_[static_cast<std::size_t>(k)]];
  return v;
}

void FixedParameters::scatter(const Eigen::VectorXd& free, Eigen::VectorXd& full) const {
  if (free.size() != num_free())
    throw Error("model: parameter vector has " + std::to_string(free.size()) + " entries, expected " +
                std::to_string(num_free()) + " (the free parameters)");
  for (Eigen::Index k = 0; k < free.size(); ++k) full[free_[static_cast<std::size_t>(k)]] = free[k];
}

}  // namespace tclvm::model
