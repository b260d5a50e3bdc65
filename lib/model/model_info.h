#pragma once
// A person-readable summary of a .tclvm file (for `tclvm info model.tclvm`): shapes,
// approximation, kernel hyperparameters in natural units, noise, jitter, terms, training.
// Reads the archive only (no backend, no data upload).
#include <string>

namespace tclvm::model {

std::string describe_model_file(const std::string& path);

}  // namespace tclvm::model
