#pragma once
// What Sum and Product share: a list of child covariances on the same inputs, whose
// parameter vectors are concatenated in order.
#include <vector>

#include "covariance/covariance.h"

namespace tclvm::covariance {

class Composite : public Covariance {
 public:
  Index input_dim() const override { return dim_; }
  Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  std::string name() const override;
  // kind "sum" or "product", "parts", then each part under prefix + "part<i>.".
  void save(RecordWriter& w, const std::string& prefix) const override;

  std::size_t size() const { return parts_.size(); }
  const Covariance& part(std::size_t i) const { return *parts_.at(i); }
  Covariance& part(std::size_t i) { return *parts_.at(i); }
  // Where part i's parameters start in params().
  Index offset(std::size_t i) const;

 protected:
  Composite(const char* kind, std::vector<std::unique_ptr<Covariance>> parts);
  Composite(const Composite& other);
  std::string kind_;
  Index dim_ = 0;
  std::vector<std::unique_ptr<Covariance>> parts_;
};

}  // namespace tclvm::covariance
