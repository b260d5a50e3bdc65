#pragma once
// Central finite-difference check of an analytic gradient. It lives in the library
// (not only in tests) so that `tclvm train --check-gradients` can run it on a real model.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace tclvm {

// f(theta, grad): returns the value; when grad is non-null fills it with df/dtheta.
using Objective = std::function<double(const Eigen::VectorXd& theta, Eigen::VectorXd* grad)>;

struct GradientCheckOptions {
  double step = 1e-6;            // relative step: h_i = step * max(1, |theta_i|)
  double relative_tolerance = 1e-5;
  double absolute_tolerance = 1e-7;  // relative to max(1, max |numeric|)
  std::vector<std::string> names;    // optional parameter names for the report
};

struct GradientCheckEntry {
  long index;
  std::string name;
  double analytic;
  double numeric;
  double error;  // |a - n| / max(|n|, scale)
};

struct GradientCheckResult {
  bool ok = true;
  double max_error = 0;
  std::vector<GradientCheckEntry> entries;  // every parameter
  std::vector<GradientCheckEntry> failures;  // entries over tolerance
  // "param  analytic  numeric  error" lines for the worst entries.
  std::string report(std::size_t max_lines = 20) const;
};

GradientCheckResult check_gradient(const Objective& f, const Eigen::VectorXd& theta,
                                   const GradientCheckOptions& options = {});

}  // namespace tclvm
