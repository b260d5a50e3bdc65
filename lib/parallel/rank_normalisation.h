#pragma once
// The normalisation of a data set whose trials are split across MPI ranks (issue #16:
// "each rank reads only its trials, normalisation statistics reduced across ranks"): each
// rank forms the column statistics of its own rows and they are summed (MpiWorld::sum,
// max) between the two passes data::Normalisation::fit_parts makes, so no rank sends
// another its frames for them. The result is fit() of every rank's rows stacked in rank
// order, to the rounding of the sums; constant columns and non-finite values are found
// as fit() finds them, the messages naming the row of the whole data set.
#include <Eigen/Dense>

#include "data/normalisation.h"
#include "parallel/mpi_world.h"

namespace tclvm::parallel {

// Collective. mine: this rank's rows (raw poses), the ranks' rows in rank order making
// the whole. Every rank gets the same Normalisation, or throws the same tclvm::Error.
data::Normalisation fit_normalisation(const MpiWorld& world, const Eigen::MatrixXd& mine);

}  // namespace tclvm::parallel
