#include "model/model_validation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "likelihood/jitter_cholesky.h"
#include "mocap/bvh_pose.h"
#include "model/kernel_spec.h"
#include "model/options.h"
#include "util/error.h"

namespace tclvm::model {

namespace {

using Index = Eigen::Index;

// Log-parameters (noise precision, kernel hyperparameters): exp() of them positive and
// finite, as covariance::positive_from_log requires (about [-745.13, 709.78]; training can
// take a white variance down to the smallest double).
bool usable_log(double v) { return std::isfinite(v) && std::exp(v) > 0 && std::isfinite(std::exp(v)); }
const std::string kLogWhy = "a log-parameter whose exp is positive and finite (about -745 to 709)";
// Latent coordinates and inducing inputs: a latent space is O(1) in scale (its prior is
// N(0, I)); far past any trained one, distances overflow.
constexpr double kLatentLimit = 1e8;
const std::string kLatentWhy = "a latent coordinate of magnitude <= 1e8";
// Data values, their offsets and scales (|y| <= 1e100; scales >= 1e-100): squares and
// quotients of them must stay finite.
constexpr double kDataLimit = 1e100;
const std::string kDataWhy = "a value of magnitude <= 1e100";
// Jitter added to a covariance's diagonal before its Cholesky: at most what training gives.
constexpr double kJitterLimit = likelihood::kMaxJitter;

class Checker {
 public:
  explicit Checker(const Archive& a) : a_(a) {}

  [[noreturn]] void bad(const std::string& record, const std::string& what) const {
    throw Error(a_.source() + ": record '" + record + "': " + what);
  }

  Eigen::MatrixXd finite_matrix(const std::string& name) const {
    Eigen::MatrixXd m = a_.matrix(name);
    for (Index j = 0; j < m.cols(); ++j)
      for (Index i = 0; i < m.rows(); ++i)
        if (!std::isfinite(m(i, j)))
          bad(name, "entry (" + std::to_string(i) + ", " + std::to_string(j) + ") is " + std::to_string(m(i, j)) +
                        ", expected a finite number");
    return m;
  }
  void shape(const std::string& name, const Eigen::MatrixXd& m, Index rows, Index cols, const std::string& why) const {
    if (m.rows() != rows || m.cols() != cols)
      bad(name, "is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) + ", expected " +
                    std::to_string(rows) + "x" + std::to_string(cols) + " (" + why + ")");
  }
  std::int64_t integer_in(const std::string& name, std::int64_t lo, std::int64_t hi) const {
    const std::int64_t v = a_.integer(name);
    if (v < lo || v > hi)
      bad(name, "is " + std::to_string(v) + ", expected an integer in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    return v;
  }
  double positive(const std::string& name) const {
    const double v = a_.scalar(name);
    if (!(v > 0) || !std::isfinite(v)) bad(name, "is " + std::to_string(v) + ", expected a finite number > 0");
    return v;
  }
  double finite(const std::string& name) const {
    const double v = a_.scalar(name);
    if (!std::isfinite(v)) bad(name, "is " + std::to_string(v) + ", expected a finite number");
    return v;
  }
  // A flag saved as 0 or 1.
  bool flag(const std::string& name) const { return integer_in(name, 0, 1) == 1; }
  // A number in [lo, hi] (finite numbers can still be absurd: a log-parameter of 1e308 makes
  // beta inf and training "converge" on an objective of 1e308).
  double in_range(const std::string& name, double lo, double hi, const std::string& why) const {
    const double v = finite(name);
    if (v < lo || v > hi) bad(name, "is " + std::to_string(v) + ", expected " + why);
    return v;
  }
  // Every entry finite and of magnitude <= limit.
  Eigen::MatrixXd bounded_matrix(const std::string& name, double limit, const std::string& why) const {
    return checked_matrix(name, [limit](double v) { return std::abs(v) <= limit; }, why);
  }
  // Every entry a log-parameter (usable_log).
  Eigen::MatrixXd log_matrix(const std::string& name) const { return checked_matrix(name, usable_log, kLogWhy); }
  template <class Ok>
  Eigen::MatrixXd checked_matrix(const std::string& name, Ok ok, const std::string& why) const {
    Eigen::MatrixXd m = finite_matrix(name);
    for (Index j = 0; j < m.cols(); ++j)
      for (Index i = 0; i < m.rows(); ++i)
        if (!ok(m(i, j)))
          bad(name, "entry (" + std::to_string(i) + ", " + std::to_string(j) + ") is " + std::to_string(m(i, j)) +
                        ", expected " + why);
    return m;
  }
  // A kernel spec record that builds (covariance/spec.cpp's grammar) and takes `params`'s
  // values, each a log-parameter exp() can take.
  void kernel(const std::string& spec, const std::string& params, const std::string& names, Index input_dim) const {
    std::unique_ptr<covariance::Covariance> k;
    try {
      k = make_kernel(a_.string(spec), input_dim);
    } catch (const Error& e) {
      bad(spec, e.what());
    }
    const Eigen::MatrixXd p = log_matrix(params);
    if (p.size() != k->num_params())
      bad(params, "has " + std::to_string(p.size()) + " values, the kernel (" + spec + ") takes " +
                      std::to_string(k->num_params()));
    if (!a_.has(names)) return;  // written for a reader, not read back: files may lack it
    std::string expected;
    for (const auto& n : k->param_names()) expected += (expected.empty() ? "" : "\n") + n;
    if (a_.string(names) != expected) bad(names, "does not name the kernel's parameters (" + spec + ")");
  }
  // Latent dimensions named by a prior or a back-constraint: each in [0, q), none twice
  // within `taken` (shared by all back-constraints: a dimension has one mapping).
  Approximation approximation(const std::string& name) const {
    return parse_approximation(a_.string(name), a_.source() + ": record '" + name + "'");
  }

  void dims(const std::string& name, Index q, std::set<std::int64_t>& taken) const {
    const auto d = a_.ints(name);
    if (d.empty()) bad(name, "names no latent dimension");
    for (auto k : d) {
      if (k < 0 || k >= q)
        bad(name, "names latent dimension " + std::to_string(k) + ", the latent space (model.latent_dim) has q = " +
                      std::to_string(q));
      if (!taken.insert(k).second) bad(name, "names latent dimension " + std::to_string(k) + " a second time");
    }
  }

  void run() {
    const Eigen::MatrixXd Y = bounded_matrix("data.Y", kDataLimit, kDataWhy);
    const Index N = Y.rows(), D = Y.cols();
    if (N < 2 || D < 1) bad("data.Y", "is " + std::to_string(N) + "x" + std::to_string(D) + ", expected at least 2 frames and 1 dimension");
    const Index q = integer_in("model.latent_dim", 1, D);
    const Eigen::MatrixXd bias = bounded_matrix("data.bias", kDataLimit, kDataWhy),
                          scale = bounded_matrix("data.scale", kDataLimit, kDataWhy);
    shape("data.bias", bias, D, 1, "one per column of data.Y");
    shape("data.scale", scale, D, 1, "one per column of data.Y");
    for (Index j = 0; j < D; ++j)
      if (!(scale(j, 0) >= 1 / kDataLimit))
        bad("data.scale", "entry " + std::to_string(j) + " is " + std::to_string(scale(j, 0)) +
                              ", expected >= 1e-100 (normalising divides by it)");
    if (a_.has("data.pose_frame")) {
      const std::string frame = a_.string("data.pose_frame");
      if (frame != "world" && frame != "heading") bad("data.pose_frame", "is '" + frame + "', expected world or heading");
      if (frame == "heading" && D != 59)
        bad("data.pose_frame", "is heading, the 59-dim pose vector's frame, but data.Y has " + std::to_string(D) + " columns");
    }
    if (a_.has("data.bvh_hierarchy")) bvh_hierarchy(D);
    shape("latent.X", bounded_matrix("latent.X", kLatentLimit, kLatentWhy), N, q, "N = rows of data.Y, q = model.latent_dim");
    if (a_.has("model.tie_inducing")) flag("model.tie_inducing");
    terms();
    mapping(N, q, D);
    back_constraints(N, q);
    if (a_.has("x_prior.variance")) in_range("x_prior.variance", 1 / kDataLimit, kDataLimit, "a variance in [1e-100, 1e100]");
    if (a_.has("dynamics.approx")) dynamics(N, q);
    if (a_.has("lle.dims")) locally_linear(N, q);
    integer_in("training.iterations", 0, std::numeric_limits<long>::max());
    integer_in("training.segment_length", 0, std::numeric_limits<long>::max());
    if (a_.has("training.dynamics_fit")) integer_in("training.dynamics_fit", 0, std::numeric_limits<long>::max());
    if (std::isnan(a_.scalar("training.objective"))) bad("training.objective", "is NaN");
  }

 private:
  // The BVH hierarchy whose channels the rows are (mocap/bvh_pose.h): it parses, and its
  // channels are the data's columns, in the world frame.
  void bvh_hierarchy(Index D) const {
    const std::string record = "data.bvh_hierarchy";
    std::int64_t channels = 0;
    try {
      channels = mocap::parse_bvh(a_.string(record), "the hierarchy").channel_count();
    } catch (const Error& e) {
      bad(record, std::string("is not a BVH hierarchy (") + e.what() + ")");
    }
    if (channels != D)
      bad(record, "has " + std::to_string(channels) + " channels, data.Y " + std::to_string(D) + " columns");
    if (a_.has("data.pose_frame") && a_.string("data.pose_frame") != "world")
      bad(record, "goes with the world pose frame, data.pose_frame is " + a_.string("data.pose_frame"));
  }

  // One term of each kind, named as it saves its records: a renamed term was loaded from the
  // records of its kind's name, a second of a kind as the first again (unknown kinds are the
  // loader's to name).
  void terms() const {
    const std::vector<std::string> names = a_.lines("terms.names"), kinds = a_.lines("terms.kinds");
    const std::map<std::string, std::string> record_name{
        {"gp_mapping", "mapping"}, {"gaussian_prior", "x_prior"}, {"locally_linear", "lle"}, {"gpdm", "dynamics"}};
    if (kinds.empty() || kinds[0] != "gp_mapping")
      bad("terms.kinds", "starts with '" + (kinds.empty() ? std::string() : kinds[0]) +
                             "', expected gp_mapping (the mapping is the first term)");
    if (names.size() != kinds.size())
      bad("terms.names", "has " + std::to_string(names.size()) + " names for " + std::to_string(kinds.size()) +
                             " kinds in terms.kinds");
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      const auto known = record_name.find(kinds[i]);
      if (known != record_name.end() && names[i] != known->second)
        bad("terms.names", "names term " + std::to_string(i) + " (of kind '" + kinds[i] + "') '" + names[i] +
                               "', expected '" + known->second + "'");
      for (std::size_t j = 0; j < i; ++j)
        if (kinds[j] == kinds[i]) bad("terms.kinds", "has kind '" + kinds[i] + "' twice, expected one term of each kind");
    }
  }

  void mapping(Index N, Index q, Index D) {
    const Approximation approx = approximation("mapping.approx");
    if (a_.has("mapping.learn_scales") && integer_in("mapping.learn_scales", 0, 1) == 1)
      shape("mapping.log_scales", log_matrix("mapping.log_scales"), D, 1,
            "one per output column (D = columns of data.Y)");
    kernel("mapping.kernel", "mapping.kernel_params", "mapping.kernel_param_names", q);
    if (!usable_log(finite("mapping.log_beta")))
      bad("mapping.log_beta", "is " + std::to_string(a_.scalar("mapping.log_beta")) + ", expected " + kLogWhy);
    positive("mapping.initial_beta");
    if (a_.has("mapping.hyperprior")) flag("mapping.hyperprior");
    jitter("mapping.jitter");
    const Eigen::MatrixXd Z = bounded_matrix("mapping.Z", kLatentLimit, kLatentWhy);
    const auto tied = a_.ints("mapping.tied_indices");
    if (approx == Approximation::Full) {
      if (!tied.empty()) bad("mapping.tied_indices", "has " + std::to_string(tied.size()) + " entries, an exact GP (mapping.approx full) has no inducing points");
      if (Z.rows() != 0) bad("mapping.Z", "has " + std::to_string(Z.rows()) + " rows, an exact GP (mapping.approx full) has no inducing points");
      return;
    }
    if (a_.has("model.tie_inducing") && flag("model.tie_inducing") == tied.empty())
      bad("mapping.tied_indices", "has " + std::to_string(tied.size()) + " entries, but model.tie_inducing says the " +
                                      "inducing points are " + (tied.empty() ? "tied to frames" : "free"));
    const Index M = tied.empty() ? Z.rows() : static_cast<Index>(tied.size());
    if (M < 1 || M > N)
      bad(tied.empty() ? "mapping.Z" : "mapping.tied_indices",
          "gives M = " + std::to_string(M) + " inducing points, expected M in [1, N = " + std::to_string(N) + "]");
    shape("mapping.Z", Z, M, q, "M inducing points x q = model.latent_dim");
    for (std::size_t k = 0; k < tied.size(); ++k)
      if (tied[k] < 0 || tied[k] >= N)
        bad("mapping.tied_indices", "entry " + std::to_string(k) + " is frame " + std::to_string(tied[k]) +
                                        ", expected a frame in [0, N = " + std::to_string(N) + ")");
  }

  void back_constraints(Index N, Index q) {
    if (!a_.has("back_constraint.count")) return;
    const auto count = integer_in("back_constraint.count", 0, q);
    std::set<std::int64_t> taken;
    for (std::int64_t i = 0; i < count; ++i) {
      const std::string p = "back_constraint." + std::to_string(i) + ".";
      dims(p + "dims", q, taken);
      finite_matrix(p + "params");
      const std::string kind = a_.string(p + "kind");
      const Eigen::MatrixXd F = finite_matrix(p + "features");
      if (F.rows() != N || F.cols() < 1)
        bad(p + "features", "is " + std::to_string(F.rows()) + "x" + std::to_string(F.cols()) + ", expected N = " +
                                std::to_string(N) + " rows (one per frame of data.Y) and at least one column");
      if (kind == "mlp") integer_in(p + "hidden_units", 1, 10000);
      if (kind != "kernel") continue;
      const std::int64_t terms = a_.has(p + "terms") ? integer_in(p + "terms", 1, 64) : 1;
      for (std::int64_t t = 1; t < terms; ++t) {
        const std::string pt = p + "term" + std::to_string(t) + ".";
        const Eigen::MatrixXd Ft = finite_matrix(pt + "features");
        if (Ft.rows() != N) bad(pt + "features", "has " + std::to_string(Ft.rows()) + " rows, expected N = " + std::to_string(N));
        similarity(pt);
      }
      similarity(p);
    }
  }

  void similarity(const std::string& p) {
    finite_matrix(p + "similarity.params");
    if (a_.has(p + "similarity.sets")) {
      const auto sets = integer_in(p + "similarity.sets", 0, 1 << 20);
      for (std::int64_t s = 0; s < sets; ++s) finite_matrix(p + "similarity.set" + std::to_string(s));
    }
  }

  void jitter(const std::string& name) const {
    in_range(name, 0, kJitterLimit, "a jitter in [0, 1e6]");
  }

  void dynamics(Index N, Index q) {
    const std::string p = "dynamics.";
    if (approximation(p + "approx") == Approximation::Fitc) integer_in(p + "inducing", 1, N);  // per activity, at most its pairs
    in_range(p + "start_variance", 1 / kDataLimit, kDataLimit, "a variance in [1e-100, 1e100]");
    in_range(p + "beta", 1 / kDataLimit, kDataLimit, "a precision in [1e-100, 1e100]");
    for (const char* f : {"difference", "hyperprior", "tie_inducing", "learn_hyperparameters"})
      if (a_.has(p + f)) flag(p + f);
    try {
      make_kernel(a_.string(p + "kernel"), q);
    } catch (const Error& e) {
      bad(p + "kernel", e.what());
    }
    const auto starts = a_.ints(p + "sequence_starts"), lengths = a_.ints(p + "sequence_lengths");
    if (starts.empty()) bad(p + "sequence_starts", "is empty: dynamics need at least one sequence");
    if (lengths.size() != starts.size())
      bad(p + "sequence_lengths", "has " + std::to_string(lengths.size()) + " entries, dynamics.sequence_starts " +
                                      std::to_string(starts.size()));
    for (std::size_t i = 0; i < starts.size(); ++i)
      if (starts[i] < 0 || lengths[i] < 1 || starts[i] > N || lengths[i] > N - starts[i])
        bad(p + "sequence_starts", "sequence " + std::to_string(i) + " covers rows [" + std::to_string(starts[i]) +
                                       ", " + std::to_string(starts[i]) + " + " + std::to_string(lengths[i]) +
                                       "), outside the N = " + std::to_string(N) + " frames of data.Y");
    // A frame belongs to one sequence: overlapping ones would train a dynamics on another
    // activity's frames (and pair a frame with a successor across trials).
    std::vector<std::pair<std::int64_t, std::size_t>> order;
    for (std::size_t i = 0; i < starts.size(); ++i) order.emplace_back(starts[i], i);
    std::sort(order.begin(), order.end());
    for (std::size_t k = 1; k < order.size(); ++k) {
      const std::size_t a = order[k - 1].second, b = order[k].second;
      if (starts[a] + lengths[a] > starts[b])
        bad(p + "sequence_starts", "sequences " + std::to_string(a) + " (rows [" + std::to_string(starts[a]) + ", " +
                                       std::to_string(starts[a] + lengths[a]) + ")) and " + std::to_string(b) +
                                       " (from row " + std::to_string(starts[b]) + ") overlap");
    }
    // Each activity's GP: its hyperparameters (log) and jitter.
    const std::vector<std::string> labels = a_.lines(p + "sequence_activities");
    const std::set<std::string> activities(labels.begin(), labels.end());
    for (const std::string& a : activities) {
      if (!a_.has(p + a + ".params")) continue;  // the loader names a missing one
      log_matrix(p + a + ".params");
      if (a_.has(p + a + ".jitter")) jitter(p + a + ".jitter");
    }
  }

  void locally_linear(Index N, Index q) {
    std::set<std::int64_t> taken;
    dims("lle.dims", q, taken);
    positive("lle.sigma2");
    for (std::size_t k = 0; k < taken.size(); ++k) {
      const std::string w = "lle.W" + std::to_string(k) + ".";
      const auto n = a_.integer(w + "size");
      if (n != N) bad(w + "size", "is " + std::to_string(n) + ", expected N = " + std::to_string(N) + " (frames of data.Y)");
      finite_matrix(w + "values");
    }
  }

  const Archive& a_;
};

}  // namespace

void validate_model_archive(const Archive& a) { Checker(a).run(); }

}  // namespace tclvm::model
