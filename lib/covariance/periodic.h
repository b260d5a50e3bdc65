#pragma once
// The periodic covariance of the paper's section 6.1 on the phase phi (input dimension 1):
// an RBF on the point (cos phi, sin phi) of the unit circle,
//   Circle:  k = variance * exp(-0.5 inverse_width |u(phi) - u(phi')|^2),  u = (cos, sin)
// or, as in the paper's per-dimension back-constraints g^cos and g^sin, an RBF on one
// coordinate alone (Cos: cos phi; Sin: sin phi).
// Parameters: [log inverse_width, log variance].
#include "covariance/rbf.h"

namespace tclvm::covariance {

class Periodic final : public Covariance {
 public:
  enum class Embedding { Circle, Cos, Sin };
  explicit Periodic(Embedding embedding = Embedding::Circle, double inverse_width = 1,
                    double variance = 1);
  std::unique_ptr<Covariance> clone() const override { return std::make_unique<Periodic>(*this); }
  std::string name() const override;
  Index input_dim() const override { return 1; }
  Index num_params() const override { return 2; }
  Eigen::VectorXd params() const override { return rbf_.params(); }
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override;
  // kind "periodic" and the embedding (0 circle, 1 cos, 2 sin), as format 1 wrote it.
  void save(RecordWriter& w, const std::string& prefix) const override;

  Embedding embedding() const { return embedding_; }

  // u(phi): n x 2 (Circle) or n x 1.
  DeviceMatrix embed(Backend& b, const DeviceMatrix& phi) const;

 protected:
  // The rbf's do_* on the embedded points. The square block is the cross block (the
  // default); its gradient sums dL/du once before chaining through u(phi).
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;

 private:
  // dphi += du/dphi . dU
  void embed_gradient(Backend& b, const DeviceMatrix& phi, const DeviceMatrix& dU,
                      DeviceMatrix& dphi) const;
  Embedding embedding_;
  Rbf rbf_;
};

}  // namespace tclvm::covariance
