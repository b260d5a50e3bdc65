#pragma once
// Back-constraints in model files: each mapping's kind, latent dimensions, features and
// parameters (and, for kernel mappings, the similarity's kind and fixed hyperparameters),
// under records "back_constraint.<k>.*".
#include "constraints/back_constraint.h"
#include "model/archive.h"

namespace tclvm::model {

void save_back_constraints(Archive& archive, const constraints::BackConstraintSet& set);
// An empty set when the file has none.
constraints::BackConstraintSet load_back_constraints(const Archive& archive);

}  // namespace tclvm::model
