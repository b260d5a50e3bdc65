#include "covariance/registry.h"

#include <cmath>

#include "covariance/bias.h"
#include "covariance/composite.h"
#include "covariance/isotropic.h"
#include "covariance/linear.h"
#include "covariance/periodic.h"
#include "covariance/rbf.h"
#include "covariance/rbf_ard.h"
#include "covariance/transition.h"
#include "covariance/white.h"
#include "util/error.h"

namespace tclvm::covariance {
namespace {

// A kernel without parts, made by f(input_dim).
template <class F>
auto leaf(F f) {
  return [f](Index q, Parts) -> std::unique_ptr<Covariance> { return f(q); };
}

std::unique_ptr<Covariance> periodic_on(Index q, Periodic::Embedding e) {
  if (q != 1)
    throw Error("periodic: acts on a phase (input dimension 1), the kernel's inputs have " + std::to_string(q) +
                " dimensions");
  return std::make_unique<Periodic>(e);
}

// Composites save "parts" and each part under "part<i>." (Composite::save). A damaged file
// must not nest them deep enough to run the stack out: at most kMaxPartDepth levels, as the
// spec grammar allows (spec.cpp).
constexpr int kMaxPartDepth = 32;
int part_depth(const std::string& prefix) {
  int n = 0;
  for (std::size_t at = prefix.find(".part"); at != std::string::npos; at = prefix.find(".part", at + 1)) ++n;
  return n;
}

template <Composite::Combination C>
std::unique_ptr<Covariance> load_composite(const RecordReader& r, const std::string& p, Index q) {
  if (part_depth(p) >= kMaxPartDepth)
    throw Error(r.source() + ": " + p.substr(0, 60) + "...: parts nested more than " + std::to_string(kMaxPartDepth) +
                " deep");
  const std::int64_t n = r.integer(p + "parts");
  if (n < 1 || n > 64) throw Error(r.source() + ": " + p + "parts " + std::to_string(n) + " is not in [1, 64]");
  Parts parts;
  for (std::int64_t i = 0; i < n; ++i) parts.push_back(load_covariance(r, p + "part" + std::to_string(i) + ".", q));
  return std::make_unique<Composite>(C, std::move(parts));
}

std::unique_ptr<Covariance> load_periodic(const RecordReader& r, const std::string& p, Index q) {
  const std::int64_t e = r.has(p + "embedding") ? r.integer(p + "embedding") : 0;
  if (e < 0 || e > 2) throw Error(r.source() + ": " + p + "embedding " + std::to_string(e) + " is not 0, 1 or 2");
  auto k = periodic_on(q, static_cast<Periodic::Embedding>(e));
  k->set_params(r.vector(p + "params"));
  return k;
}

std::unique_ptr<Covariance> load_transition(const RecordReader& r, const std::string& p, Index q) {
  if (q != 1) throw Error(r.source() + ": " + p + ": the transition similarity acts on a frame index (dimension 1), not " + std::to_string(q));
  std::vector<std::vector<double>> sets;
  const std::int64_t n = r.integer(p + "sets");
  if (n < 1 || n > 64) throw Error(r.source() + ": " + p + "sets " + std::to_string(n) + " is not in [1, 64]");
  for (std::int64_t s = 0; s < n; ++s) {
    const Eigen::VectorXd v = r.vector(p + "set" + std::to_string(s));
    sets.emplace_back(v.data(), v.data() + v.size());
  }
  auto k = std::make_unique<TransitionSimilarity>(sets);
  k->set_params(r.vector(p + "params"));
  return k;
}

// The table. Defaults are GPmat's initial values (rbf inverse width 1 and variance 1, bias
// variance 1, white variance exp(-2), linear variance 1).
std::vector<KernelEntry> built_in() {
  using E = Periodic::Embedding;
  using compute::Profile;
  using C = Composite::Combination;
  return {
      {"rbf", "isotropic squared exponential, [inverse_width, variance]",
       leaf([](Index q) { return std::make_unique<Rbf>(q, 1.0, 1.0); })},
      {"rbfard", "squared exponential with a scale per input dimension (ARD)",
       leaf([](Index q) { return std::make_unique<RbfArd>(q, 1.0, 1.0); })},
      {"matern32", "Matern 3/2, [inverse_width, variance]",
       leaf([](Index q) { return std::make_unique<IsotropicStationary>("matern32", q, Profile{Profile::Kind::Matern32}); })},
      {"matern52", "Matern 5/2, [inverse_width, variance]",
       leaf([](Index q) { return std::make_unique<IsotropicStationary>("matern52", q, Profile{Profile::Kind::Matern52}); })},
      {"ratquad", "rational quadratic, [inverse_width, variance, alpha]",
       leaf([](Index q) {
         return std::make_unique<IsotropicStationary>("ratquad", q, Profile{Profile::Kind::RationalQuadratic, 1.0});
       })},
      {"bias", "constant offset, [variance]", leaf([](Index q) { return std::make_unique<Bias>(q, 1.0); })},
      {"white", "white noise on the square block, [variance]",
       leaf([](Index q) { return std::make_unique<White>(q, std::exp(-2.0)); })},
      {"linear", "linear x.x', [variance]", leaf([](Index q) { return std::make_unique<Linear>(q, 1.0); })},
      {"lin", "linear (GPmat's name)", leaf([](Index q) { return std::make_unique<Linear>(q, 1.0); })},
      {"periodic", "RBF on (cos, sin) of a phase (section 6.1; 1-D input)",
       leaf([](Index q) { return periodic_on(q, E::Circle); }), false, load_periodic},
      {"periodic_cos", "RBF on cos of a phase (1-D input)", leaf([](Index q) { return periodic_on(q, E::Cos); }),
       false, load_periodic},
      {"periodic_sin", "RBF on sin of a phase (1-D input)", leaf([](Index q) { return periodic_on(q, E::Sin); }),
       false, load_periodic},
      {"transition", "eq. 6 transition similarity (back-constraints only: needs its transition sets)",
       [](Index, Parts) -> std::unique_ptr<Covariance> {
         throw Error("transition: needs its transition sets, which a kernel spec cannot give (it is made by "
                     "--back-constraint)");
       },
       false, load_transition},
      {"sum", "k_1 + k_2 + ...", [](Index, Parts p) { return std::make_unique<Composite>(C::Sum, std::move(p)); },
       true, load_composite<C::Sum>},
      {"product", "k_1 * k_2 * ... (element-wise)",
       [](Index, Parts p) { return std::make_unique<Composite>(C::Product, std::move(p)); }, true,
       load_composite<C::Product>},
  };
}

std::vector<KernelEntry>& table() {
  static std::vector<KernelEntry> t = built_in();
  return t;
}

}  // namespace

const std::vector<KernelEntry>& kernel_registry() { return table(); }

void register_kernel(KernelEntry entry) {
  if (entry.name.empty() || !entry.make) throw Error("register_kernel: a kernel needs a name and a make function");
  for (const auto& e : table())
    if (e.name == entry.name) throw Error("register_kernel: '" + entry.name + "' is already registered");
  table().push_back(std::move(entry));
}

const KernelEntry& find_kernel(const std::string& name, const std::string& context) {
  for (const auto& e : table())
    if (e.name == name) return e;
  throw Error(context + ": unknown kernel '" + name + "' (known: " + kernel_names() + ")");
}

std::string kernel_names() {
  std::string s;
  for (const auto& e : table()) s += (s.empty() ? "" : ", ") + e.name;
  return s;
}

std::unique_ptr<Covariance> load_covariance(const RecordReader& r, const std::string& prefix, Index input_dim) {
  const std::string kind = r.string(prefix + "kind");
  const KernelEntry& e = find_kernel(kind, r.source() + ": " + prefix + "kind");
  if (e.load) return e.load(r, prefix, input_dim);
  auto k = e.make(input_dim, {});
  const Eigen::VectorXd p = r.vector(prefix + "params");
  if (p.size() != k->num_params())
    throw Error(r.source() + ": " + prefix + "params has " + std::to_string(p.size()) + " values, " + kind +
                " takes " + std::to_string(k->num_params()));
  k->set_params(p);
  return k;
}

}  // namespace tclvm::covariance
