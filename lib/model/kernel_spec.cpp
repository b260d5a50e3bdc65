#include "model/kernel_spec.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "covariance/bias.h"
#include "covariance/linear.h"
#include "covariance/rbf.h"
#include "covariance/sum.h"
#include "covariance/white.h"
#include "util/error.h"

namespace tclvm::model {

std::unique_ptr<covariance::Covariance> make_kernel(const std::string& spec, Eigen::Index q) {
  std::string inner = spec;
  const bool is_sum = spec.rfind("sum(", 0) == 0;
  if (is_sum) {
    if (spec.back() != ')') throw Error("kernel '" + spec + "': missing ')'");
    inner = spec.substr(4, spec.size() - 5);
  }
  std::vector<std::unique_ptr<covariance::Covariance>> parts;
  std::stringstream ss(inner);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part == "rbf") parts.push_back(std::make_unique<covariance::Rbf>(q, 1.0, 1.0));
    else if (part == "bias") parts.push_back(std::make_unique<covariance::Bias>(q, 1.0));
    else if (part == "white") parts.push_back(std::make_unique<covariance::White>(q, std::exp(-2.0)));
    else if (part == "linear" || part == "lin") parts.push_back(std::make_unique<covariance::Linear>(q, 1.0));
    else
      throw Error("kernel '" + spec + "': unknown part '" + part +
                  "' (accepted: rbf, bias, white, linear, or sum(...) of them)");
  }
  if (parts.empty()) throw Error("kernel '" + spec + "': no parts");
  if (!is_sum && parts.size() == 1) return std::move(parts[0]);
  return std::make_unique<covariance::Sum>(std::move(parts));
}

}  // namespace tclvm::model
