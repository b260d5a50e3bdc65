#pragma once
// One additive term of the negative log posterior the model minimises:
//   L(X, theta) = sum_t term_t(X; theta_t)
// (the GP mapping -log p(Y | X, ...), the Gaussian prior on X, and later the GPDM dynamics
// of each sequence, an LLE prior, ...). A term sees the latent positions X (N x q, host)
// and owns its parameters theta_t; it returns its value, ACCUMULATES dL/dX into dX and
// WRITES dL/dtheta_t. dL/dX is the first-class output: a back-constraint that makes X a
// function g(Y; A) chains through it without the terms knowing.
#include <Eigen/Dense>
#include <functional>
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

  // Optional: the costly part of the next evaluate() at X (with a gradient or without), as
  // tasks that read X and write only the term's own state. The model runs every term's tasks
  // at once (util/concurrent_tasks.h), then calls evaluate() with the same X in term order,
  // which takes their results and only adds them up, into dX in the order it always does: so
  // the objective and its gradient are the same to the last bit as one term after another.
  // X must stay unchanged until that evaluate(). A term that appends nothing does all of its
  // work in evaluate(), as before; after a failed task the model calls discard_prepared().
  virtual void prepare(const Eigen::MatrixXd& /*X*/, bool /*with_gradient*/,
                       std::vector<std::function<void()>>& /*tasks*/) {}
  virtual void discard_prepared() {}

  // Everything needed to rebuild the term, under records "<name()>.*".
  virtual void save(Archive& archive) const = 0;
};

// What a term's prepare() promised: the X (by address) and the gradient request its next
// evaluate() must come with. One place for the check both kinds of prepared terms make.
class PreparedEvaluation {
 public:
  void promise(const Eigen::MatrixXd& X, bool with_gradient) {
    X_ = &X;
    with_gradient_ = with_gradient;
  }
  void drop() { X_ = nullptr; }
  // Called first in evaluate(): true if prepare() ran for this very call, so its tasks'
  // results are there to be taken; false if nothing was prepared (evaluate() computes). The
  // promise is used up either way; a call other than the one promised throws.
  bool take(const Eigen::MatrixXd& X, bool with_gradient, const std::string& term) {
    const Eigen::MatrixXd* promised = X_;
    X_ = nullptr;
    if (!promised) return false;
    if (promised != &X || with_gradient_ != with_gradient)
      throw Error(term + ": evaluate() called with another X or gradient request than prepare()");
    return true;
  }

 private:
  const Eigen::MatrixXd* X_ = nullptr;
  bool with_gradient_ = false;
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
