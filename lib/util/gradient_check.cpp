#include "util/gradient_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tclvm {

GradientCheckResult check_gradient(const Objective& f, const Eigen::VectorXd& theta,
                                   const GradientCheckOptions& options) {
  Eigen::VectorXd analytic(theta.size());
  f(theta, &analytic);
  Eigen::VectorXd numeric(theta.size());
  Eigen::VectorXd t = theta;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    const double h = options.step * std::max(1.0, std::abs(theta[i]));
    t[i] = theta[i] + h;
    const double fp = f(t, nullptr);
    t[i] = theta[i] - h;
    const double fm = f(t, nullptr);
    t[i] = theta[i];
    numeric[i] = (fp - fm) / (2 * h);
  }
  // Errors are relative to the entry, floored by the gradient's overall scale so that
  // entries near zero (which finite differences cannot resolve) do not fail spuriously.
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff()) * options.absolute_tolerance /
                       options.relative_tolerance;
  GradientCheckResult result;
  for (Eigen::Index i = 0; i < theta.size(); ++i) {
    GradientCheckEntry e;
    e.index = i;
    e.name = i < static_cast<Eigen::Index>(options.names.size()) ? options.names[i]
                                                                  : "theta[" + std::to_string(i) + "]";
    e.analytic = analytic[i];
    e.numeric = numeric[i];
    e.error = std::abs(analytic[i] - numeric[i]) / std::max(std::abs(numeric[i]), scale);
    if (!std::isfinite(analytic[i]) || !std::isfinite(numeric[i])) e.error = INFINITY;
    result.max_error = std::max(result.max_error, e.error);
    if (!(e.error <= options.relative_tolerance)) {
      result.ok = false;
      result.failures.push_back(e);
    }
    result.entries.push_back(std::move(e));
  }
  return result;
}

std::string GradientCheckResult::report(std::size_t max_lines) const {
  std::vector<GradientCheckEntry> sorted = entries;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.error > b.error; });
  std::string out = ok ? "gradient check passed" : "gradient check FAILED";
  char buf[256];
  std::snprintf(buf, sizeof buf, " (max error %.3g over %zu parameters)\n", max_error, entries.size());
  out += buf;
  std::snprintf(buf, sizeof buf, "%-24s %16s %16s %10s\n", "parameter", "analytic", "numeric", "error");
  out += buf;
  for (std::size_t i = 0; i < sorted.size() && i < max_lines; ++i) {
    const auto& e = sorted[i];
    std::snprintf(buf, sizeof buf, "%-24s %16.9g %16.9g %10.3g\n", e.name.c_str(), e.analytic,
                  e.numeric, e.error);
    out += buf;
  }
  return out;
}

}  // namespace tclvm
