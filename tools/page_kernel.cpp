#include "page_kernel.h"

#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "covariance/composite.h"
#include "json_text.h"
#include "util/error.h"

namespace tclvm::cli {

namespace {
// The kernels tools/web/gp.js evaluates (tests/explorer/test_page_kernels.cpp runs every
// registry kernel through both, so a kernel added to one list only fails there).
const std::set<std::string>& page_kernels() {
  static const std::set<std::string> kinds{"rbf",    "rbfard",   "matern32",     "matern52",    "ratquad", "bias",
                                           "white",  "linear",   "periodic",     "periodic_cos", "periodic_sin"};
  return kinds;
}
}  // namespace

std::string kernel_json(const covariance::Covariance& k) {
  if (const auto* c = dynamic_cast<const covariance::Composite*>(&k)) {
    std::string parts = "[";
    for (std::size_t i = 0; i < c->size(); ++i) parts += (i ? "," : "") + kernel_json(c->part(i));
    const bool sum = c->combination() == covariance::Composite::Combination::Sum;
    return JsonObject().add("kind", json_string(sum ? "sum" : "product")).add("parts", parts + "]").str();
  }
  const std::string kind = k.name();
  if (!page_kernels().count(kind))
    throw Error("kernel part '" + kind + "': the explorer page evaluates sums and products of " + [] {
      std::string s;
      for (const auto& n : page_kernels()) s += (s.empty() ? "" : ", ") + n;
      return s;
    }());
  // "name.param" -> param, "name.param[d]" -> element d of the array param, in order.
  const auto names = k.param_names();
  const Eigen::VectorXd logs = k.params();
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> values;
  std::set<std::string> arrays;
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string key = names[i].substr(names[i].find('.') + 1);
    if (const auto bracket = key.find('['); bracket != std::string::npos) {
      key.erase(bracket);
      arrays.insert(key);
    }
    if (!values.count(key)) order.push_back(key);
    values[key].push_back(std::exp(logs[static_cast<Eigen::Index>(i)]));
  }
  JsonObject params;
  for (const auto& key : order) {
    const Eigen::Map<const Eigen::VectorXd> v(values[key].data(), static_cast<Eigen::Index>(values[key].size()));
    const std::string what = "kernel parameter " + kind + "." + key;
    params.add(key, arrays.count(key) ? json_vector(v, what) : json_number(v[0], what));
  }
  return JsonObject().add("kind", json_string(kind)).add("params", params.str()).str();
}

}  // namespace tclvm::cli
