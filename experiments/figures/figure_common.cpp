#include "figure_common.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "data/generated.h"
#include "data/heading_frame.h"
#include "data/latent_measures.h"
#include "data/normalisation.h"
#include "data/training_set.h"
#include "mocap/pose59_heading.h"
#include "model/model_builder.h"
#include "synth/gait.h"
#include "util/error.h"

namespace tclvm::figures {

using Eigen::Index;

namespace {
// The style priors' neighbours with several subjects (one subject: the paper_figure's 16).
constexpr int kSeveralSubjectsNeighbours = 20;

// Generated subjects first .. first + count - 1 (0-based; 0 has the reference body) with
// `per_activity` walks and runs each, appended to d (whose skeleton stays, if it has one).
void add_generated_subjects(data::Dataset& d, int first, int count, int per_activity, std::string& source) {
  synth::GaitOptions g;
  g.subjects = first + count;
  g.walk_trials = g.run_trials = per_activity;
  const synth::GeneratedGait gait = synth::generate_gait(g);
  for (int k = first; k < first + count; ++k) {
    data::Dataset one = data::dataset_from_gait(gait, k);
    if (!d.skeleton) d.skeleton = one.skeleton;
    d.trials.insert(d.trials.end(), one.trials.begin(), one.trials.end());
  }
  source += (source.empty() ? "" : " + ") + std::string("generated subjects ") + std::to_string(first + 1) + "-" +
            std::to_string(first + count) + " (" + std::to_string(per_activity) + " walks + " +
            std::to_string(per_activity) + " runs each)";
}
}  // namespace

std::string subject_of(const std::string& trial) {
  if (trial.rfind("gen_s", 0) == 0) return trial.substr(4, trial.find('_', 4) - 4);  // gen_s2_01 -> s2
  if (trial.rfind("gen_", 0) == 0) return "s1";
  return "cmu" + trial.substr(0, trial.find('_'));  // 35_01 -> cmu35
}

data::Dataset load_data(const Options& o, bool large, std::string& source) {
  const bool several = large && o.subjects > 1;  // Fig. 3's "different subjects"
  data::TrainingSetOptions asked;
  asked.cmu_trials = several ? std::vector<int>{1, 2, 3, 4, 5, 6, 17, 18, 19, 20, 21, 22}
                     : large ? std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26}
                             : std::vector<int>{1, 2, 17, 18};
  asked.keep_channels = true;
  if (large) {
    asked.generated.walk_trials = 6;
    asked.generated.run_trials = 6;
  }
  data::TrainingSet set = data::load_training_set(o.data, asked);
  if (several) {
    data::Dataset d;
    source.clear();
    if (set.cmu_dir) {
      d = std::move(set.data);
      source = set.source + ", 6 walks + 6 runs";
    }
    // About as many frames as one subject's Fig. 3 set: training time grows as N^3.
    add_generated_subjects(d, set.cmu_dir ? 1 : 0, set.cmu_dir ? o.subjects - 1 : o.subjects,
                           std::max(2, 6 / o.subjects), source);
    return d;
  }
  if (set.cmu_dir) {
    source = set.source + ", " + std::to_string(asked.cmu_trials.size()) + " trials";
    return std::move(set.data);
  }
  const data::Dataset& all = set.data;
  data::Dataset d;
  d.skeleton = all.skeleton;
  int walks = 0, runs = 0;
  const int want = large ? 6 : 2;
  for (const auto& t : all.trials) {
    int& n = t.activity == "walk" ? walks : runs;
    if (n < want) {
      d.trials.push_back(t);
      ++n;
    }
  }
  source = "embedded generated gait, " + std::to_string(walks) + " walks + " + std::to_string(runs) + " runs";
  return d;
}

namespace {
model::GaitKnowledge knowledge(const data::GaitCycleSet& set) {
  model::GaitKnowledge k;
  k.phase = set.phase;
  k.cycle_rate = set.cycle_rate;
  k.step_length = set.step_length;
  k.transitions = {std::vector<Index>(set.right_contacts.begin(), set.right_contacts.end()),
                   std::vector<Index>(set.left_contacts.begin(), set.left_contacts.end())};
  return k;
}
}  // namespace

std::vector<model::Features> parse_style(const std::string& style) {
  // The features a style dimension may be (the phase features are the topology's, not a style).
  constexpr std::array<model::Features, 3> kStyles{model::Features::Pose, model::Features::GaitStyle,
                                                   model::Features::GaitSpeed};
  std::string accepted;
  for (const auto s : kStyles) accepted += model::to_string(s) + ", ";
  std::vector<model::Features> f;
  std::size_t start = 0;
  while (start <= style.size()) {
    const std::size_t comma = std::min(style.find(',', start), style.size());
    const std::string name = style.substr(start, comma - start);
    const auto known = std::find_if(kStyles.begin(), kStyles.end(),
                                    [&](model::Features s) { return model::to_string(s) == name; });
    if (known == kStyles.end())
      throw Error("--style '" + name + "' (accepted: " + accepted + "or a comma-separated list of them)");
    const model::Features one = *known;
    if (std::find(f.begin(), f.end(), one) != f.end()) throw Error("--style '" + style + "' names '" + name + "' twice");
    f.push_back(one);
    start = comma + 1;
  }
  return f;
}

std::vector<model::Features> style_features(const Options& o) {
  if (!o.style.empty()) return parse_style(o.style);
  if (o.subjects > 1) return {model::Features::GaitStyle, model::Features::Pose};
  return {model::Features::Pose};
}

Index hybrid_latent_dim(const Options& o) { return 2 + static_cast<Index>(style_features(o).size()); }

model::PoseFrame pose_frame_of(const Options& o) {
  if (!o.pose_frame.empty()) return model::parse_pose_frame(o.pose_frame, "--pose-frame");
  return o.subjects > 1 ? model::PoseFrame::Heading : model::PoseFrame::World;
}

Trained train(compute::Backend& backend, const std::string& kind, const data::GaitCycleSet& set,
              const data::Dataset& d, const Options& o) {
  const model::PoseFrame frame = pose_frame_of(o);
  const Eigen::MatrixXd Y = frame == model::PoseFrame::Heading ? data::heading_frame_rows(set, d) : set.Y;
  const auto norm = data::Normalisation::fit(Y);
  std::vector<Index> lengths(set.lengths.begin(), set.lengths.end());
  const auto seqs = model::make_sequences(lengths, set.activities);
  model::ModelSpec spec = model::ModelSpec::paper_figure(kind);
  if (kind == "hybrid") {
    const std::vector<model::Features> styles = style_features(o);
    spec.locally_linear.dims.at(0).features = styles[0];
    for (std::size_t k = 1; k < styles.size(); ++k)  // after the phase's dimensions 2 and 3
      spec.locally_linear.dims.push_back({static_cast<int>(2 + k), styles[k], false});
    spec.model.latent_dim = hybrid_latent_dim(o);
    const auto described = [](model::Features f) {
      return f == model::Features::Pose        ? "the poses"
             : f == model::Features::GaitStyle ? "the gait style (each trial's cadence and the phase)"
                                               : "the gait style and speed (each trial's cadence and speed, and the phase)";
    };
    if (styles[0] != model::Features::Pose) std::printf("  hybrid's style prior on %s, not the poses\n", described(styles[0]));
    for (std::size_t k = 1; k < styles.size(); ++k)
      std::printf("  and a style prior on %s on latent dimension %zu\n", described(styles[k]), 3 + k);
    if (o.subjects > 1) {
      // Several people: the mapping learns a scale per pose column (with one noise level for
      // all 59 it explained the legs' differences between people as noise: three generated
      // subjects' walks came back at a knee range of 41-48 deg at their own latent points,
      // against 50-61 in the data; 47-56 with the scales), and 20 neighbours reach like
      // frames of other trials, which the style dimensions then hold apart (with 16 Fig. 5's
      // speed varied 5 %; with 24 the paths were rougher, 0.99 against 0.49).
      spec.model.mapping.learn_scales = true;
      spec.locally_linear.neighbours = kSeveralSubjectsNeighbours;
      std::printf("  several subjects: a learned scale per pose column, %d neighbours in the style priors\n",
                  spec.locally_linear.neighbours);
    }
  }
  if (frame == model::PoseFrame::Heading)
    std::printf("  poses in the heading frame (the root's step and turn relative to the body)\n");
  Trained t;
  t.model = model::build_model(backend, spec, norm.apply(Y),
                               model::Normalisation{norm.bias.transpose(), norm.scale.transpose(), frame}, seqs,
                               knowledge(set));
  optimise::TrainOptions to;
  to.lbfgs.max_iterations = o.iterations;
  const auto t0 = std::chrono::steady_clock::now();
  t.summary = optimise::train(*t.model, to);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  %-24s objective %12.3f  %ld iterations  %.1f s  (%s)\n", kind.c_str(), t.summary.final_objective,
              t.summary.iterations, t.seconds, t.summary.termination.c_str());
  std::fflush(stdout);
  return t;
}

void write_latent(const std::filesystem::path& path, const model::LatentVariableModel& m,
                  const data::GaitCycleSet& set) {
  std::ofstream f(path);
  if (!f) throw Error(path.string() + ": cannot open for writing");
  const Index q = std::max<Index>(3, m.X().cols());  // x0..x2 always (the plots' columns)
  f << "row,trial,activity";
  for (Index d = 0; d < q; ++d) f << ",x" << d;
  f << ",phase,right_contact,left_contact\n";
  f.precision(8);
  const auto has = [](const std::vector<long>& v, long r) { return std::find(v.begin(), v.end(), r) != v.end(); };
  for (Index r = 0; r < m.X().rows(); ++r) {
    const long tr = set.trial_of_row[r];
    f << r << "," << set.names[tr] << "," << set.activities[tr];
    for (Index d = 0; d < q; ++d) f << "," << (d < m.X().cols() ? m.X()(r, d) : 0.0);
    f << "," << set.phase[r] << "," << has(set.right_contacts, r) << "," << has(set.left_contacts, r) << "\n";
  }
}

std::vector<std::string> row_activities(const data::GaitCycleSet& set) {
  std::vector<std::string> a(set.Y.rows());
  for (Index r = 0; r < set.Y.rows(); ++r) a[r] = set.activities[set.trial_of_row[r]];
  return a;
}

void print_latent_measures(const std::string& kind, const Eigen::MatrixXd& X, const data::GaitCycleSet& set) {
  const auto labels = row_activities(set);
  const auto rough = data::trajectory_roughness(X, set.lengths);
  double lo = 1e300, hi = -1e300;
  for (double r : rough)
    if (!std::isnan(r)) lo = std::min(lo, r), hi = std::max(hi, r);
  std::printf("  %-24s roughness %.2f (trials %.2f-%.2f)  walk-run gap %.3f  same-foot contact gap right %.3f"
              " left %.3f  phase misalignment %.2f rad\n",
              kind.c_str(), data::median(rough), lo, hi, data::activity_gap(X, labels, "walk", "run"),
              data::contact_gap(X, labels, set.right_contacts, "walk", "run"),
              data::contact_gap(X, labels, set.left_contacts, "walk", "run"),
              data::phase_misalignment(X, labels, set.phase, "walk", "run"));
  std::fflush(stdout);
}

void print_subject_measures(const Eigen::MatrixXd& X, const data::GaitCycleSet& set) {
  std::vector<std::string> subjects, row_subject(set.Y.rows());
  for (Index r = 0; r < set.Y.rows(); ++r) {
    row_subject[r] = subject_of(set.names[set.trial_of_row[r]]);
    if (std::find(subjects.begin(), subjects.end(), row_subject[r]) == subjects.end()) subjects.push_back(row_subject[r]);
  }
  if (subjects.size() < 2) return;
  const auto rough = data::trajectory_roughness(X, set.lengths);
  // The style axis's spread within an activity, every subject's frames pooled: a style axis
  // that holds people apart has a wide one, so each subject's walk-run gap over it is small.
  double sum[2] = {0, 0}, sum2[2] = {0, 0};
  long count[2] = {0, 0};
  for (Index i = 0; i < X.rows(); ++i) {
    const int run = set.activities[set.trial_of_row[i]] == "run";
    sum[run] += X(i, 0), sum2[run] += X(i, 0) * X(i, 0), ++count[run];
  }
  double var = 0;
  for (int a = 0; a < 2; ++a)
    if (count[a] > 0) var += 0.5 * (sum2[a] / double(count[a]) - std::pow(sum[a] / double(count[a]), 2));
  const double spread = std::sqrt(std::max(var, 0.0));
  if (count[0] && count[1])
    std::printf("  style (dimension 1) across subjects: runs - walks %.3f over the within-activity SD %.3f = %.1f\n",
                sum[1] / double(count[1]) - sum[0] / double(count[0]), spread,
                (sum[1] / double(count[1]) - sum[0] / double(count[0])) / spread);
  for (const auto& s : subjects) {
    std::vector<double> r;
    double style[2] = {0, 0};
    long n[2] = {0, 0};
    for (std::size_t t = 0; t < set.names.size(); ++t)
      if (subject_of(set.names[t]) == s) r.push_back(rough[t]);
    for (Index i = 0; i < X.rows(); ++i)
      if (row_subject[i] == s) {
        const int run = set.activities[set.trial_of_row[i]] == "run";
        style[run] += X(i, 0), ++n[run];
      }
    const double walks = n[0] ? style[0] / double(n[0]) : std::nan(""), runs = n[1] ? style[1] / double(n[1]) : std::nan("");
    std::printf("  subject %-6s roughness %.2f  phase misalignment to %s %.2f rad  style: walks %.3f, runs %.3f, "
                "gap %.1f within-activity SDs\n",
                s.c_str(), data::median(r), subjects[0].c_str(),
                s == subjects[0] ? 0.0 : data::phase_misalignment(X, row_subject, set.phase, subjects[0], s), walks, runs,
                (runs - walks) / spread);
  }
  std::fflush(stdout);
}

void print_style_order(const Eigen::MatrixXd& X, const data::GaitCycleSet& set, const data::Dataset& d) {
  for (const std::string a : {"walk", "run"}) {
    std::vector<long> trials;
    std::vector<double> speed;
    double lo = 1e300, hi = -1e300;
    for (std::size_t t = 0; t < set.names.size(); ++t) {
      if (set.activities[t] != a) continue;
      trials.push_back(static_cast<long>(t));
      double v = std::nan("");
      for (const auto& trial : d.trials)
        if (trial.name == set.names[t] && trial.Y.rows() >= data::GaitMeasureOptions{}.window) {
          v = 0;
          const auto w = data::gait_windows(trial.Y, *d.skeleton);
          for (const auto& x : w) v += x.speed_kmh / double(w.size());
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      speed.push_back(v);
    }
    if (trials.size() < 2) continue;
    const auto o = data::style_order(X, set.lengths, 0, trials, speed);
    std::printf("  style (dimension 1) of the %zu %ss: between-trial SD %.3f, within-trial %.3f, correlation with "
                "the trial's speed %.2f (%.1f-%.1f km/h)\n",
                trials.size(), a.c_str(), o.between, o.within, o.correlation, lo, hi);
  }
  std::fflush(stdout);
}

void print_reconstructed_gait(model::LatentVariableModel& m, const data::GaitCycleSet& set, const data::Dataset& d) {
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  m.predict(m.X(), mean, var);
  const bool heading = m.normalisation().pose_frame == model::PoseFrame::Heading;
  const long window = data::GaitMeasureOptions{}.window;
  for (const std::string a : {"walk", "run"}) {
    struct Range {
      double lo = 1e300, hi = -1e300;
      void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
    } data_speed, data_knee, model_speed, model_knee;
    long trials = 0, start = 0;
    for (std::size_t t = 0; t < set.names.size(); start += set.lengths[t], ++t) {
      if (set.activities[t] != a || set.lengths[t] < window) continue;
      const data::GaitWindow y = data::gait_windows(set.Y.middleRows(start, window), *d.skeleton)[0];
      const Eigen::MatrixXd rows = mean.middleRows(start, window);
      const data::GaitWindow f =
          data::gait_windows(heading ? mocap::pose59_from_heading_frame(rows, 0) : rows, *d.skeleton)[0];
      data_speed.add(y.speed_kmh), data_knee.add(y.knee_range_deg);
      model_speed.add(f.speed_kmh), model_knee.add(f.knee_range_deg);
      ++trials;
    }
    if (trials == 0) {
      std::printf("  %s reconstructed at the training points: no trial of >= %ld frames\n", a.c_str(), window);
      continue;
    }
    std::printf("  %s reconstructed at the training points (%ld trials): %.1f-%.1f km/h, knee range %.0f-%.0f deg "
                "(data %.1f-%.1f km/h, %.0f-%.0f deg)\n",
                a.c_str(), trials, model_speed.lo, model_speed.hi, model_knee.lo, model_knee.hi, data_speed.lo,
                data_speed.hi, data_knee.lo, data_knee.hi);
  }
  std::fflush(stdout);
}

data::SimulatedGait simulated_gait(model::LatentVariableModel& m, const infer::ModelSimulation& s,
                                   const data::Dataset& d, const std::vector<data::GaitProfile>& profiles) {
  data::SimulatedGait g;
  g.windows = data::gait_windows(s.poses, *d.skeleton);
  for (const auto& w : g.windows) g.labels.push_back(data::classify_gait(w, profiles));
  g.frames = s.poses.rows();
  Eigen::MatrixXd mean;
  Eigen::VectorXd train_var;
  m.predict(m.X(), mean, train_var);
  g.variance_ratio = s.variance.mean() / train_var.mean();
  return g;
}

bool print_gait(const std::string& name, const data::SimulatedGait& g, const std::vector<data::Criterion>& criteria) {
  std::printf("  %s gait per %ld-frame window (class: speed km/h, strides/s, stride m, knee range deg, flight):\n   ",
              name.c_str(), g.windows.empty() ? 0L : g.windows[0].frames);
  for (std::size_t i = 0; i < g.windows.size(); ++i) {
    const auto& w = g.windows[i];
    std::printf(" %s %.1f %.2f %.2f %.0f %.2f%s", g.labels[i].c_str(), w.speed_kmh, w.stride_hz, w.stride_m,
                w.knee_range_deg, w.flight_fraction, i + 1 < g.windows.size() ? " |" : "\n");
  }
  for (const auto& c : criteria) std::printf("    [%s] %s: %s\n", c.ok ? "ok" : "FAIL", c.name.c_str(), c.detail.c_str());
  std::fflush(stdout);
  return data::all_ok(criteria);
}

void write_simulation(const std::filesystem::path& path, const infer::ModelSimulation& s,
                      const std::vector<std::string>& nearest) {
  std::ofstream f(path);
  if (!f) throw Error(path.string() + ": cannot open for writing");
  f << "step";
  for (Index d = 0; d < s.X.cols(); ++d) f << ",x" << d;
  for (const auto& a : s.activities) f << ",w_" << a;
  f << ",variance,nearest\n";
  f.precision(8);
  for (Index t = 0; t < s.X.rows(); ++t) {
    f << t;
    for (Index d = 0; d < s.X.cols(); ++d) f << "," << s.X(t, d);
    const Index w = std::clamp<Index>(t - 1, 0, s.weights.rows() - 1);
    for (Index a = 0; a < s.weights.cols(); ++a) f << "," << s.weights(w, a);
    f << "," << s.variance[t] << "," << nearest[t] << "\n";
  }
}

}  // namespace tclvm::figures
