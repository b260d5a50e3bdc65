#pragma once
// The paper's transition similarity (eq. 6) on the frame index t:
//   k(t_i, t_j) = variance * sum_s Phi_s(t_i) Phi_s(t_j),  Phi_s(t) = sum_{m in s} RBF(t, t^_m)
// with RBF(t, t^) = exp(-0.5 inverse_width (t - t^)^2) and s over the transition sets (e.g.
// left-foot and right-foot contact frames). It is a linear kernel on the per-set RBF
// features Phi, so every block is a sqexp_cross of t against the transition frames t^,
// a gemm with the set-membership matrix, and a gemm/syrk; the gradients reverse that chain.
// Input dimension 1. Parameters: [log inverse_width, log variance] (the paper fixes them
// inside back-constraints; they are optimisable anyway).
#include "covariance/covariance.h"

namespace tclvm::covariance {

class TransitionSimilarity final : public Covariance {
 public:
  // sets[s] = frame indices where transitions of kind s are possible; at least one set,
  // none empty.
  TransitionSimilarity(std::vector<std::vector<double>> sets, double inverse_width = 1,
                       double variance = 1);
  std::unique_ptr<Covariance> clone() const override {
    return std::make_unique<TransitionSimilarity>(*this);
  }
  std::string name() const override { return "transition"; }
  Index input_dim() const override { return 1; }
  Index num_params() const override { return 2; }
  Eigen::VectorXd params() const override;
  void set_params(const Eigen::VectorXd& params) override;
  std::vector<std::string> param_names() const override {
    return {"transition.inverse_width", "transition.variance"};
  }
  // Adds "sets" and each set's frames as "set<s>".
  void save(RecordWriter& w, const std::string& prefix) const override;

  // The transition sets as given (frame indices per set), e.g. to save them.
  std::vector<std::vector<double>> sets() const {
    std::vector<std::vector<double>> s(membership_.cols());
    for (Index m = 0; m < centres_.rows(); ++m)
      for (Index j = 0; j < membership_.cols(); ++j)
        if (membership_(m, j) != 0) s[j].push_back(centres_(m, 0));
    return s;
  }

  // g(t) = prod_m (1 - RBF(t, t^_m)) over every transition frame (n values, on the host):
  // exactly 0 at a transition frame, near 1 a few widths from all of them. The weight with
  // which another similarity counts where transitions replace it
  // (constraints::KernelBackConstraint::Combination::TransitionsReplace).
  Eigen::VectorXd gate(const Eigen::MatrixXd& t) const;

  // Phi(t) (n x sets), the features the kernel is linear in.
  DeviceMatrix features(Backend& b, const DeviceMatrix& t) const;

 protected:
  // Square block and gradient: syrk and one feature chain rather than the cross defaults.
  void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const override;
  void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const override;
  void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const override;
  void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const override;
  void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;
  void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const override;

 private:
  // dL/dPhi (n x sets) -> dt (n x 1) += ..., and dparams[0] += d/d log inverse_width.
  void features_gradient(Backend& b, const DeviceMatrix& t, const DeviceMatrix& dPhi,
                         DeviceMatrix* dt, Eigen::Ref<Eigen::VectorXd> dparams) const;

  Eigen::MatrixXd centres_;     // all transition frames (c x 1)
  Eigen::MatrixXd membership_;  // c x sets: 1 where frame m is in set s
  double inverse_width_, variance_;
};

}  // namespace tclvm::covariance
