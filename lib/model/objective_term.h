#pragma once
// One additive term of the negative log posterior the model minimises:
//   L(X, theta) = sum_t term_t(X; theta_t)
// (the GP mapping -log p(Y | X, ...), the Gaussian prior on X, and later the GPDM dynamics
// of each sequence, an LLE prior, ...). A term sees the latent positions X (N x q, host)
// and owns its parameters theta_t; it returns its value, ACCUMULATES dL/dX into dX and
// WRITES dL/dtheta_t. dL/dX is the first-class output: a back-constraint that makes X a
// function g(Y; A) chains through it without the terms knowing.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/archive.h"
#include "util/error.h"

namespace tclvm::model {

using Eigen::Index;

class ObjectiveTerm {
 public:
  virtual ~ObjectiveTerm() = default;
  // Unique within a model; also the record prefix in the model file ("mapping", "x_prior").
  virtual std::string name() const = 0;
  // The type written to the file, so a loader can rebuild the term ("gp_mapping", ...).
  virtual std::string kind() const = 0;

  virtual Index num_params() const = 0;
  virtual Eigen::VectorXd params() const = 0;
  virtual void set_params(const Eigen::VectorXd& params) = 0;
  virtual std::vector<std::string> param_names() const = 0;

  // dX may be null (value only); then dparams is not touched. Otherwise dparams has size
  // num_params() and is overwritten. Throws NumericalError rather than returning NaN.
  virtual double evaluate(const Eigen::MatrixXd& X, Eigen::MatrixXd* dX,
                          Eigen::Ref<Eigen::VectorXd> dparams) = 0;

  // Everything needed to rebuild the term, under records "<name()>.*".
  virtual void save(Archive& archive) const = 0;
};

// A term without parameters of its own (the Gaussian prior on X, the LLE prior): it says
// so here once; set_params accepts the empty vector only.
class ParameterFreeTerm : public ObjectiveTerm {
 public:
  Index num_params() const final { return 0; }
  Eigen::VectorXd params() const final { return {}; }
  void set_params(const Eigen::VectorXd& params) final {
    if (params.size() != 0)
      throw Error(name() + ".set_params: the term has no parameters, got " + std::to_string(params.size()));
  }
  std::vector<std::string> param_names() const final { return {}; }
};

}  // namespace tclvm::model
