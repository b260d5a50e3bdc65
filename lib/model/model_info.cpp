#include "model/model_info.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "model/archive.h"

namespace tclvm::model {

std::string describe_model_file(const std::string& path) {
  const Archive a = Archive::load(path);
  std::ostringstream s;
  s.precision(6);
  const Eigen::MatrixXd Y = a.matrix("data.Y"), X = a.matrix("latent.X");
  const std::string approx = a.string("mapping.approx");
  s << path << ": tclvm model (format " << kFormatVersion << ", written by " << a.string("format.writer") << ")\n";
  s << "  GP-LVM, " << approx << ", N = " << Y.rows() << " frames, D = " << Y.cols() << ", q = " << X.cols();
  if (approx == "fitc") {
    const auto tied = a.ints("mapping.tied_indices");
    s << ", M = " << a.matrix("mapping.Z").rows() << (tied.empty() ? " free" : " tied") << " inducing points";
  }
  s << "\n  kernel " << a.string("mapping.kernel") << ":";
  const Eigen::VectorXd kp = a.vector("mapping.kernel_params");
  std::stringstream names(a.string("mapping.kernel_param_names"));
  std::string n;
  for (Eigen::Index i = 0; i < kp.size() && std::getline(names, n); ++i) s << " " << n << " = " << std::exp(kp[i]);
  const double lb = a.scalar("mapping.log_beta");
  s << "\n  noise precision beta = " << std::exp(lb) << " (variance " << std::exp(-lb) << "), jitter "
    << a.scalar("mapping.jitter") << (a.integer("mapping.hyperprior") ? ", eq. 5 hyperprior on" : "") << "\n";
  std::string terms = a.string("terms.names");
  for (char& c : terms)
    if (c == '\n') c = ',';
  s << "  objective terms: " << terms << "\n";
  if (a.has("dynamics.approx")) {
    std::string acts = a.string("dynamics.sequence_activities"), distinct;
    std::stringstream lines(acts);
    for (std::string l; std::getline(lines, l);)
      if (("," + distinct + ",").find("," + l + ",") == std::string::npos) distinct += (distinct.empty() ? "" : ",") + l;
    s << "  dynamics: GPDM " << a.string("dynamics.approx") << " (" << a.string("dynamics.kernel")
      << (a.integer("dynamics.difference") ? ", outputs x[t+1] - x[t]" : ", outputs x[t+1]") << "), "
      << a.ints("dynamics.sequence_starts").size() << " sequences, one dynamics per activity: " << distinct << "\n";
  }
  if (a.has("back_constraint.count"))
    for (std::int64_t k = 0; k < a.integer("back_constraint.count"); ++k) {
      const std::string p = "back_constraint." + std::to_string(k) + ".";
      const std::string kind = a.string(p + "kind");
      s << "  back-constraint " << k << ": " << kind;
      if (kind == "mlp") s << " (" << a.integer(p + "hidden_units") << " hidden units)";
      if (kind == "kernel") {
        // A sum of similarities on different features (e.g. periodic + transition).
        s << " (" << a.string(p + "similarity.kind");
        const std::int64_t terms = a.has(p + "terms") ? a.integer(p + "terms") : 1;
        for (std::int64_t t = 1; t < terms; ++t) s << " + " << a.string(p + "term" + std::to_string(t) + ".similarity.kind");
        s << ")";
      }
      s << " on latent dimension(s)";
      for (auto d : a.ints(p + "dims")) s << " " << d;
      s << "\n";
    }
  s << "  training: " << a.integer("training.iterations") << " iterations, objective "
    << a.scalar("training.objective") << ", " << a.string("training.termination") << "\n";
  s << "  latent extent:";
  for (Eigen::Index d = 0; d < X.cols(); ++d)
    s << " [" << X.col(d).minCoeff() << ", " << X.col(d).maxCoeff() << "]";
  s << "\n";
  return s.str();
}

}  // namespace tclvm::model
