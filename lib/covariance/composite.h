#pragma once
// Sum and product of covariances: k = k_1 + k_2 + ... or k = k_1 * k_2 * ... (element-wise)
// on the same inputs, whose parameter vectors are concatenated in order. The walk over the
// parts' blocks and gradients is one (each part's do_*: the composite's public call has
// checked the inputs once); the two combinations differ only in how two blocks combine and
// in a part's share of G (composite.cpp).
#include <initializer_list>
#include <vector>

#include "covariance/covariance.h"

namespace tclvm::covariance {

class Composite final : public Covariance {
 public:
  enum class Combination { Sum, Product };
  Composite(Combination combination, std::vector<std::unique_ptr<Covariance>> parts);
  Composite(const Composite& other);
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Composite>(*this); }
  Index input_dim() const override { return dim_; }
  Index num_params() const override;
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  std::string name() const override;
  // kind "sum" or "product", "parts", then each part under prefix + "part<i>.".
  void save(RecordWriter& w, const std::string& prefix) const override;

  Combination combination() const { return combination_; }
  std::size_t size() const { return parts_.size(); }
  const Covariance& part(std::size_t i) const { return *parts_.at(i); }
  Covariance& part(std::size_t i) { return *parts_.at(i); }
  // Where part i's parameters start in params().
  Index offset(std::size_t i) const;
  // A sum's: its parts' together; a product's: none (its parts take their own shares).
  Reductions square_gradient_reductions() const override;

 protected:
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const override;
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;

 private:
  enum class Block { Cross, Square, Diag };
  // Part p's block of the given kind into K (Z: the cross block's second argument).
  void part_block(Block which, const Covariance& p, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                  DeviceMatrix& K) const;
  // The composite's block: part 0's, then K op= each other part's (the sum adds, the
  // product multiplies element-wise).
  void block(Block which, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const;
  // Every part's contraction of its share Gi of c.G (the sum's is G itself; the product
  // weights G by the other parts' blocks) into c's outputs and its own segment of c.dparams.
  void gradient(Block which, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const;

  Combination combination_;
  std::string kind_;  // "sum" or "product": its registry name
  Index dim_ = 0;
  std::vector<std::unique_ptr<Covariance>> parts_;
};

// A Sum or Product of the given covariances (cloned).
std::unique_ptr<Covariance> make_sum(std::initializer_list<const Covariance*> parts);
std::unique_ptr<Covariance> make_product(std::initializer_list<const Covariance*> parts);

}  // namespace tclvm::covariance
