#include "infer/reconstruct.h"

#include <algorithm>
#include <cmath>

#include "infer/dynamics_starts.h"
#include "infer/sequence_likelihood.h"
#include "optimise/lbfgs.h"
#include "util/error.h"

namespace tclvm::infer {

Observed Observed::missing_columns(Index T, Index D, const std::vector<Index>& columns, Index from) {
  Observed o;
  o.mask.setConstant(T, D, true);
  for (Index c : columns) {
    if (c < 0 || c >= D) throw Error("missing column " + std::to_string(c) + " outside [0, " + std::to_string(D) + ")");
    for (Index t = std::max<Index>(from, 0); t < T; ++t) o.mask(t, c) = false;
  }
  return o;
}

Eigen::Array<bool, Eigen::Dynamic, 1> floor_variance(Eigen::VectorXd& var) {
  const Eigen::Array<bool, Eigen::Dynamic, 1> floored = var.array() < 0;
  var = var.cwiseMax(0.0);
  return floored;
}

double frame_negative_log_likelihood(const Predictive& mapping, double noise, const Eigen::MatrixXd& X,
                                     const Eigen::MatrixXd& Y, const Observed& observed, Eigen::MatrixXd* dX) {
  if (X.rows() != Y.rows() || observed.rows() != Y.rows() || observed.mask.cols() != Y.cols() ||
      Y.cols() != mapping.output_dim())
    throw Error("frame likelihood: X has " + std::to_string(X.rows()) + " rows, Y is " + std::to_string(Y.rows()) +
                "x" + std::to_string(Y.cols()) + ", the mask " + std::to_string(observed.rows()) + "x" +
                std::to_string(observed.mask.cols()) + " and the mapping has " +
                std::to_string(mapping.output_dim()) + " outputs");
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  mapping.predict(X, mean, var);
  const auto floored = floor_variance(var);
  const Eigen::MatrixXd present = observed.mask.cast<double>();
  const Eigen::MatrixXd r = (Y - mean).cwiseProduct(present);
  const Eigen::VectorXd s = (var.array() + noise).matrix();
  const Eigen::VectorXd n = present.rowwise().sum();
  double value = 0;
  for (Index t = 0; t < X.rows(); ++t) {
    if (!(s[t] > 0)) throw NumericalError("frame likelihood: predictive variance " + std::to_string(s[t]) +
                                          " <= 0 at frame " + std::to_string(t));
    value += isotropic_negative_log_likelihood(r.row(t).squaredNorm(), s[t], n[t]);
  }
  if (dX) {
    const Eigen::MatrixXd dmean = -(s.cwiseInverse().asDiagonal() * r);
    const Eigen::VectorXd dvar =
        floored.select(0.0, 0.5 * n.array() / s.array() - 0.5 * r.rowwise().squaredNorm().array() / s.array().square())
            .matrix();
    *dX += mapping.gradient(X, dmean, dvar);
  }
  return value;
}

namespace {
// L-BFGS's first step after each (re)start is steepest descent of length scale * |grad|.
// A trained latent space can be small (latent spread 0.03, kernel length scale 0.02)
// while the gradient of a frame's likelihood is 1e4: an unscaled first step lands far
// outside the data, the line search gives up and the point never leaves its start. The
// objective is scaled so that the first step is a tenth of the latent spread.
double objective_scale(const Eigen::VectorXd& grad, double spread) {
  const double g = grad.norm();
  if (!(g > 0) || !(spread > 0) || !std::isfinite(g)) return 1.0;
  return std::min(1.0, 0.1 * spread / g);
}

// Root-mean-square distance of the rows of P from their mean.
double spread_of(const Eigen::MatrixXd& P) {
  if (P.rows() < 2) return 0;
  return std::sqrt((P.rowwise() - P.colwise().mean()).rowwise().squaredNorm().mean());
}

optimise::LbfgsOptions quiet_options(long iterations, double scale = 1.0) {
  optimise::LbfgsOptions o;
  o.max_iterations = iterations;
  o.objective_scale = scale;
  o.ftol_rel = 1e-10;
  o.stop_on_signal = false;
  o.checkpoint_on_signal = false;
  return o;
}

// -log N(X | 0, v I) (v = 0: no prior), dX += its gradient.
double latent_prior(const Eigen::MatrixXd& X, double v, Eigen::MatrixXd* dX) {
  if (v == 0) return 0;
  if (!(v > 0)) throw Error("reconstruction: latent prior variance must be >= 0, got " + std::to_string(v));
  if (dX) *dX += X / v;
  return isotropic_negative_log_likelihood(X.squaredNorm(), v, static_cast<double>(X.size()));
}

// Every frame's start (ReconstructionOptions::start_dynamics), with the latent prior of
// variance v in the candidates' scores (0: none).
Eigen::MatrixXd frame_starts(const Predictive& mapping, const Eigen::MatrixXd& Y, const Observed& observed,
                             const Eigen::MatrixXd& candidates, const ReconstructionOptions& options, double v) {
  if (options.start_dynamics)
    return dynamics_candidates(mapping, *options.start_dynamics, options.noise_variance, Y, observed, candidates, v);
  return best_candidates(mapping, options.noise_variance, Y, observed, candidates, v);
}

// The posterior mean fills the missing entries; present entries are kept as given.
Eigen::MatrixXd complete_with_mean(const Predictive& mapping, const Eigen::MatrixXd& X,
                                   const Eigen::MatrixXd& Y, const Observed& observed) {
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  mapping.predict(X, mean, var);
  return observed.mask.select(Y, mean);
}

// Joint L-BFGS over the T x q trajectory from `start` for an objective f(x, g) of the
// flattened (column-major) trajectory.
template <class F>
Reconstruction optimise_trajectory(const Predictive& mapping, const F& f, const Eigen::MatrixXd& Y,
                                   const Observed& observed, const Eigen::MatrixXd& start, long iterations) {
  const Index T = Y.rows(), q = mapping.latent_dim();
  if (start.rows() != T || start.cols() != q)
    throw Error("sequence reconstruction: start is " + std::to_string(start.rows()) + "x" +
                std::to_string(start.cols()) + ", expected " + std::to_string(T) + "x" + std::to_string(q));
  Eigen::VectorXd x = start.reshaped();
  Eigen::VectorXd g0;
  Reconstruction out;
  out.start = start;
  out.initial_objective = f(x, g0);
  // The spread of the start trajectory, or of the mapping's inputs for a single frame.
  const double spread = T > 1 ? spread_of(start) : spread_of(mapping.state().inputs);
  const auto summary = optimise::minimise_lbfgs(f, x, quiet_options(iterations, objective_scale(g0, spread)));
  out.X = x.reshaped(T, q);
  out.objective = summary.final_objective;
  out.Y = complete_with_mean(mapping, out.X, Y, observed);
  return out;
}
}  // namespace

Eigen::MatrixXd candidate_score_table(const Predictive& mapping, double noise, const Eigen::MatrixXd& Y,
                                      const Observed& observed, const Eigen::MatrixXd& candidates,
                                      double latent_prior_variance) {
  if (candidates.rows() < 1 || candidates.cols() != mapping.latent_dim())
    throw Error("reconstruction: candidates are " + std::to_string(candidates.rows()) + "x" +
                std::to_string(candidates.cols()) + ", need at least one row of " +
                std::to_string(mapping.latent_dim()));
  const Index C = candidates.rows(), T = Y.rows();
  // frame_negative_log_likelihood's density for every frame at every candidate, from one
  // prediction at the candidates (it does not depend on the frame).
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  mapping.predict(candidates, mean, var);
  floor_variance(var);
  // Per candidate, once: the variance of its density and its latent prior.
  const Eigen::VectorXd s = var.array() + noise;
  for (Index c = 0; c < C; ++c)
    if (!(s[c] > 0)) throw NumericalError("reconstruction: predictive variance " + std::to_string(s[c]) +
                                          " <= 0 at candidate " + std::to_string(c));
  Eigen::VectorXd prior = Eigen::VectorXd::Zero(C);
  if (latent_prior_variance > 0)
    for (Index c = 0; c < C; ++c) prior[c] = latent_prior(candidates.row(c), latent_prior_variance, nullptr);
  Eigen::MatrixXd scores(C, T);
  for (Index t = 0; t < T; ++t) {
    const Eigen::RowVectorXd present = observed.mask.row(t).cast<double>();
    const double n = present.sum();
    for (Index c = 0; c < C; ++c) {
      const double r2 = (Y.row(t) - mean.row(c)).cwiseProduct(present).squaredNorm();
      scores(c, t) = isotropic_negative_log_likelihood(r2, s[c], n);
      if (latent_prior_variance > 0) scores(c, t) += prior[c];
    }
  }
  return scores;
}

Eigen::VectorXd candidate_scores(const Predictive& mapping, double noise, const Eigen::RowVectorXd& y,
                                 const Eigen::Matrix<bool, 1, Eigen::Dynamic>& present,
                                 const Eigen::MatrixXd& candidates, double latent_prior_variance) {
  Observed one;
  one.mask = present;
  return candidate_score_table(mapping, noise, y, one, candidates, latent_prior_variance).col(0);
}

Eigen::MatrixXd best_candidates(const Predictive& mapping, double noise, const Eigen::MatrixXd& Y,
                                const Observed& observed, const Eigen::MatrixXd& candidates,
                                double latent_prior_variance) {
  const Eigen::MatrixXd scores = candidate_score_table(mapping, noise, Y, observed, candidates, latent_prior_variance);
  Eigen::MatrixXd X(Y.rows(), mapping.latent_dim());
  for (Index t = 0; t < Y.rows(); ++t) {
    Index best = 0;
    scores.col(t).minCoeff(&best);
    X.row(t) = candidates.row(best);
  }
  return X;
}

Reconstruction reconstruct_points(const Predictive& mapping, const Eigen::MatrixXd& Y, const Observed& observed,
                                  const Eigen::MatrixXd& candidates, const ReconstructionOptions& options) {
  const Index T = Y.rows(), q = mapping.latent_dim();
  Reconstruction out;
  out.start = frame_starts(mapping, Y, observed, candidates, options, options.latent_prior_variance);
  out.X = out.start;
  const double spread = spread_of(candidates);
  for (Index t = 0; t < T; ++t) {
    Observed one;
    one.mask = observed.mask.row(t);
    const Eigen::MatrixXd y = Y.row(t);
    Eigen::VectorXd x = out.start.row(t).transpose();
    const auto f = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& g) {
      Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(1, q);
      const Eigen::MatrixXd xm = xv.transpose();
      const double v = frame_negative_log_likelihood(mapping, options.noise_variance, xm, y, one, &dX) +
                       latent_prior(xm, options.latent_prior_variance, &dX);
      g = dX.row(0).transpose();
      return v;
    };
    Eigen::VectorXd g0;
    out.initial_objective += f(x, g0);
    const auto summary = optimise::minimise_lbfgs(f, x, quiet_options(options.iterations, objective_scale(g0, spread)));
    out.X.row(t) = x.transpose();
    out.objective += summary.final_objective;
  }
  out.Y = complete_with_mean(mapping, out.X, Y, observed);
  return out;
}

double dynamics_negative_log_likelihood(const DynamicsPredictive& dyn, const Eigen::MatrixXd& X, Eigen::MatrixXd* dX) {
  if (!dyn.dynamics) throw Error("dynamics likelihood: no dynamics model given");
  const Index T = X.rows(), q = X.cols();
  if (T < 2) return 0;
  if (dyn.dynamics->latent_dim() != q || dyn.dynamics->output_dim() != q)
    throw Error("dynamics likelihood: the dynamics maps " + std::to_string(dyn.dynamics->latent_dim()) + " to " +
                std::to_string(dyn.dynamics->output_dim()) + " dimensions, the trajectory has " + std::to_string(q));
  const Eigen::MatrixXd Xin = X.topRows(T - 1);
  Eigen::MatrixXd target = X.bottomRows(T - 1);
  if (dyn.difference) target -= Xin;
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  dyn.dynamics->predict(Xin, mean, var);
  const auto floored = floor_variance(var);
  const Eigen::MatrixXd r = target - mean;
  const Eigen::VectorXd s = (var.array() + dyn.noise_variance).matrix();
  double value = 0;
  for (Index t = 0; t + 1 < T; ++t) {
    if (!(s[t] > 0)) throw NumericalError("dynamics likelihood: predictive variance <= 0 at frame " + std::to_string(t));
    value += isotropic_negative_log_likelihood(r.row(t).squaredNorm(), s[t], static_cast<double>(q));
  }
  if (dX) {
    const Eigen::MatrixXd dtarget = s.cwiseInverse().asDiagonal() * r;
    const Eigen::VectorXd dvar =
        floored.select(0.0, 0.5 * q / s.array() - 0.5 * r.rowwise().squaredNorm().array() / s.array().square()).matrix();
    dX->bottomRows(T - 1) += dtarget;
    if (dyn.difference) dX->topRows(T - 1) -= dtarget;
    dX->topRows(T - 1) += dyn.dynamics->gradient(Xin, -dtarget, dvar);
  }
  return value;
}

Reconstruction reconstruct_sequence(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                    const Eigen::MatrixXd& Y, const Observed& observed,
                                    const Eigen::MatrixXd& start, const ReconstructionOptions& options) {
  const Index T = Y.rows(), q = mapping.latent_dim();
  const auto f = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& g) {
    const Eigen::MatrixXd X = xv.reshaped(T, q);
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(T, q);
    const double v = frame_negative_log_likelihood(mapping, options.noise_variance, X, Y, observed, &dX) +
                     dynamics_negative_log_likelihood(dynamics, X, &dX) +
                     latent_prior(X, options.latent_prior_variance, &dX);
    g = dX.reshaped();
    return v;
  };
  return optimise_trajectory(mapping, f, Y, observed, start, options.iterations);
}

Reconstruction reconstruct_authors(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                   const Eigen::MatrixXd& Y, const Observed& observed,
                                   const Eigen::MatrixXd& candidates, const ReconstructionOptions& options) {
  const Index T = Y.rows(), q = mapping.latent_dim();
  // fgplvmPointLogLikelihood ranks the inducing points; no prior beside the dynamics.
  const Eigen::MatrixXd start = frame_starts(mapping, Y, observed, candidates, options, 0);
  const auto f = [&](const Eigen::VectorXd& xv, Eigen::VectorXd& g) {
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(T, q);
    const double v = authors_objective(mapping, dynamics, options.noise_variance, xv.reshaped(T, q), Y, observed, &dX);
    g = dX.reshaped();
    return v;
  };
  return optimise_trajectory(mapping, f, Y, observed, start, options.iterations);
}

double authors_objective(const Predictive& mapping, const DynamicsPredictive& dynamics, double noise_variance,
                         const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y, const Observed& observed,
                         Eigen::MatrixXd* dX) {
  return sequence_negative_log_likelihood(mapping, noise_variance, X, Y, observed, dX) +
         dynamics_sequence_negative_log_likelihood(dynamics, X, dX);
}

double laplace_negative_log_evidence(const Predictive& mapping, const DynamicsPredictive& dynamics,
                                     double noise_variance, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y,
                                     const Observed& observed) {
  const Index T = X.rows(), q = X.cols(), n = T * q;
  const auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd dX = Eigen::MatrixXd::Zero(T, q);
    authors_objective(mapping, dynamics, noise_variance, x.reshaped(T, q), Y, observed, &dX);
    return Eigen::VectorXd(dX.reshaped());
  };
  // The Hessian by central differences of the analytic gradient, on the scale of the
  // trajectory (a trained latent space can be 0.03 across).
  const Eigen::VectorXd x0 = X.reshaped();
  const double h = 1e-5 * std::max(spread_of(X), 1e-3);
  Eigen::MatrixXd H(n, n);
  for (Index i = 0; i < n; ++i) {
    Eigen::VectorXd xp = x0, xm = x0;
    xp[i] += h, xm[i] -= h;
    H.col(i) = (gradient(xp) - gradient(xm)) / (2 * h);
  }
  H = (0.5 * (H + H.transpose())).eval();
  // log|H| over its eigenvalues; an optimiser that stopped a little short of the optimum
  // can leave small negative ones: their magnitude is the curvature that counts.
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues();
  double logdet = 0;
  for (Index i = 0; i < n; ++i) logdet += std::log(std::max(std::abs(lambda[i]), 1e-300));
  const double f = authors_objective(mapping, dynamics, noise_variance, X, Y, observed, nullptr);
  return f + 0.5 * logdet - 0.5 * n * std::log(2 * M_PI);
}

}  // namespace tclvm::infer
