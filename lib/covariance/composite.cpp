#include "covariance/composite.h"

#include <optional>

#include "covariance/checks.h"
#include "util/error.h"

namespace tclvm::covariance {

Composite::Composite(Combination combination, std::vector<std::unique_ptr<Covariance>> parts)
    : combination_(combination), kind_(combination == Combination::Sum ? "sum" : "product"),
      parts_(std::move(parts)) {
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

Composite::Composite(const Composite& other)
    : combination_(other.combination_), kind_(other.kind_), dim_(other.dim_) {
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

void Composite::part_block(Block which, const Covariance& p, Backend& b, const DeviceMatrix& X,
                           const DeviceMatrix& Z, DeviceMatrix& K) const {
  switch (which) {
    case Block::Cross: return part_cross(p, b, X, Z, K);
    case Block::Square: return part_square(p, b, X, K);
    case Block::Diag: return part_diag(p, b, X, K);
  }
}

void Composite::block(Block which, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  part_block(which, *parts_[0], b, X, Z, K);
  if (parts_.size() == 1) return;
  DeviceMatrix T = b.allocate(K.rows(), K.cols());
  for (std::size_t i = 1; i < parts_.size(); ++i) {
    part_block(which, *parts_[i], b, X, Z, T);
    if (combination_ == Combination::Sum)
      b.axpy(1, T, K);
    else
      b.hadamard(T, K);
  }
}

void Composite::gradient(Block which, Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  // Part i's contraction with its share Gi, into the composite's outputs (dZ: the cross
  // block's alone) and its own segment of dparams.
  // A sum's parts all take c.G: they share one sum(G) and one trace(G) (e.g. rbf, bias and
  // white on a diagonal block each need the sum; bias and white on a square block the sum and
  // the trace), the outer composite's when this one is a part of a sum too. On a square
  // block the ones its parts take are queued here and answered when the first part asks:
  // after the rbf part's contraction has read its own results, with no wait of their own.
  SharedReductions local;
  SharedReductions* shared = c.shared ? c.shared : &local;
  if (which == Block::Square && combination_ == Combination::Sum && !shared->sum && !shared->trace &&
      !shared->pending) {
    const Reductions r = square_gradient_reductions();
    if (r.sum || r.trace) shared->pending = b.sum_and_trace_later(c.G, r.sum, r.trace);
  }
  const auto part_gradient = [&](std::size_t i, const DeviceMatrix& Gi) {
    const Covariance& p = *parts_[i];
    const Contraction ci{Gi, c.dX, which == Block::Cross ? c.dZ : nullptr,
                         c.dparams.segment(offset(i), p.num_params()), &Gi == &c.G ? shared : nullptr};
    switch (which) {
      case Block::Cross: return part_cross_gradient(p, b, X, Z, ci);
      case Block::Square: return part_square_gradient(p, b, X, ci);
      case Block::Diag: return part_diag_gradient(p, b, X, ci);
    }
  };
  if (combination_ == Combination::Sum) {  // dL/dK_i = dL/dK for every part
    for (std::size_t i = 0; i < parts_.size(); ++i) part_gradient(i, c.G);
    return;
  }
  // dL/dK_i = G .* prod_{j != i} K_j, with every part's block computed once.
  std::vector<DeviceMatrix> Ks;
  for (const auto& p : parts_) {
    Ks.push_back(b.allocate(c.G.rows(), c.G.cols()));
    part_block(which, *p, b, X, Z, Ks.back());
  }
  DeviceMatrix Gi = b.allocate(c.G.rows(), c.G.cols());
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    b.copy(c.G, Gi);
    for (std::size_t j = 0; j < Ks.size(); ++j)
      if (j != i) b.hadamard(Ks[j], Gi);
    part_gradient(i, Gi);
  }
}

Covariance::Reductions Composite::square_gradient_reductions() const {
  Reductions r;
  if (combination_ != Combination::Sum) return r;  // a product's parts take their own shares of G
  for (const auto& p : parts_) {
    const Reductions pr = p->square_gradient_reductions();
    r.sum = r.sum || pr.sum;
    r.trace = r.trace || pr.trace;
  }
  return r;
}

void Composite::do_cross(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, DeviceMatrix& K) const {
  block(Block::Cross, b, X, Z, K);
}
void Composite::do_square(Backend& b, const DeviceMatrix& X, DeviceMatrix& K) const { block(Block::Square, b, X, X, K); }
void Composite::do_diag(Backend& b, const DeviceMatrix& X, DeviceMatrix& d) const { block(Block::Diag, b, X, X, d); }

void Composite::do_cross_gradient(Backend& b, const DeviceMatrix& X, const DeviceMatrix& Z, Contraction c) const {
  gradient(Block::Cross, b, X, Z, c);
}
void Composite::do_square_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  gradient(Block::Square, b, X, X, c);
}
void Composite::do_diag_gradient(Backend& b, const DeviceMatrix& X, Contraction c) const {
  gradient(Block::Diag, b, X, X, c);
}

std::string Composite::name() const {
  std::string s = kind_ + "(";
  for (std::size_t i = 0; i < parts_.size(); ++i) {
    if (i) s += ',';
    s += parts_[i]->name();
  }
  return s + ")";
}

namespace {
std::unique_ptr<Covariance> composite_of(Composite::Combination c, std::initializer_list<const Covariance*> parts) {
  std::vector<std::unique_ptr<Covariance>> v;
  for (const Covariance* p : parts) v.push_back(p ? p->clone() : nullptr);
  return std::make_unique<Composite>(c, std::move(v));
}
}  // namespace

std::unique_ptr<Covariance> make_sum(std::initializer_list<const Covariance*> parts) {
  return composite_of(Composite::Combination::Sum, parts);
}

std::unique_ptr<Covariance> make_product(std::initializer_list<const Covariance*> parts) {
  return composite_of(Composite::Combination::Product, parts);
}

}  // namespace tclvm::covariance
