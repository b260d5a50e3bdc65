// The paper's Figs. 2-5: topologically constrained latent spaces and simulation.
//
//   figures --figure 2 --out DIR   the six models of Fig. 2 (LL-GPDM, with topology, with
//                                  topology and transitions; back-constrained GPDM with an RBF
//                                  mapping, with periodic topology, with transitions) on 2 walks
//                                  + 2 runs: DIR/fig2_<kind>.csv (latent points, contacts) and
//                                  .tclvm model files; plot with experiments/plot_latent.py
//   figures --figure 3 --out DIR   the hybrid model (LLE for the style, periodic back-
//                                  constraints with transitions for the content) on more trials,
//                                  its log predictive variance over the topology plane, and
//                                  the simulations of Figs. 4 (run -> walk) and 5 (run styles):
//                                  CSVs, fig4.bvh, fig5.bvh and the model file
//
// Data: --data DIR (CMU subject 35: trials 01, 02 walks and 17, 18 runs for Fig. 2; walks
// 01-09 and runs 17-26 for Fig. 3) or TCLVM_DATA, else the embedded generated gait.
// Every trial is cut to --cycles gait cycles from its first right heel strike.
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "compute/make_backend.h"
#include "data/cmu35.h"
#include "data/data_source.h"
#include "data/gait_cycles.h"
#include "data/generated.h"
#include "data/normalisation.h"
#include "data/simulated_motion.h"
#include "infer/model_simulation.h"
#include "mocap/bvh.h"
#include "model/model_builder.h"
#include "optimise/train.h"
#include "synth/gait.h"
#include "util/error.h"

namespace po = boost::program_options;
using namespace tclvm;
using Eigen::Index;

namespace {

struct Options {
  int figure = 0;
  std::string data, out, device;
  long iterations = 300;
  int cycles = 2;
  long steps = 200;
  long transition_start = 30, transition_length = 60;
  unsigned seed = 5;
};

data::Dataset load_data(const Options& o, bool large, std::string& source) {
  const auto dir = data::resolve_cmu35_dir(o.data.empty() ? std::nullopt : std::optional<std::string>(o.data));
  if (dir) {
    std::vector<int> trials = large ? std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26}
                                    : std::vector<int>{1, 2, 17, 18};
    source = "CMU subject 35 (" + dir->string() + "), " + std::to_string(trials.size()) + " trials";
    data::Dataset d = data::load_cmu35(*dir, trials, true);
    d.skeleton = data::read_cmu35_skeleton(*dir);
    return d;
  }
  synth::GaitOptions g;
  if (large) {
    g.walk_trials = 6;
    g.run_trials = 6;
  }
  data::Dataset all = data::dataset_from_gait(synth::generate_gait(g));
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

model::GaitKnowledge knowledge(const data::GaitCycleSet& set) {
  model::GaitKnowledge k;
  k.phase = set.phase;
  k.transitions = {std::vector<Index>(set.right_contacts.begin(), set.right_contacts.end()),
                   std::vector<Index>(set.left_contacts.begin(), set.left_contacts.end())};
  return k;
}

struct Trained {
  std::unique_ptr<model::LatentVariableModel> model;
  double seconds = 0;
  optimise::Summary summary;
};

Trained train(compute::Backend& backend, const std::string& kind, const data::GaitCycleSet& set, const Options& o) {
  const auto norm = data::Normalisation::fit(set.Y);
  std::vector<Index> lengths(set.lengths.begin(), set.lengths.end());
  const auto seqs = model::make_sequences(lengths, set.activities);
  const model::ModelSpec spec = model::ModelSpec::paper_figure(kind);
  Trained t;
  t.model = model::build_model(backend, spec, norm.apply(set.Y),
                               model::Normalisation{norm.bias.transpose(), norm.scale.transpose()}, seqs,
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

void write_latent(const std::filesystem::path& path, const model::LatentVariableModel& m, const data::GaitCycleSet& set) {
  std::ofstream f(path);
  if (!f) throw Error(path.string() + ": cannot open for writing");
  f << "row,trial,activity,x0,x1,x2,phase,right_contact,left_contact\n";
  f.precision(8);
  const auto has = [](const std::vector<long>& v, long r) { return std::find(v.begin(), v.end(), r) != v.end(); };
  for (Index r = 0; r < m.X().rows(); ++r) {
    const long tr = set.trial_of_row[r];
    f << r << "," << set.names[tr] << "," << set.activities[tr];
    for (Index d = 0; d < 3; ++d) f << "," << (d < m.X().cols() ? m.X()(r, d) : 0.0);
    f << "," << set.phase[r] << "," << has(set.right_contacts, r) << "," << has(set.left_contacts, r) << "\n";
  }
}

// Activity of the training point nearest to each simulated point.
std::vector<std::string> nearest_activity(const Eigen::MatrixXd& Xtrain, const data::GaitCycleSet& set,
                                          const Eigen::MatrixXd& S) {
  std::vector<std::string> a(S.rows());
  for (Index t = 0; t < S.rows(); ++t) {
    Index best = 0;
    (Xtrain.rowwise() - S.row(t)).rowwise().squaredNorm().minCoeff(&best);
    a[t] = set.activities[set.trial_of_row[best]];
  }
  return a;
}

void write_simulation(const std::filesystem::path& path, const infer::ModelSimulation& s,
                      const std::vector<std::string>& nearest) {
  std::ofstream f(path);
  if (!f) throw Error(path.string() + ": cannot open for writing");
  f << "step,x0,x1,x2";
  for (const auto& a : s.activities) f << ",w_" << a;
  f << ",variance,nearest\n";
  f.precision(8);
  for (Index t = 0; t < s.X.rows(); ++t) {
    f << t;
    for (Index d = 0; d < 3; ++d) f << "," << s.X(t, d);
    const Index w = std::clamp<Index>(t - 1, 0, s.weights.rows() - 1);
    for (Index a = 0; a < s.weights.cols(); ++a) f << "," << s.weights(w, a);
    f << "," << s.variance[t] << "," << nearest[t] << "\n";
  }
}

int figure2(compute::Backend& backend, const Options& o) {
  std::string source;
  const data::Dataset d = load_data(o, false, source);
  const data::GaitCycleSet set = data::gait_cycles(d, o.cycles);
  std::printf("Fig. 2: %s, %ld frames (%d cycle(s) per trial), %zu right and %zu left contacts, %ld iterations\n",
              source.c_str(), static_cast<long>(set.Y.rows()), o.cycles, set.right_contacts.size(),
              set.left_contacts.size(), o.iterations);
  const std::vector<std::pair<std::string, std::string>> panels = {
      {"a", "ll"}, {"b", "ll-topology"}, {"c", "ll-topology-transitions"},
      {"d", "bc-rbf"}, {"e", "bc-topology"}, {"f", "bc-topology-transitions"}};
  for (const auto& [panel, kind] : panels) {
    Trained t = train(backend, kind, set, o);
    write_latent(std::filesystem::path(o.out) / ("fig2" + panel + "_" + kind + ".csv"), *t.model, set);
    t.model->save((std::filesystem::path(o.out) / ("fig2" + panel + "_" + kind + ".tclvm")).string());
  }
  std::printf("wrote %s/fig2{a..f}_*.csv and .tclvm\n", o.out.c_str());
  return 0;
}

int figure3(compute::Backend& backend, const Options& o) {
  std::string source;
  const data::Dataset d = load_data(o, true, source);
  const data::GaitCycleSet set = data::gait_cycles(d, o.cycles);
  std::printf("Fig. 3: %s, %ld frames (%d cycle(s) per trial), %ld iterations\n", source.c_str(),
              static_cast<long>(set.Y.rows()), o.cycles, o.iterations);
  Trained t = train(backend, "hybrid", set, o);
  model::LatentVariableModel& m = *t.model;
  {
    auto& dyn = infer::model_dynamics(m);
    const auto names = dyn.param_names();
    const Eigen::VectorXd p = dyn.params();
    std::printf("  dynamics (log) parameters:");
    for (std::size_t i = 0; i < names.size(); ++i) std::printf(" %s=%.3g", names[i].c_str(), p[i]);
    std::printf("\n");
  }
  const std::filesystem::path out(o.out);
  write_latent(out / "fig3_latent.csv", m, set);
  m.save((out / "fig3_hybrid.tclvm").string());

  // (a) log predictive variance over the first two dimensions (style and the cos
  // coordinate of the cylinder) at x3 = 0, the cylinder's axial plane: the training
  // surface crosses it in two bands where poses are reconstructed with high certainty.
  const Eigen::MatrixXd& X = m.X();
  const int G = 70;
  Eigen::MatrixXd grid(G * G, 3);
  const double lo0 = X.col(0).minCoeff(), hi0 = X.col(0).maxCoeff(), lo1 = X.col(1).minCoeff(), hi1 = X.col(1).maxCoeff();
  const double m0 = 0.25 * (hi0 - lo0), m1 = 0.25 * (hi1 - lo1), x2 = 0.5 * (X.col(2).minCoeff() + X.col(2).maxCoeff());
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j)
      grid.row(i * G + j) << lo0 - m0 + (hi0 - lo0 + 2 * m0) * i / (G - 1), lo1 - m1 + (hi1 - lo1 + 2 * m1) * j / (G - 1),
          x2;
  Eigen::MatrixXd mean;
  Eigen::VectorXd var;
  m.predict(grid, mean, var);
  {
    std::ofstream f(out / "fig3_variance.csv");
    f << "x0,x1,x2,log_variance\n";
    f.precision(8);
    for (Index r = 0; r < grid.rows(); ++r)
      f << grid(r, 0) << "," << grid(r, 1) << "," << grid(r, 2) << "," << std::log(std::max(var[r], 1e-300)) << "\n";
  }

  // Figs. 4-5: start points among the run frames, nearest to and farthest from the walks.
  std::vector<Index> walk_rows, run_rows;
  for (Index r = 0; r < X.rows(); ++r) (set.activities[set.trial_of_row[r]] == "walk" ? walk_rows : run_rows).push_back(r);
  if (walk_rows.empty() || run_rows.empty()) throw Error("Figs. 4-5 need walks and runs in the training set");
  Index near = run_rows[0], far = run_rows[0];
  double dnear = 1e300, dfar = -1;
  // Fig. 5 starts at the first frame of the run trial farthest from the walks (a start
  // inside a training cycle, whose successors the run dynamics has seen).
  for (Index r : run_rows) {
    double dmin = 1e300;
    for (Index w : walk_rows) dmin = std::min(dmin, (X.row(r) - X.row(w)).squaredNorm());
    if (dmin < dnear) dnear = dmin, near = r;
    const bool first_frame = r == 0 || set.trial_of_row[r - 1] != set.trial_of_row[r];
    if (first_frame && dmin > dfar) dfar = dmin, far = r;
  }
  const std::optional<mocap::Skeleton> skel = d.skeleton;
  const auto simulate = [&](const std::string& name, const std::string& to, Index x0row, bool sample) {
    infer::ModelSimulationOptions so;
    so.from = "run";
    so.to = to;
    so.steps = o.steps;
    so.transition_start = o.transition_start;
    so.transition_length = o.transition_length;
    so.sample = sample;
    so.noise = "process";
    so.seed = o.seed;
    so.x0 = Eigen::RowVectorXd(X.row(x0row));
    const infer::ModelSimulation s = infer::simulate_model(m, so);
    const auto nearest = nearest_activity(X, set, s.X);
    write_simulation(out / (name + "_latent.csv"), s, nearest);
    mocap::write_bvh(out / (name + ".bvh"), data::bvh_from_poses(s.poses, {}, 30.0, skel));
    const Index tail = std::min<Index>(40, s.X.rows());
    long walk_tail = 0;
    for (Index k = s.X.rows() - tail; k < s.X.rows(); ++k) walk_tail += nearest[k] == "walk";
    std::printf("  %s: run -> %s from training row %ld (%s), %ld steps%s: last %ld points nearest to walk frames: %ld\n",
                name.c_str(), to.c_str(), static_cast<long>(x0row), set.names[set.trial_of_row[x0row]].c_str(),
                o.steps, sample ? " sampled" : " mean", static_cast<long>(tail), walk_tail);
  };
  simulate("fig4", "walk", near, false);
  simulate("fig5", "run", far, true);
  std::printf("wrote %s/fig3_{latent,variance}.csv, fig4/fig5 _latent.csv and .bvh, fig3_hybrid.tclvm\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description opts("figures --figure 2|3 --out DIR: the paper's Figs. 2-5 (latent spaces, simulation)");
  opts.add_options()("help,h", "this help")
      ("figure", po::value(&o.figure), "2 (six models on 2 walks + 2 runs) or 3 (hybrid model and the "
                                       "simulations of Figs. 4-5), required")
      ("out", po::value(&o.out), "folder for the CSVs, models and BVHs (created), required")
      ("data", po::value(&o.data), "CMU subject-35 folder (else $TCLVM_DATA, else the generated gait)")
      ("iterations", po::value(&o.iterations)->default_value(300), "L-BFGS iterations per model")
      ("cycles", po::value(&o.cycles)->default_value(2), "gait cycles kept per trial (0: whole trials)")
      ("steps", po::value(&o.steps)->default_value(200), "Figs. 4-5: simulated steps")
      ("transition-start", po::value(&o.transition_start)->default_value(30), "Fig. 4: step the run -> walk ramp starts")
      ("transition-length", po::value(&o.transition_length)->default_value(60), "Fig. 4: steps of the ramp")
      ("seed", po::value(&o.seed)->default_value(5), "Fig. 5: sampling seed")
      ("device", po::value(&o.device), "cpu | opencl | opencl:PLATFORM:DEVICE (default $TCLVM_DEVICE, else cpu)");
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(opts).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (o.figure != 2 && o.figure != 3) throw Error("--figure " + std::to_string(o.figure) + " (accepted: 2, 3)");
    if (o.out.empty()) throw Error("--out is required (the folder to write to)");
    if (o.iterations < 1) throw Error("--iterations must be >= 1");
    if (o.steps < 1) throw Error("--steps must be >= 1");
    std::filesystem::create_directories(o.out);
    auto backend = compute::make_backend(o.device);
    return o.figure == 2 ? figure2(*backend, o) : figure3(*backend, o);
  } catch (const po::error& e) {
    std::fprintf(stderr, "figures: error: %s (accepted options: see figures --help)\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "figures: error: %s\n", e.what());
    return 1;
  }
}
