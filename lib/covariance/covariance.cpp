#include "covariance/covariance.h"

#include <cmath>
#include <sstream>

#include "covariance/checks.h"

namespace tclvm::covariance {

void Covariance::save(RecordWriter& w, const std::string& prefix) const {
  w.put(prefix + "kind", name());
  w.put(prefix + "params", Eigen::MatrixXd(params()));
}

std::string Covariance::describe() const {
  static const std::string inverse_width = "inverse_width";
  std::ostringstream s;
  s.precision(6);
  const auto names = param_names();
  const Eigen::VectorXd logs = params();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double v = std::exp(logs[static_cast<Index>(i)]);
    s << " " << names[i] << " = " << v;
    if (names[i].size() >= inverse_width.size() &&
        names[i].compare(names[i].size() - inverse_width.size(), inverse_width.size(), inverse_width) == 0)
      s << " (length scale " << 1 / std::sqrt(v) << ")";
  }
  return s.str();
}

void Covariance::cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  const std::string who = name() + ".cross";
  check_input(b, who, "X", X, input_dim());
  check_input(b, who, "Z", Z, input_dim());
  check_block(who, "K", K, X.rows(), Z.rows());
  do_cross(b, X, Z, K);
}

void Covariance::square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  const std::string who = name() + ".square";
  check_input(b, who, "X", X, input_dim());
  check_block(who, "K", K, X.rows(), X.rows());
  do_square(b, X, K);
}

void Covariance::diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  const std::string who = name() + ".diag";
  check_input(b, who, "X", X, input_dim());
  check_block(who, "d", d, X.rows(), 1);
  do_diag(b, X, d);
}

void Covariance::cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, const DeviceMatrix& G,
                                DeviceMatrix* dX, DeviceMatrix* dZ, Eigen::Ref<Eigen::VectorXd> dparams) const {
  check_cross_gradient_args(b, name() + ".cross_gradient", X, Z, G, dX, dZ, dparams, input_dim(), num_params());
  do_cross_gradient(b, X, Z, {G, dX, dZ, dparams});
}

void Covariance::square_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& G, DeviceMatrix* dX,
                                 Eigen::Ref<Eigen::VectorXd> dparams) const {
  check_square_gradient_args(b, name() + ".square_gradient", X, G, dX, dparams, input_dim(), num_params());
  do_square_gradient(b, X, {G, dX, nullptr, dparams});
}

namespace {
// The queued reductions' answers, once (the first part that needs one asks).
void answer_pending(Covariance::SharedReductions& s) {
  if (!s.pending) return;
  const auto [sum, trace] = s.pending->answer();
  s.pending.reset();
  if (sum) s.sum = sum;
  if (trace) s.trace = trace;
}
}  // namespace

double Covariance::sum_of_G(Backend& b, const Contraction& c) {
  if (!c.shared) return b.sum(c.G);
  answer_pending(*c.shared);
  if (!c.shared->sum) c.shared->sum = b.sum(c.G);
  return *c.shared->sum;
}

double Covariance::trace_of_G(Backend& b, const Contraction& c) {
  if (!c.shared) return b.trace(c.G);
  answer_pending(*c.shared);
  if (!c.shared->trace) c.shared->trace = b.trace(c.G);
  return *c.shared->trace;
}

void Covariance::diag_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& g, DeviceMatrix* dX,
                               Eigen::Ref<Eigen::VectorXd> dparams, const SharedReductions* known) const {
  check_diag_gradient_args(b, name() + ".diag_gradient", X, g, dX, dparams, input_dim(), num_params());
  if (!known) return do_diag_gradient(b, X, {g, dX, nullptr, dparams});
  SharedReductions shared = *known;
  do_diag_gradient(b, X, {g, dX, nullptr, dparams, &shared});
}

}  // namespace tclvm::covariance
