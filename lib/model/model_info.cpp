#include "model/model_info.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "mocap/bvh_pose.h"
#include "model/archive.h"
#include "model/gp_mapping.h"
#include "model/kernel_spec.h"
#include "model/model_validation.h"
#include "model/options.h"

namespace tclvm::model {

namespace {
// Root-mean-square distance of the latent points from their mean.
double latent_spread(const Eigen::MatrixXd& X) {
  if (X.rows() < 2) return 0;
  return std::sqrt((X.rowwise() - X.colwise().mean()).rowwise().squaredNorm().mean());
}

// The dynamics' activities in the order their first sequence comes.
std::vector<std::string> distinct_activities(const Archive& a) {
  std::vector<std::string> acts;
  for (const std::string& l : a.lines("dynamics.sequence_activities"))
    if (std::find(acts.begin(), acts.end(), l) == acts.end()) acts.push_back(l);
  return acts;
}

// Each activity's dynamics GP: its parameters are [free Z | kernel log-parameters | log beta].
void describe_dynamics(std::ostream& s, const Archive& a, Eigen::Index q) {
  const std::vector<std::string> acts = distinct_activities(a);
  const auto kernel = make_kernel(a.string("dynamics.kernel"), q);
  const Eigen::Index k = kernel->num_params();
  for (const auto& act : acts) {
    if (!a.has("dynamics." + act + ".params")) continue;  // single-frame sequences: no dynamics GP
    const Eigen::VectorXd p = a.vector("dynamics." + act + ".params");
    if (p.size() < k + 1) continue;
    kernel->set_params(p.segment(p.size() - 1 - k, k));
    s << "  dynamics " << act << ":" << kernel->describe() << "\n";
  }
  s << "  dynamics hyperparameters " << (a.integer("dynamics.learn_hyperparameters") ? "learned" : "fixed")
    << (a.integer("dynamics.hyperprior") ? ", eq. 5 hyperprior on" : ", no hyperprior") << ", noise = white variance"
    << " (+ fixed 1/beta " << 1 / a.scalar("dynamics.beta") << ")\n";
}
}  // namespace

std::string describe_model_file(const std::string& path) { return describe_model(Archive::load(path), path); }

std::string describe_model(const Archive& a, const std::string& label) {
  validate_model_archive(a);
  std::ostringstream s;
  s.precision(6);
  const Eigen::MatrixXd Y = a.matrix("data.Y"), X = a.matrix("latent.X");
  const Approximation approx = parse_approximation(a.string("mapping.approx"), a.source() + ": record 'mapping.approx'");
  s << label << ": tclvm model (format " << kFormatVersion << ", written by " << a.string("format.writer") << ")\n";
  s << "  GP-LVM, " << to_string(approx) << ", N = " << Y.rows() << " frames, D = " << Y.cols() << ", q = " << X.cols();
  if (approx == Approximation::Fitc) {
    const auto tied = a.ints("mapping.tied_indices");
    s << ", M = " << a.matrix("mapping.Z").rows() << (tied.empty() ? " free" : " tied") << " inducing points";
    if (a.has("model.inducing_placement") && a.string("model.inducing_placement") != "spaced")
      s << " (" << a.string("model.inducing_placement") << " frames)";
  }
  // The kernel rebuilt through the registry from its spec, described by itself.
  const auto kernel = make_kernel(a.string("mapping.kernel"), X.cols());
  kernel->set_params(a.vector("mapping.kernel_params"));
  s << "\n  kernel " << a.string("mapping.kernel") << ":" << kernel->describe();
  const double lb = a.scalar("mapping.log_beta");
  s << "\n  noise precision beta = " << std::exp(lb) << " (variance " << std::exp(-lb) << "), jitter "
    << a.scalar("mapping.jitter") << (a.integer("mapping.hyperprior") ? ", eq. 5 hyperprior on" : ", no hyperprior") << "\n";
  if (a.has("mapping.learn_scales") && a.integer("mapping.learn_scales")) {
    // Column j's variance is (K + I / beta) / s_j^2.
    const Eigen::VectorXd sc = GpMapping::scales_of(a.vector("mapping.log_scales")).transpose();
    Eigen::Index lo, hi;
    sc.minCoeff(&lo), sc.maxCoeff(&hi);
    std::vector<double> sorted(sc.data(), sc.data() + sc.size());
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    s << "  learned output scales (geometric mean 1): min " << sc[lo] << " (column " << lo << "), median "
      << median << ", max " << sc[hi] << " (column " << hi << ")\n";
  }
  if (a.has("data.bvh_hierarchy")) {
    const mocap::Bvh h = mocap::parse_bvh(a.string("data.bvh_hierarchy"), label);
    s << "  poses: the channels of a BVH hierarchy of " << h.joints.size() << " nodes (ROOT " << h.joints[0].name
      << "), " << h.channel_count() << " channels, the root's horizontal position as steps (mocap/bvh_pose.h); "
      << "tclvm simulate writes on it\n";
  }
  if (a.has("data.pose_frame") && a.string("data.pose_frame") != "world")
    s << "  poses in the " << a.string("data.pose_frame")
      << " frame (mocap/pose59_heading.h): the root's step and turn relative to the body\n";
  std::string terms = a.string("terms.names");
  for (char& c : terms)
    if (c == '\n') c = ',';
  s << "  objective terms: " << terms << "\n";
  if (a.has("x_prior.variance")) s << "  latent prior: N(0, " << a.scalar("x_prior.variance") << " I) on every point\n";
  else s << "  latent prior: none\n";
  if (a.has("dynamics.approx")) {
    std::string distinct;
    for (const std::string& l : distinct_activities(a)) distinct += (distinct.empty() ? "" : ",") + l;
    s << "  dynamics: GPDM " << a.string("dynamics.approx") << " (" << a.string("dynamics.kernel")
      << (a.integer("dynamics.difference") ? ", outputs x[t+1] - x[t]" : ", outputs x[t+1]") << "), "
      << a.ints("dynamics.sequence_starts").size() << " sequences, one dynamics per activity: " << distinct << "\n";
    describe_dynamics(s, a, X.cols());
  }
  if (a.has("back_constraint.count"))
    for (std::int64_t k = 0; k < a.integer("back_constraint.count"); ++k) {
      const std::string p = "back_constraint." + std::to_string(k) + ".";
      const std::string kind = a.string(p + "kind");
      s << "  back-constraint " << k << ": " << kind;
      if (kind == "mlp") s << " (" << a.integer(p + "hidden_units") << " hidden units)";
      if (kind == "kernel") {
        // Similarities on different features (e.g. periodic + transition).
        s << " (" << a.string(p + "similarity.kind");
        const std::int64_t terms = a.has(p + "terms") ? a.integer(p + "terms") : 1;
        for (std::int64_t t = 1; t < terms; ++t) s << " + " << a.string(p + "term" + std::to_string(t) + ".similarity.kind");
        // KernelBackConstraint::Combination::TransitionsReplace.
        if (a.has(p + "transitions_replace") && a.integer(p + "transitions_replace") == 1)
          s << ", the transitions replacing the others at their frames";
        s << ")";
      }
      s << " on latent dimension(s)";
      for (auto d : a.ints(p + "dims")) s << " " << d;
      s << "\n";
    }
  if (a.has("parameters.fixed")) {
    // Latent coordinates X[i,d] counted rather than listed (a whole column is N of them).
    std::string named;
    long latent = 0;
    for (const std::string& l : a.lines("parameters.fixed"))
      if (l.rfind("X[", 0) == 0) ++latent;
      else named += (named.empty() ? "" : ", ") + l;
    s << "  fixed parameters (held at their value): " << named;
    if (latent) s << (named.empty() ? "" : ", ") << latent << " latent coordinates X[i,d]";
    s << "\n";
  }
  s << "  training: " << a.integer("training.iterations") << " iterations, objective "
    << a.scalar("training.objective") << ", " << a.string("training.termination");
  if (a.has("training.optimiser") && !a.string("training.optimiser").empty())
    s << " (L-BFGS engine " << a.string("training.optimiser") << ")";
  if (a.has("training.dynamics_fit") && a.integer("training.dynamics_fit") > 0)
    s << "; then the dynamics hyperparameters fitted with X held (" << a.integer("training.dynamics_fit")
      << " evaluations)";
  s << "\n";
  s << "  latent extent:";
  for (Eigen::Index d = 0; d < X.cols(); ++d)
    s << " [" << X.col(d).minCoeff() << ", " << X.col(d).maxCoeff() << "]";
  s << ", spread (RMS distance from the mean) " << latent_spread(X) << "\n";
  return s.str();
}

}  // namespace tclvm::model
