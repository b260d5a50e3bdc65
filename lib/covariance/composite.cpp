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

Index Composite::num_params() const {
  Index n = 0;
  for (const auto& p : parts_) n += p->num_params();
  return n;
}

Index Composite::offset(std::size_t i) const {
  Index o = 0;
  for (std::size_t k = 0; k < i; ++k) o += parts_.at(k)->num_params();
  return o;
}

Eigen::VectorXd Composite::params() const {
  Eigen::VectorXd p(num_params());
  Index o = 0;
  for (const auto& c : parts_) {
    p.segment(o, c->num_params()) = c->params();
    o += c->num_params();
  }
  return p;
}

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

std::vector<std::string> Composite::param_names() const {
  std::vector<std::string> n;
  for (const auto& c : parts_)
    for (auto& s : c->param_names()) n.push_back(std::move(s));
  return n;
}

void Composite::save(RecordWriter& w, const std::string& prefix) const {
  w.put(prefix + "kind", kind_);
  w.put(prefix + "params", Eigen::MatrixXd(params()));
  w.put(prefix + "parts", std::int64_t(parts_.size()));
  for (std::size_t i = 0; i < parts_.size(); ++i) parts_[i]->save(w, prefix + "part" + std::to_string(i) + ".");
}

std::string Composite::name() const {
  std::string s = kind_ + "(";
  for (std::size_t i = 0; i < parts_.size(); ++i) s += (i ? "," : "") + parts_[i]->name();
  return s + ")";
}

}  // namespace tclvm::covariance
