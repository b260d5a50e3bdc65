#include "model/back_constraint_io.h"

#include "constraints/kernel_back_constraint.h"
#include "constraints/mlp_back_constraint.h"
#include "covariance/registry.h"
#include "model/archive_records.h"
#include "util/error.h"

namespace tclvm::model {

using namespace constraints;

namespace {
// A similarity saves itself under "<p>similarity." and loads through the registry; the
// records (kind, params, and periodic's embedding or transition's sets) are format 1's.
void save_similarity(Archive& a, const std::string& p, const covariance::Covariance& k) {
  ArchiveWriter w(a);
  k.save(w, p + "similarity.");
}

std::unique_ptr<covariance::Covariance> load_similarity(const Archive& a, const std::string& p, Index dim) {
  return covariance::load_covariance(ArchiveReader(a), p + "similarity.", dim);
}
}  // namespace

void save_back_constraints(Archive& a, const BackConstraintSet& set) {
  a.put("back_constraint.count", std::int64_t(set.mappings().size()));
  for (std::size_t i = 0; i < set.mappings().size(); ++i) {
    const BackConstraint& m = *set.mappings()[i];
    const std::string p = "back_constraint." + std::to_string(i) + ".";
    a.put_ints(p + "dims", std::vector<std::int64_t>(m.dims().begin(), m.dims().end()));
    a.put(p + "params", Eigen::MatrixXd(m.params()));
    if (auto* mlp = dynamic_cast<const MlpBackConstraint*>(&m)) {
      a.put(p + "kind", std::string("mlp"));
      a.put(p + "hidden_units", std::int64_t(mlp->hidden_units()));
      a.put(p + "features", mlp->features());
    } else if (auto* kbr = dynamic_cast<const KernelBackConstraint*>(&m)) {
      a.put(p + "kind", std::string("kernel"));
      a.put(p + "features", kbr->features());
      save_similarity(a, p, kbr->similarity());
      // A sum of similarities on different features: terms 1.. under "termT.".
      if (kbr->num_terms() > 1) a.put(p + "terms", std::int64_t(kbr->num_terms()));
      if (kbr->combination() == KernelBackConstraint::Combination::TransitionsReplace)
        a.put(p + "transitions_replace", std::int64_t(1));  // absent: the sum (files before it)
      for (Index t = 1; t < kbr->num_terms(); ++t) {
        const std::string pt = p + "term" + std::to_string(t) + ".";
        a.put(pt + "features", kbr->term_features(t));
        save_similarity(a, pt, kbr->term_similarity(t));
      }
    } else {
      throw Error("model file: back-constraint '" + m.name() + "' cannot be saved (saved kinds: mlp, kernel)");
    }
  }
}

BackConstraintSet load_back_constraints(const Archive& a) {
  BackConstraintSet set;
  if (!a.has("back_constraint.count")) return set;
  for (std::int64_t i = 0; i < a.integer("back_constraint.count"); ++i) {
    const std::string p = "back_constraint." + std::to_string(i) + ".";
    const auto d = a.ints(p + "dims");
    std::vector<int> dims(d.begin(), d.end());
    const std::string kind = a.string(p + "kind");
    Eigen::MatrixXd F = a.matrix(p + "features");
    std::unique_ptr<BackConstraint> m;
    if (kind == "mlp") {
      m = std::make_unique<MlpBackConstraint>(dims, std::move(F), static_cast<int>(a.integer(p + "hidden_units")));
    } else if (kind == "kernel") {
      auto k = load_similarity(a, p, F.cols());
      std::vector<SimilarityTerm> terms;
      terms.push_back({std::move(F), std::move(k)});
      const std::int64_t count = a.has(p + "terms") ? a.integer(p + "terms") : 1;
      if (count < 1 || count > 64) throw Error(a.source() + ": " + p + "terms " + std::to_string(count) + " is not in [1, 64]");
      for (std::int64_t t = 1; t < count; ++t) {
        const std::string pt = p + "term" + std::to_string(t) + ".";
        Eigen::MatrixXd Ft = a.matrix(pt + "features");
        auto kt = load_similarity(a, pt, Ft.cols());
        terms.push_back({std::move(Ft), std::move(kt)});
      }
      const std::int64_t replace = a.has(p + "transitions_replace") ? a.integer(p + "transitions_replace") : 0;
      if (replace != 0 && replace != 1)
        throw Error(a.source() + ": " + p + "transitions_replace " + std::to_string(replace) + " is not 0 or 1");
      m = std::make_unique<KernelBackConstraint>(dims, std::move(terms),
                                                 replace ? KernelBackConstraint::Combination::TransitionsReplace
                                                         : KernelBackConstraint::Combination::Sum);
    } else {
      throw Error(a.source() + ": " + p + "kind '" + kind + "' (known: mlp, kernel)");
    }
    const Eigen::VectorXd params = a.vector(p + "params");
    if (params.size() != m->num_params())
      throw Error(a.source() + ": " + p + "params has " + std::to_string(params.size()) + " values, the " +
                  m->name() + " mapping takes " + std::to_string(m->num_params()));
    m->set_params(params);
    set.add(std::move(m));
  }
  return set;
}

}  // namespace tclvm::model
