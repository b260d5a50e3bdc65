#pragma once
// What Sum and Product share: a list of child covariances on the same inputs, whose
// parameter vectors are concatenated in order, and the walk over the parts' blocks and
// gradients (each part's do_*: the composite's public call has checked the inputs once).
// A subclass says how two blocks combine and how a part's share of G is formed.
#include <functional>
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

  // A part's block into its argument; a part's contraction with its share Gi of G into
  // its own segment of dparams.
  using PartBlock = std::function<void(const Covariance& part, DeviceMatrix& K)>;
  using PartGradient =
      std::function<void(const Covariance& part, const DeviceMatrix& Gi, Eigen::Ref<Eigen::VectorXd> dparams)>;
  // K op= T: the sum adds, the product multiplies element-wise.
  virtual void combine(Backend& b, const DeviceMatrix& T, DeviceMatrix& K) const = 0;
  // Calls gradient(part i, Gi, dparams.segment(offset(i), ...)) for every part, with Gi
  // its share of G (the sum passes G itself; the product weights it by the other parts'
  // blocks, which it computes through `block`).
  virtual void contract(Backend& b, const DeviceMatrix& G, const PartBlock& block, const PartGradient& gradient,
                        Eigen::Ref<Eigen::VectorXd> dparams) const = 0;
  Eigen::Ref<Eigen::VectorXd> part_params(Eigen::Ref<Eigen::VectorXd> dparams, std::size_t i) const {
    return dparams.segment(offset(i), parts_[i]->num_params());
  }

  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const final;
  void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const final;
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const final;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const final;
  void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const final;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const final;

  std::string kind_;
  Index dim_ = 0;
  std::vector<std::unique_ptr<Covariance>> parts_;
};

}  // namespace tclvm::covariance
