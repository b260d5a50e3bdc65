#include "covariance/composite.h"

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

Composite::Composite(const char* kind, std::vector<std::unique_ptr<Covariance>> parts)
    : kind_(kind), parts_(std::move(parts)) {
  if (parts_.empty()) throw Error(kind_ + ": needs at least one covariance");
  for (std::size_t i = 0; i < parts_.size(); ++i)
    if (!parts_[i]) throw Error(kind_ + ": covariance " + std::to_string(i) + " is null");
  dim_ = parts_[0]->input_dim();
  for (std::size_t i = 1; i < parts_.size(); ++i)
    if (parts_[i]->input_dim() != dim_)
      throw Error(kind_ + ": " + parts_[i]->name() + " (part " + std::to_string(i) + ") has input dimension " +
                  std::to_string(parts_[i]->input_dim()) + ", " + parts_[0]->name() + " has " +
                  std::to_string(dim_));
}

Composite::Composite(const Composite& other) : kind_(other.kind_), dim_(other.dim_) {
  for (const auto& p : other.parts_) parts_.push_back(p->clone());
}

Index Composite::num_params() const { return total_params(parts_); }

Index Composite::offset(std::size_t i) const {
  Index o = 0;
  for (std::size_t k = 0; k < i; ++k) o += parts_.at(k)->num_params();
  return o;
}

Eigen::VectorXd Composite::params() const { return concatenated_params(parts_); }

void Composite::set_params(const Eigen::VectorXd& p) {
  check_param_count(name(), p, num_params());
  // All or nothing: set on copies first so that a rejected value leaves this unchanged.
  std::vector<std::unique_ptr<Covariance>> next;
  Index o = 0;
  for (const auto& c : parts_) {
    next.push_back(c->clone());
    next.back()->set_params(p.segment(o, c->num_params()));
    o += c->num_params();
  }
  parts_ = std::move(next);
}

std::vector<std::string> Composite::param_names() const { return concatenated_names(parts_); }

void Composite::save(RecordWriter& w, const std::string& prefix) const {
  w.put(prefix + "kind", kind_);
  w.put(prefix + "params", Eigen::MatrixXd(params()));
  w.put(prefix + "parts", std::int64_t(parts_.size()));
  for (std::size_t i = 0; i < parts_.size(); ++i) parts_[i]->save(w, prefix + "part" + std::to_string(i) + ".");
}

namespace {
// K = part 0's block, then K op= part i's block for the others (op: Composite::combine).
void combined(Backend& b, const std::vector<std::unique_ptr<Covariance>>& parts, DeviceMatrix& K,
              const std::function<void(const Covariance&, DeviceMatrix&)>& block,
              const std::function<void(const DeviceMatrix&, DeviceMatrix&)>& combine) {
  block(*parts[0], K);
  if (parts.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts.size(); ++i) {
    block(*parts[i], T);
    combine(T, K);
  }
}
}  // namespace

void Composite::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  combined(b, parts_, K, [&](const Covariance& p, DeviceMatrix& T) { part_cross(p, b, X, Z, T); },
           [&](const DeviceMatrix& T, DeviceMatrix& A) { combine(b, T, A); });
}

void Composite::do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const {
  combined(b, parts_, K, [&](const Covariance& p, DeviceMatrix& T) { part_square(p, b, X, T); },
           [&](const DeviceMatrix& T, DeviceMatrix& A) { combine(b, T, A); });
}

void Composite::do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const {
  combined(b, parts_, d, [&](const Covariance& p, DeviceMatrix& T) { part_diag(p, b, X, T); },
           [&](const DeviceMatrix& T, DeviceMatrix& A) { combine(b, T, A); });
}

// Each part's contraction gets the composite's outputs with its share Gi of G and its own
// segment of dparams.
void Composite::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  contract(
      b, c.G, [&](const Covariance& p, DeviceMatrix& K) { part_cross(p, b, X, Z, K); },
      [&](const Covariance& p, const DeviceMatrix& Gi, Eigen::Ref<Eigen::VectorXd> dp) {
        part_cross_gradient(p, b, X, Z, {Gi, c.dX, c.dZ, dp});
      },
      c.dparams);
}

void Composite::do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  contract(
      b, c.G, [&](const Covariance& p, DeviceMatrix& K) { part_square(p, b, X, K); },
      [&](const Covariance& p, const DeviceMatrix& Gi, Eigen::Ref<Eigen::VectorXd> dp) {
        part_square_gradient(p, b, X, {Gi, c.dX, nullptr, dp});
      },
      c.dparams);
}

void Composite::do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  contract(
      b, c.G, [&](const Covariance& p, DeviceMatrix& d) { part_diag(p, b, X, d); },
      [&](const Covariance& p, const DeviceMatrix& gi, Eigen::Ref<Eigen::VectorXd> dp) {
        part_diag_gradient(p, b, X, {gi, c.dX, nullptr, dp});
      },
      c.dparams);
}

std::string Composite::name() const {
  std::string s = kind_ + "(";
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    if (i) s += ',';
    s += parts_[i]->name();
  }
  return s + ")";
}

}  // namespace tclvm::covariance
