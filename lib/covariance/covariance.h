#pragma once
// A covariance function k(x, x') with its hyperparameters, evaluated on a Backend.
// Positive hyperparameters are exposed to the optimiser in log space.
//
// The white-noise convention is GPmat's: white contributes variance * I to square()
// and to diag(), and nothing to cross() (even when X and Z are the same points).
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "covariance/records.h"

namespace tclvm::covariance {

using compute::Backend;
using compute::DeviceMatrix;
using compute::Index;

class Covariance {
 public:
  virtual ~Covariance() = default;
  virtual std::unique_ptr<Covariance> clone() const = 0;
  // "rbf", "sum(rbf,bias,white)", ...
  virtual std::string name() const = 0;
  virtual Index input_dim() const = 0;

  // Optimiser parameters (log of each positive hyperparameter), and their names
  // ("rbf.inverse_width", "rbf.variance", ...).
  virtual Index num_params() const = 0;
  virtual Eigen::VectorXd params() const = 0;
  virtual void set_params(const Eigen::VectorXd& params) = 0;
  virtual std::vector<std::string> param_names() const = 0;

  // Writes prefix + "kind" (its registry name) and prefix + "params"; a kernel with more
  // state (periodic's embedding, transition's sets, a composite's parts) adds it. Loaded
  // back by covariance::load_covariance (registry.h).
  virtual void save(RecordWriter& w, const std::string& prefix) const;

  // Blocks. X (n x q), Z (m x q).
  virtual void cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                     DeviceMatrix& K) const = 0;                                  // n x m
  virtual void square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const = 0;  // n x n
  virtual void diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const = 0;    // n x 1

  // Gradient contractions: given G = dL/dK for a block, ACCUMULATE (+=) dL/dX, dL/dZ
  // (when non-null) and dL/dparams (always; size num_params()).
  virtual void cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                              const DeviceMatrix& G, DeviceMatrix* dX, DeviceMatrix* dZ,
                              Eigen::Ref<Eigen::VectorXd> dparams) const = 0;
  // G (n x n) need not be symmetric; X enters both arguments.
  virtual void square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G,
                               DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const = 0;
  // g (n x 1) = dL/d diag.
  virtual void diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g,
                             DeviceMatrix* dX, Eigen::Ref<Eigen::VectorXd> dparams) const = 0;
};

}  // namespace tclvm::covariance
