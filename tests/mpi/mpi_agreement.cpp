// Run under `mpirun -np P` (tests/CMakeLists.txt: P = 2 and 3): the normalisation fitted
// from each rank's own rows against the one-process one, then the objective and gradient
// of a model split by rows across P ranks against the one-process objective of the same
// model, and 20 L-BFGS iterations of each, for the FITC mapping alone, with GPDM
// dynamics and with back-constraints (which rank 0 maps). Rank 0 prints what it measured
// and the exit status says whether it agreed; the trials are the embedded generated
// gait's (several per rank, uneven blocks when P = 3).
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "data/generated.h"
#include "compute/make_backend.h"
#include "constraints/mlp_back_constraint.h"
#include "optimise/train.h"
#include "optimise/train_config.h"
#include "parallel/model_split.h"
#include "parallel/partition.h"
#include "parallel/rank_normalisation.h"
#include "priors/gpdm_prior.h"
#include "synth/gait.h"
#include "util/error.h"

using namespace tclvm;

namespace {
double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }
double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(b.lpNorm<Eigen::Infinity>(), 1e-300);
}

struct Case {
  std::string name;
  optimise::TrainConfig config;
  // Adds FITC GPDM dynamics with free inducing inputs (no flag builds them) to the model
  // the config builds, beside its Gaussian prior on X.
  bool free_dynamics_inducing = false;
  // Replaces the model's back-constraints by an MLP (5 hidden units) on these latent
  // dimensions of the poses, so that free and constrained columns of X meet.
  std::vector<int> mlp_dims{};
};

// One configuration on every rank; returns the number of failed checks (on rank 0).
int check(const parallel::MpiWorld& world, const Case& c, const data::Dataset& ds) {
  auto backend = compute::make_backend("cpu");
  std::unique_ptr<model::LatentVariableModel> m;
  std::vector<std::int64_t> row_starts;
  if (world.root()) {
    const data::Sequences seqs = ds.concatenate();
    std::vector<Eigen::Index> lengths;
    std::vector<double> weights;
    std::vector<std::int64_t> lengths64;
    for (int i = 0; i < seqs.sequence_count(); ++i) {
      lengths.push_back(seqs.length(i));
      lengths64.push_back(seqs.length(i));
      weights.push_back(static_cast<double>(seqs.length(i)));
    }
    m = c.config.build(*backend, seqs.Y, lengths, seqs.activities);
    if (c.free_dynamics_inducing) {
      model::DynamicsConfig dc;
      dc.inducing = 15;
      dc.tie_inducing = false;
      m->add_term(std::make_unique<model::GpdmPrior>(*backend, dc, model::make_sequences(lengths, seqs.activities), m->X()));
    }
    if (!c.mlp_dims.empty()) {
      constraints::BackConstraintSet bc;
      bc.add(std::make_unique<constraints::MlpBackConstraint>(c.mlp_dims, m->Y(), 5));
      m->set_back_constraints(std::move(bc));
    }
    row_starts = parallel::block_row_starts(lengths64, parallel::contiguous_blocks(weights, world.size()));
  }
  parallel::ModelSplit split = parallel::split_model(world, *backend, m.get(), row_starts);
  if (!world.root()) {
    split.objective->serve();  // the evaluations, then the training
    return 0;
  }
  int failures = 0;
  const auto expect = [&](bool ok, const std::string& what) {
    std::printf("%s  %s: %s\n", ok ? "ok  " : "FAIL", c.name.c_str(), what.c_str());
    failures += ok ? 0 : 1;
  };
  std::string rows;
  for (int r = 0; r < world.size(); ++r) {
    rows += ' ';  // appended apart: GCC 12's -Wrestrict misfires on " " + std::string at -O3
    rows += std::to_string(split.row_starts[r + 1] - split.row_starts[r]);
  }
  std::printf("%s: N = %ld over %d ranks, rows per rank:%s, %ld parameters\n", c.name.c_str(),
              static_cast<long>(m->Y().rows()), world.size(), rows.c_str(), static_cast<long>(m->num_params()));
  if (const auto* dynamics = m->find_term<model::GpdmPrior>()) {
    // The case the split must handle: a rank that holds no pairs of an activity still
    // takes part in its GP's sums (FitcLikelihood::take_part_without_rows).
    std::string without;
    for (const std::string& activity : dynamics->activities())
      for (int r = 0; r < world.size(); ++r) {
        bool holds = false;
        for (const auto& q : dynamics->sequences())
          holds |= q.activity == activity && q.length > 1 && q.start >= split.row_starts[r] && q.start < split.row_starts[r + 1];
        if (!holds) without += " rank " + std::to_string(r) + " (" + activity + ")";
      }
    if (world.size() > 1) expect(!without.empty(), "some rank holds no pairs of an activity:" + without);
  }

  // The objective and gradient at the start and at two points around it.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.05);
  const Eigen::VectorXd theta0 = m->params();
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd theta = theta0;
    if (k > 0)
      for (Eigen::Index i = 0; i < theta.size(); ++i) theta[i] += n(rng);
    Eigen::VectorXd g1, gP;
    const double v1 = m->objective(theta, &g1);
    const double vP = split.objective->evaluate(theta, &gP);
    const double vP_only = split.objective->evaluate(theta, nullptr);
    char line[200];
    std::snprintf(line, sizeof line, "point %d: objective %.12g vs one process %.12g (rel %.2e), value-only rel %.2e, gradient rel %.2e",
                  k, vP, v1, relative(vP, v1), relative(vP_only, v1), relative(gP, g1));
    expect(relative(vP, v1) <= 1e-10 && relative(vP_only, v1) <= 1e-10 && relative(gP, g1) <= 1e-10, line);
  }

  // A numerical failure (a first kernel variance of e^700 makes Lambda < 0 on every row)
  // reaches rank 0 as the one-process NumericalError, from the lowest failing rank; the
  // ranks stay in step, so the next evaluation agrees again. A non-finite theta is
  // refused on rank 0 before any rank sees it.
  {
    const auto names = m->param_names();
    Eigen::VectorXd theta = theta0;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i].find("mapping.log") == 0 && names[i].find("variance") != std::string::npos) {
        theta[i] = 700;
        break;
      }
    std::string one, split_message;
    Eigen::VectorXd g;
    try {
      m->objective(theta, &g);
    } catch (const Error& e) {
      one = e.what();
    }
    try {
      split.objective->evaluate(theta, &g);
    } catch (const NumericalError& e) {
      split_message = e.what();
    }
    expect(!one.empty() && split_message == "MPI rank 0: " + one, "a failure on every rank: \"" + split_message + "\" (one process: \"" + one + "\")");
    theta = theta0;
    theta[0] = std::nan("");
    std::string refused;
    try {
      split.objective->evaluate(theta, &g);
    } catch (const Error& e) {
      refused = e.what();
    }
    expect(refused.find("not finite") != std::string::npos, "a NaN in theta: \"" + refused + "\"");
    Eigen::VectorXd g1, gP;
    const double v1 = m->objective(theta0, &g1), vP = split.objective->evaluate(theta0, &gP);
    expect(relative(vP, v1) <= 1e-10 && relative(gP, g1) <= 1e-10, "the evaluation after them agrees again");
  }

  // 20 L-BFGS iterations, split and in one process, from the same start.
  auto one = model::LatentVariableModel::from_archive(*backend, m->to_archive());
  optimise::TrainOptions o = c.config.train_options("");
  o.lbfgs.max_iterations = 20;
  o.lbfgs.stop_on_signal = false;
  const optimise::Summary s1 = optimise::train(*one, o);
  o.objective = [&](const Eigen::VectorXd& t, Eigen::VectorXd& g) { return split.objective->evaluate(t, &g); };
  const optimise::Summary sP = optimise::train(*m, o);
  split.objective->finish();
  char line[200];
  std::snprintf(line, sizeof line, "20 iterations: objective %.12g vs %.12g (rel %.2e), parameters rel %.2e (%ld, %ld evaluations)",
                sP.final_objective, s1.final_objective, relative(sP.final_objective, s1.final_objective),
                relative(m->params(), one->params()), sP.iterations, s1.iterations);
  // Rounding differences of 1e-14 in the gradient grow along the L-BFGS path: the
  // parameters agree to about 1e-8 after 20 steps, the objective to about 1e-11.
  expect(sP.iterations == s1.iterations && relative(sP.final_objective, s1.final_objective) <= 1e-10 &&
             relative(m->params(), one->params()) <= 1e-6,
         line);
  return failures;
}
}  // namespace

// A row share that fails on one rank only (what a Lambda <= 0 in its rows does): every
// rank throws the same NumericalError naming that rank, and the sums still arrive.
int check_row_share_failure(const parallel::MpiWorld& world) {
  parallel::MpiRowShare share(world);
  const int last = world.size() - 1;
  double data[3] = {1, 2, static_cast<double>(world.rank())};
  std::string message;
  try {
    share.sum(data, 3, world.rank() == last ? "FITC Lambda[7] = -1 <= 0" : "");
  } catch (const NumericalError& e) {
    message = e.what();
  }
  const double P = world.size();
  const bool ok = message == "MPI rank " + std::to_string(last) + ": FITC Lambda[7] = -1 <= 0" && data[0] == P &&
                  data[1] == 2 * P && data[2] == P * (P - 1) / 2;
  // Every rank's verdict, so that rank 0 reports a failure on any.
  double bad = ok ? 0 : 1;
  world.sum(&bad, 1);
  if (world.root())
    std::printf("%s  row share failing on rank %d only: every rank threw \"%s\"\n", bad == 0 ? "ok  " : "FAIL", last,
                message.c_str());
  return bad == 0 ? 0 : 1;
}

// The normalisation from each rank's own rows (their statistics summed over the ranks)
// against Normalisation::fit of every row in one process: bias and scale to 1e-12
// relative, the same constant columns (issue #10: scale 1, no division by zero), also
// for a column constant on every rank but not across them, and the same refusal of a
// non-finite value or an overflowing variance in the last rank's rows (the message names
// the row of the whole). Every rank's verdict counts.
int check_normalisation(const parallel::MpiWorld& world, const data::Dataset& ds) {
  const Eigen::MatrixXd whole = ds.concatenate().Y;
  std::vector<std::int64_t> lengths;
  std::vector<double> weights;
  for (const auto& t : ds.trials) {
    lengths.push_back(t.frame_count());
    weights.push_back(static_cast<double>(t.frame_count()));
  }
  const auto starts = parallel::block_row_starts(lengths, parallel::contiguous_blocks(weights, world.size()));
  const Eigen::Index begin = starts[world.rank()], rows = starts[world.rank() + 1] - begin;
  const Eigen::Index last_rank_row = starts[world.size() - 1] + 3;  // a row of the last rank
  int bad = 0;
  const auto report = [&](bool ok, const std::string& what) {
    if (world.root()) std::printf("%s  normalisation: %s\n", ok ? "ok  " : "FAIL", what.c_str());
    bad += ok ? 0 : 1;
  };
  const auto per_entry = [](const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b) {
    return ((a - b).array().abs() / b.array().abs().max(1e-300)).maxCoeff();
  };
  const auto agree = [&](const Eigen::MatrixXd& Y, const std::string& name) {
    const data::Normalisation one = data::Normalisation::fit(Y);
    const data::Normalisation split = parallel::fit_normalisation(world, Y.middleRows(begin, rows));
    const double rb = per_entry(split.bias, one.bias), rs = per_entry(split.scale, one.scale);
    char line[300];
    std::snprintf(line, sizeof line, "%s: bias rel %.2e, scale rel %.2e, %zu constant column(s) as in one process", name.c_str(),
                  rb, rs, one.constant_columns.size());
    report(rb <= 1e-12 && rs <= 1e-12 && split.constant_columns == one.constant_columns, line);
  };
  const auto refuses = [&](const Eigen::MatrixXd& Y, const std::string& name) {
    std::string one, split;
    try {
      data::Normalisation::fit(Y);
    } catch (const Error& e) {
      one = e.what();
    }
    try {
      parallel::fit_normalisation(world, Y.middleRows(begin, rows));
    } catch (const Error& e) {
      split = e.what();
    }
    report(!one.empty() && split == one, name + ": \"" + split + "\" (one process: \"" + one + "\")");
  };
  agree(whole, "the generated gait");
  Eigen::MatrixXd Y = whole;
  Y.col(3).setConstant(0.25);
  for (int r = 0; r < world.size(); ++r) Y.col(4).segment(starts[r], starts[r + 1] - starts[r]).setConstant(r);
  agree(Y, "column 3 constant, column 4 constant within each rank only");
  Y = whole;
  Y(last_rank_row, 2) = std::nan("");
  refuses(Y, "a NaN in rank " + std::to_string(world.size() - 1) + "'s rows");
  Y = whole;
  Y(last_rank_row, 1) = 1e200;  // its square overflows
  refuses(Y, "1e200 in rank " + std::to_string(world.size() - 1) + "'s rows");
  double all = bad;
  world.sum(&all, 1);
  return all == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      std::printf("usage: mpirun -np P mpi_agreement\n  the objective, gradient and 20 L-BFGS iterations of models split "
                  "across the P ranks against one process (no flags)\n");
      return 0;
    }
  parallel::MpiWorld world(&argc, &argv);
  try {
    const data::Dataset ds = data::dataset_from_gait(synth::generate_gait());
    Case tied{"tied Z, rbf+bias+white", {}};
    tied.config.inducing = 25;
    Case free{"free Z, matern52+white, no hyperprior", {}};
    free.config.inducing = 15;
    free.config.free_inducing = true;
    free.config.kernel = "sum(matern52,white)";
    free.config.no_hyperprior = true;
    // --fix: rank 0 packs the free entries as the model does; a latent column and a
    // kernel parameter held, the second across the ranks' shared parameters.
    Case fixed{"tied Z, two parameter groups fixed", {}};
    fixed.config.inducing = 20;
    fixed.config.fix = {"X[*,2]", "mapping.log white.variance"};
    // GPDM dynamics (FITC, one GP per activity): every rank evaluates its own sequences'
    // pairs; with P = 2 and 3 some rank holds no run, so it takes part in the run GP's
    // sums with no pairs of it.
    Case gpdm{"GPDM dynamics, tied Z, x[t+1] - x[t]", {}};
    gpdm.config.inducing = 20;
    gpdm.config.dynamics = "gp-fitc";
    gpdm.config.dynamics_diff = true;
    gpdm.config.dynamics_inducing = 12;
    Case gpdm_fixed{"GPDM dynamics, x[t+1], fixed dynamics hyperparameters, free mapping Z", {}};
    gpdm_fixed.config.inducing = 15;
    gpdm_fixed.config.free_inducing = true;
    gpdm_fixed.config.dynamics = "gp-fitc";
    gpdm_fixed.config.fixed_dynamics = true;
    gpdm_fixed.config.dynamics_inducing = 10;
    Case gpdm_free{"GPDM dynamics with free Z beside the N(0, I) prior", {}};
    gpdm_free.config.inducing = 20;
    gpdm_free.free_dynamics_inducing = true;
    // Back-constraints, evaluated on rank 0: the ranks see the X it maps, and their
    // gradient returns through the mappings there. The MLP (--back-constraint mlp:10, every
    // latent dimension), the kernel one (an N x N matrix on rank 0), an MLP on one of three
    // dimensions beside free columns, --fix on back-constraint weights, and the Table 1
    // structure (the MLP with FITC GPDM dynamics per activity on differences).
    Case mlp{"MLP back-constraint (mlp:10), tied Z", {}};
    mlp.config.inducing = 20;
    mlp.config.back_constraint = "mlp:10";
    Case kernel{"kernel back-constraint (rbf:0.01), tied Z", {}};
    kernel.config.inducing = 20;
    kernel.config.back_constraint = "rbf:0.01";
    Case partial{"MLP back-constraint on latent dimension 1 only, free columns 0 and 2", {}};
    partial.config.inducing = 20;
    partial.mlp_dims = {1};
    Case mlp_fixed{"MLP back-constraint, its output weights and biases fixed", {}};
    mlp_fixed.config.inducing = 20;
    mlp_fixed.config.back_constraint = "mlp:10";
    mlp_fixed.config.fix = {"back_constraint.mlp0.W2*", "back_constraint.mlp0.b2*"};
    Case table1{"Table 1 structure: mlp:10, FITC GPDM per activity on x[t+1] - x[t]", {}};
    table1.config.inducing = 20;
    table1.config.back_constraint = "mlp:10";
    table1.config.dynamics = "gp-fitc";
    table1.config.dynamics_diff = true;
    table1.config.dynamics_inducing = 12;
    int failures = check_row_share_failure(world) + check_normalisation(world, ds) + check(world, tied, ds) + check(world, free, ds) +
                   check(world, fixed, ds) + check(world, gpdm, ds) + check(world, gpdm_fixed, ds) +
                   check(world, gpdm_free, ds) + check(world, mlp, ds) + check(world, kernel, ds) +
                   check(world, partial, ds) + check(world, mlp_fixed, ds) + check(world, table1, ds);
    if (world.root()) std::printf("%s\n", failures == 0 ? "all agree" : "DISAGREEMENT");
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    world.abort(e.what());
  }
}
