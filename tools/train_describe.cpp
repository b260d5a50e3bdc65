// What tclvm train prints about the model (train_describe.h).
#include "train_describe.h"

#include <cstdio>
#include <string>

#include "priors/gpdm_prior.h"

namespace tclvm::cli {

void print_model(const model::LatentVariableModel& m, const compute::Backend& backend) {
  const auto& c = m.config();
  std::printf("model: %s, q = %ld, %s, kernel %s, %ld parameters, backend %s\n",
              model::to_string(c.mapping.approx).c_str(), static_cast<long>(c.latent_dim),
              c.mapping.approx == model::Approximation::Fitc ? (std::to_string(c.inducing) + (c.tie_inducing ? " tied" : " free") + " inducing points").c_str() : "exact",
              c.mapping.kernel.c_str(), static_cast<long>(m.num_params()), backend.name().c_str());
}

void share_rows(TrainRanks& ranks, compute::Backend& backend, model::LatentVariableModel& m) {
  ranks.attach(backend, &m);
  std::string rows;
  for (const long n : ranks.rows_per_rank()) rows += ' ' + std::to_string(n);
  std::printf("MPI: %d ranks, rows per rank:%s\n", ranks.size(), rows.c_str());
}

void print_structure(const model::LatentVariableModel& m) {
  for (const auto& bc : m.back_constraints().mappings()) std::printf("back-constraint: %s\n", bc->name().c_str());
  const auto& fixed = m.fixed_names();
  if (!fixed.empty()) {
    std::printf("fixed: %zu parameter(s):", fixed.size());
    for (std::size_t i = 0; i < fixed.size() && i < 8; ++i) std::printf(" '%s'", fixed[i].c_str());
    std::printf("%s\n", fixed.size() > 8 ? " ..." : "");
  }
  if (const auto* d = m.find_term<const model::GpdmPrior>()) {
    std::string acts;
    for (const auto& a : d->activities()) acts += " " + a;
    std::printf("dynamics: GPDM (%s%s) per activity:%s\n", model::to_string(d->config().approx).c_str(),
                d->config().difference ? ", differences" : "", acts.c_str());
  }
}

}  // namespace tclvm::cli
