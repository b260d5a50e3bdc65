#pragma once
// Checks the records of a model file against each other before anything is built from
// them: a file with a valid checksum can still hold a latent.X of 0 rows, a
// back-constraint on dimension -1 or a NaN scale (a hand edit, a bug of another writer,
// a fuzzer), and those crashed or corrupted the heap far from the load.
#include "model/archive.h"

namespace tclvm::model {

// Throws tclvm::Error "<file>: record '<name>': <what is wrong, and against which other
// record>" at the first inconsistency: shapes (data.Y N x D, latent.X N x q, Z M x q,
// normalisation D), index ranges (back-constraint and LLE dimensions in [0, q), tied
// inducing frames and dynamics sequences in [0, N)), counts, and finiteness of every
// float64 record the model computes with.
void validate_model_archive(const Archive& a);

}  // namespace tclvm::model
