#pragma once
// A covariance function k(x, x') with its hyperparameters, evaluated on a Backend.
// Positive hyperparameters are exposed to the optimiser in log space.
//
// The white-noise convention is GPmat's: white contributes variance * I to square()
// and to diag(), and nothing to cross() (even when X and Z are the same points).
//
// Check once at the boundary, keep the hot path bare: the public block and gradient
// functions check their arguments (shapes, finite inputs, dparams' size) and call the
// protected do_* that a kernel implements, which check nothing. A kernel made of others
// (sum, product, periodic) calls its parts' do_* through the part_* forwards below, so a
// composite's inputs are checked once per call, not once per part.
#include <Eigen/Dense>
#include <memory>
#include <optional>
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
  // The hyperparameters for a person, as `tclvm info` prints them: " name = value" for each
  // in natural units (the exp of its log), an inverse width also as its length scale.
  std::string describe() const;

  // Blocks. X (n x q), Z (m x q): q = input_dim() columns, finite entries.
  void cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const;  // n x m
  void square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const;                        // n x n
  void diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const;                          // n x 1

  // Gradient contractions: given G = dL/dK for a block, ACCUMULATE (+=) dL/dX, dL/dZ
  // (when non-null) and dL/dparams (always; size num_params()).
  void cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, const DeviceMatrix& G,
                      DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::Ref<Eigen::VectorXd> dparams) const;
  // sum(G) and trace(G), once computed, when the parts of a sum share this G (Composite):
  // each part that needs one takes it through sum_of_G / trace_of_G, so that it is reduced
  // (a device round trip) once, and a sum whose parts need both reduces them in one.
  struct SharedReductions {
    std::optional<double> sum, trace;
    // Queued and not yet read (Backend::sum_and_trace_later): sum and trace once answered.
    std::shared_ptr<compute::Backend::PendingReductions> pending;
  };
  // Which reductions of G the square block's gradient takes (sum_of_G, trace_of_G): a sum
  // kernel whose parts take both reduces them in one device round trip.
  struct Reductions {
    bool sum = false, trace = false;
  };
  virtual Reductions square_gradient_reductions() const { return {}; }
  // G (n x n) need not be symmetric; X enters both arguments.
  void square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G, DeviceMatrix* dX,
                       Eigen::Ref<Eigen::VectorXd> dparams) const;
  // g (n x 1) = dL/d diag.
  // known: sum(g) when the caller has it already, as Backend::sum reduces it (the same bits;
  // the fused FITC passes reduce it with their own results, saving a device round trip).
  void diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g, DeviceMatrix* dX,
                     Eigen::Ref<Eigen::VectorXd> dparams, const SharedReductions* known = nullptr) const;

 protected:
  // A gradient contraction's arguments, as the do_* receive them: G = dL/dK of the block
  // (dL/d diag, n x 1, for the diagonal), and where to ACCUMULATE (+=): dX and dZ when
  // non-null (dZ is the cross block's alone), dparams always. Passed by value: it holds
  // references, and a kernel writes through c.dparams.
  struct Contraction {
    const DeviceMatrix& G;
    DeviceMatrix* dX;
    DeviceMatrix* dZ;
    Eigen::Ref<Eigen::VectorXd> dparams;
    SharedReductions* shared = nullptr;  // null: no sharing
  };
  // sum(c.G) and trace(c.G), from c.shared when a part sharing G has reduced them already
  // (same bits: the same reduction of the same matrix).
  static double sum_of_G(Backend& b, const Contraction& c);
  static double trace_of_G(Backend& b, const Contraction& c);

  // The same contracts on arguments the public functions have checked. The square block
  // and its gradient default to the cross block with X in both arguments (and dZ = dX); a
  // kernel overrides them only where the square block differs (white) or has a cheaper
  // form (syrk for linear and transition).
  virtual void do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const = 0;
  virtual void do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const { do_cross(b, X, X, K); }
  virtual void do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const = 0;
  virtual void do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const = 0;
  virtual void do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
    do_cross_gradient(b, X, X, {c.G, c.dX, c.dX, c.dparams, c.shared});
  }
  virtual void do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const = 0;

  // A part's do_* for the kernels built from others (C++ lets a subclass call a protected
  // member only on its own type, so these forward on the part's behalf).
  static void part_cross(const Covariance& k, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                         DeviceMatrix& K) {
    k.do_cross(b, X, Z, K);
  }
  static void part_square(const Covariance& k, Backend& b, const DeviceMatrix& X, DeviceMatrix& K) {
    k.do_square(b, X, K);
  }
  static void part_diag(const Covariance& k, Backend& b, const DeviceMatrix& X, DeviceMatrix& d) {
    k.do_diag(b, X, d);
  }
  static void part_cross_gradient(const Covariance& k, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z,
                                  Contraction c) {
    k.do_cross_gradient(b, X, Z, c);
  }
  static void part_square_gradient(const Covariance& k, Backend& b, const DeviceMatrix& X, Contraction c) {
    k.do_square_gradient(b, X, c);
  }
  static void part_diag_gradient(const Covariance& k, Backend& b, const DeviceMatrix& X, Contraction c) {
    k.do_diag_gradient(b, X, c);
  }
};

}  // namespace tclvm::covariance
