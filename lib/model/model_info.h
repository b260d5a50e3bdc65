#pragma once
// A person-readable summary of a .tclvm file (for `tclvm info model.tclvm`): shapes,
// approximation, kernel hyperparameters in natural units, noise, jitter, terms, training.
// Reads the archive only (no backend, no data upload).
#include <string>

namespace tclvm::model {

std::string describe_model_file(const std::string& path);

class Archive;
// The same for a model in memory (LatentVariableModel::to_archive()), headed by `label`:
// what the experiment drivers print after training. Besides the shapes it gives the
// learned hyperparameters of every term (mapping, latent prior, each activity's
// dynamics) with their length scales, and the latent spread they are to be read against.
std::string describe_model(const Archive& archive, const std::string& label);

}  // namespace tclvm::model
