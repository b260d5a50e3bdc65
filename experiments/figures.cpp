// The paper's Figs. 1-5: latent spaces of walks and runs, and simulation.
//
//   figures --figure 1 --out DIR   the plain GPDM and the back-constrained GPDM (RBF mapping)
//                                  on 9 walks + 10 runs, against the Fig. 3 hybrid model on the
//                                  same data: DIR/fig1<a|b|ref>_<kind>.csv and their measures
//                                  (why Fig. 1's models are not useful) and the run -> walk
//                                  simulation of each, judged by its gait
//   figures --figure 2 --out DIR   the six models of Fig. 2 (LL-GPDM, with topology, with
//                                  topology and transitions; back-constrained GPDM with an RBF
//                                  mapping, with periodic topology, with transitions) on 2 walks
//                                  + 2 runs: DIR/fig2<panel>_<kind>.csv and .tclvm, smoothness
//                                  and transition measures per model
//   figures --figure 3 --out DIR   the hybrid model (LLE for the style, periodic back-
//                                  constraints with transitions for the content) on more trials,
//                                  its log predictive variance over the topology plane, and
//                                  the simulations of Figs. 4 (run -> walk) and 5 (run styles)
//                                  with their gait per 30-frame window against the paper's
//                                  claims: CSVs, fig4.bvh, fig5.bvh and the model file;
//                                  --seeds 1-8 samples Fig. 5 again at each seed and counts
//                                  where its criteria hold
//
// Data: --data DIR (CMU subject 35: trials 01, 02 walks and 17, 18 runs for Fig. 2; walks
// 01-09 and runs 17-26 for Figs. 1 and 3) or TCLVM_DATA, else the embedded generated gait.
// Every trial is cut to --cycles gait cycles from its first right heel strike (default: 4
// for Fig. 2, as the paper; 1 for Figs. 1 and 3, "approximately one gait cycle" each).
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "common/driver.h"
#include "compute/make_backend.h"
#include "data/simulated_motion.h"
#include "figures/figure_common.h"
#include "mocap/bvh.h"
#include "util/error.h"
#include "util/flag_range.h"
#include "util/safe_file.h"
#include "util/lists.h"

namespace po = boost::program_options;
using namespace tclvm;
using namespace tclvm::figures;
using Eigen::Index;

namespace {

int cycles_of(const Options& o) { return o.cycles >= 0 ? o.cycles : o.figure == 2 ? 4 : 1; }

// The figure's training data (load_data: the large set for Figs. 1 and 3), where it came
// from, and its gait cycles, said in the figure's first line.
struct FigureData {
  data::Dataset d;
  data::GaitCycleSet set;
};
FigureData figure_data(const Options& o) {
  FigureData f;
  std::string source;
  f.d = load_data(o, o.figure != 2, source);
  f.set = data::gait_cycles(f.d, cycles_of(o));
  std::printf("Fig. %d: %s, %ld frames (%d cycle(s) per trial)", o.figure, source.c_str(),
              static_cast<long>(f.set.Y.rows()), cycles_of(o));
  if (o.figure == 2)
    std::printf(", %zu right and %zu left contacts", f.set.right_contacts.size(), f.set.left_contacts.size());
  std::printf(", %ld iterations\n", o.iterations);
  return f;
}

// plot_latent.py on the figure's CSVs in --out, making `png` there; the figure's exit code.
int plot_figure(const std::string& figure, const Options& o, const std::string& png) {
  experiments::run_plot_script("plot_latent.py", {figure, o.out}, std::filesystem::path(o.out) / png);
  return 0;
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

// Section 7's start points: a run frame "not far from walking poses" (Fig. 4) and the first
// frame of the run trial farthest from the walks (Fig. 5: a start inside a training cycle,
// whose successors the run dynamics has seen).
struct Starts {
  Index near = 0, far = 0;
};
Starts start_points(const Eigen::MatrixXd& X, const data::GaitCycleSet& set) {
  std::vector<Index> walk_rows, run_rows;
  for (Index r = 0; r < X.rows(); ++r) (set.activities[set.trial_of_row[r]] == "walk" ? walk_rows : run_rows).push_back(r);
  if (walk_rows.empty() || run_rows.empty()) throw Error("Figs. 4-5 need walks and runs in the training set");
  Starts s{run_rows[0], run_rows[0]};
  double dnear = 1e300, dfar = -1;
  for (Index r : run_rows) {
    double dmin = 1e300;
    for (Index w : walk_rows) dmin = std::min(dmin, (X.row(r) - X.row(w)).squaredNorm());
    if (dmin < dnear) dnear = dmin, s.near = r;
    const bool first_frame = r == 0 || set.trial_of_row[r - 1] != set.trial_of_row[r];
    if (first_frame && dmin > dfar) dfar = dmin, s.far = r;
  }
  return s;
}

// The simulation of Figs. 4-5 (and Fig. 1's): run -> `to` from training row x0row, sampled
// at `seed` or the mixture's mean.
infer::ModelSimulation run_simulation(model::LatentVariableModel& m, const Options& o, const std::string& to,
                                      Index x0row, bool sample, unsigned seed) {
  infer::ModelSimulationOptions so;
  so.from = "run";
  so.to = to;
  so.steps = o.steps;
  so.transition_start = o.transition_start;
  so.transition_length = o.transition_length;
  so.sample = sample;
  so.noise = "free";  // the style dimension wanders, the phase dimensions follow the mean
  so.seed = seed;
  so.x0 = Eigen::RowVectorXd(m.X().row(x0row));
  return infer::simulate_model(m, so);
}

// Simulates run -> `to` from training row x0row, writes NAME_latent.csv and NAME.bvh, prints
// its gait and the criteria of the figure; returns whether they hold.
bool simulate(model::LatentVariableModel& m, const data::GaitCycleSet& set, const data::Dataset& d,
              const std::vector<data::GaitProfile>& profiles, const Options& o, const std::string& name,
              const std::string& to, Index x0row, bool sample) {
  const infer::ModelSimulation s = run_simulation(m, o, to, x0row, sample, o.seed);
  const std::filesystem::path out(o.out);
  write_simulation(out / (name + "_latent.csv"), s, nearest_activity(m.X(), set, s.X));
  mocap::write_bvh(out / (name + ".bvh"), data::bvh_from_poses(s.poses, {}, 30.0, d.skeleton));
  std::printf("  %s: run -> %s from training row %ld (%s), %ld steps%s\n", name.c_str(), to.c_str(),
              static_cast<long>(x0row), set.names[set.trial_of_row[x0row]].c_str(), o.steps,
              sample ? " sampled" : " mean");
  const data::SimulatedGait g = simulated_gait(m, s, d, profiles);
  return print_gait(name, g, to == "walk" ? data::run_to_walk_criteria(g, profiles) : data::running_styles_criteria(g));
}

// --seeds: Fig. 5 sampled again from the same start at each seed (no files), one line a
// seed with its criteria, then at how many all of them held. A sampled run is a draw: one
// seed's pass or failure says little of what the model does, the count over several does.
void fig5_at_seeds(model::LatentVariableModel& m, const data::Dataset& d, const std::vector<data::GaitProfile>& profiles,
                   const Options& o, Index x0row) {
  std::vector<std::string> held;
  for (const int seed : o.seeds) {
    const infer::ModelSimulation s = run_simulation(m, o, "run", x0row, true, static_cast<unsigned>(seed));
    const std::vector<data::Criterion> c = data::running_styles_criteria(simulated_gait(m, s, d, profiles));
    std::string line;
    for (const auto& k : c) line += std::string(line.empty() ? "" : "; ") + (k.ok ? "" : "FAIL ") + k.detail;
    const bool ok = data::all_ok(c);
    std::printf("  fig5 seed %d: %s  (%s)\n", seed, ok ? "hold" : "FAIL", line.c_str());
    if (ok) held.push_back(std::to_string(seed));
  }
  std::printf("Fig. 5 sampled at %zu seeds: every criterion held at %zu%s%s%s\n", o.seeds.size(), held.size(),
              held.empty() ? "" : " (seeds ", join(held).c_str(), held.empty() ? "" : ")");
}

void print_profiles(const std::vector<data::GaitProfile>& profiles) {
  for (const auto& p : profiles) {
    double lo = 1e300, hi = -1e300;
    for (const auto& w : p.training) lo = std::min(lo, w.speed_kmh), hi = std::max(hi, w.speed_kmh);
    std::printf("  training %-4s %3ld windows: %.1f km/h (%.1f-%.1f, %.0f %% of the mean), %.2f strides/s, stride %.2f m, "
                "knee range %.0f deg, flight %.2f\n",
                p.activity.c_str(), p.windows, p.mean.speed_kmh, lo, hi, 100 * (hi - lo) / p.mean.speed_kmh,
                p.mean.stride_hz, p.mean.stride_m, p.mean.knee_range_deg, p.mean.flight_fraction);
  }
}

int figure1(compute::Backend& backend, const Options& o) {
  const auto [d, set] = figure_data(o);
  const auto profiles = data::dataset_gait_profiles(d);
  print_profiles(profiles);
  // (a) and (b) as the paper; "ref": the Fig. 3 hybrid model on the same data, for contrast.
  const std::vector<std::pair<std::string, std::string>> panels = {{"a", "gpdm"}, {"b", "bc-rbf"}, {"ref", "hybrid"}};
  for (const auto& [panel, kind] : panels) {
    Trained t = train(backend, kind, set, d, o);
    write_latent(std::filesystem::path(o.out) / ("fig1" + panel + "_" + kind + ".csv"), *t.model, set);
    print_latent_measures(kind, t.model->X(), set);
    simulate(*t.model, set, d, profiles, o, "fig1" + panel + "_sim", "walk", start_points(t.model->X(), set).near, false);
  }
  std::printf("wrote %s/fig1{a,b,ref}_*.csv, fig1*_sim_latent.csv and .bvh\n", o.out.c_str());
  return plot_figure("fig1", o, "fig1.png");
}

int figure2(compute::Backend& backend, const Options& o) {
  const auto [d, set] = figure_data(o);
  const std::vector<std::pair<std::string, std::string>> panels = {
      {"a", "ll"}, {"b", "ll-topology"}, {"c", "ll-topology-transitions"},
      {"d", "bc-rbf"}, {"e", "bc-topology"}, {"f", "bc-topology-transitions"}};
  std::vector<std::pair<std::string, Eigen::MatrixXd>> latents;
  for (const auto& [panel, kind] : panels) {
    Trained t = train(backend, kind, set, d, o);
    write_latent(std::filesystem::path(o.out) / ("fig2" + panel + "_" + kind + ".csv"), *t.model, set);
    t.model->save((std::filesystem::path(o.out) / ("fig2" + panel + "_" + kind + ".tclvm")).string());
    latents.emplace_back(kind, t.model->X());
  }
  std::printf("measures (roughness: median |d2x| / median |dx| per trial, a clean cycle 0.2-0.3; gaps over the "
              "latent spread):\n");
  for (const auto& [kind, X] : latents) print_latent_measures(kind, X, set);
  std::printf("wrote %s/fig2{a..f}_*.csv and .tclvm\n", o.out.c_str());
  return plot_figure("fig2", o, "fig2.png");
}

int figure3(compute::Backend& backend, const Options& o) {
  const auto [d, set] = figure_data(o);
  const auto profiles = data::dataset_gait_profiles(d);
  print_profiles(profiles);
  // --model: a hybrid model trained by an earlier run on the same data (its fig3_hybrid.tclvm),
  // so that the simulations can be re-run without training again.
  std::unique_ptr<model::LatentVariableModel> loaded;
  if (!o.model.empty()) {
    loaded = model::LatentVariableModel::load(backend, o.model);
    const Index q = hybrid_latent_dim(o);
    if (loaded->X().rows() != set.Y.rows() || loaded->X().cols() != q)
      throw Error("--model " + o.model + ": " + std::to_string(loaded->X().rows()) + " x " +
                  std::to_string(loaded->X().cols()) + " latent points, but Fig. 3's training set has " +
                  std::to_string(set.Y.rows()) + " frames in " + std::to_string(q) +
                  " dimensions (train it on the same --data, --cycles, --subjects and --style)");
    std::printf("  hybrid                   loaded from %s\n", o.model.c_str());
  } else {
    loaded = train(backend, "hybrid", set, d, o).model;
  }
  model::LatentVariableModel& m = *loaded;
  print_latent_measures("hybrid", m.X(), set);
  print_style_order(m.X(), set, d);
  print_reconstructed_gait(m, set, d);
  print_subject_measures(m.X(), set);
  const std::filesystem::path out(o.out);
  write_latent(out / "fig3_latent.csv", m, set);
  m.save((out / "fig3_hybrid.tclvm").string());

  // (a) log predictive variance over the first two dimensions (style and the cos
  // coordinate of the cylinder) at x3 = 0, the cylinder's axial plane: the training
  // surface crosses it in two bands where poses are reconstructed with high certainty.
  // Further style dimensions (several subjects) stay at their mean.
  const Eigen::MatrixXd& X = m.X();
  const int G = 70;
  Eigen::MatrixXd grid(G * G, X.cols());
  for (Index c = 3; c < X.cols(); ++c) grid.col(c).setConstant(X.col(c).mean());
  const double lo0 = X.col(0).minCoeff(), hi0 = X.col(0).maxCoeff(), lo1 = X.col(1).minCoeff(), hi1 = X.col(1).maxCoeff();
  const double m0 = 0.25 * (hi0 - lo0), m1 = 0.25 * (hi1 - lo1), x2 = 0.5 * (X.col(2).minCoeff() + X.col(2).maxCoeff());
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j)
      grid.row(i * G + j).head(3) << lo0 - m0 + (hi0 - lo0 + 2 * m0) * i / (G - 1), lo1 - m1 + (hi1 - lo1 + 2 * m1) * j / (G - 1),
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
  const Starts s = start_points(X, set);
  const bool fig4 = simulate(m, set, d, profiles, o, "fig4", "walk", s.near, false);
  const bool fig5 = simulate(m, set, d, profiles, o, "fig5", "run", s.far, true);
  std::printf("Fig. 4 criteria %s, Fig. 5 criteria %s\n", fig4 ? "hold" : "FAIL", fig5 ? "hold" : "FAIL");
  if (!o.seeds.empty()) fig5_at_seeds(m, d, profiles, o, s.far);
  std::printf("wrote %s/fig3_{latent,variance}.csv, fig4/fig5 _latent.csv and .bvh, fig3_hybrid.tclvm\n", o.out.c_str());
  return plot_figure("fig3", o, "fig3b.png");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string seeds;
  long long seed = 5;  // into o.seed once checked: the parser wraps -3 into an unsigned
  po::options_description opts("figures --figure 1|2|3 --out DIR: the paper's Figs. 1-5 (latent spaces, simulation)");
  opts.add_options()("help,h", "this help")
      ("figure", po::value(&o.figure), "1 (GPDM and back-constrained GPDM on 9 walks + 10 runs), 2 (six models on "
                                       "2 walks + 2 runs) or 3 (hybrid model and the simulations of Figs. 4-5), required")
      ("out", po::value(&o.out), "folder for the CSVs, models and BVHs (created), required")
      ("data", po::value(&o.data), "CMU subject-35 folder (else $TCLVM_DATA, else the generated gait)")
      ("iterations", po::value(&o.iterations)->default_value(300), "L-BFGS iterations per model")
      ("model", po::value(&o.model), "Fig. 3: simulate from this fig3_hybrid.tclvm (trained on the same data) instead of training")
      ("cycles", po::value(&o.cycles)->default_value(-1),
       "gait cycles kept per trial (0: whole trials; default: 4 for Fig. 2, 1 for Figs. 1 and 3)")
      ("steps", po::value(&o.steps)->default_value(200), "Figs. 4-5: simulated steps")
      ("transition-start", po::value(&o.transition_start)->default_value(30), "Fig. 4: step the run -> walk ramp starts")
      ("transition-length", po::value(&o.transition_length)->default_value(20),
       "Fig. 4: steps of the ramp (about a run stride: a longer blend of the two cycles freezes the legs)")
      ("seed", po::value(&seed)->default_value(5), "Fig. 5: sampling seed")
      ("seeds", po::value(&seeds),
       "Fig. 5: also sample it at each of these seeds (comma-separated, ranges A-B: 1-8) and count where its "
       "criteria hold")
      ("subjects", po::value(&o.subjects)->default_value(1),
       "Figs. 1 and 3: people in the training set (> 1: CMU-35 with --data, plus generated subjects)")
      ("style", po::value(&o.style),
       "Figs. 1 and 3: the hybrid's style features, pose, gait-style (cadence and phase) or gait-speed (cadence, "
       "speed and phase), one latent "
       "dimension each: a comma-separated list puts the second on a fourth dimension (default: pose for one "
       "subject, gait-style,pose for several)")
      ("pose-frame", po::value(&o.pose_frame),
       "the poses the models learn: world (the protocol's vector as captured) or heading (the root's step and "
       "turn in the body's heading frame, so trials going different ways share their steps; default: world for "
       "one subject, heading for several)")
      ("device", po::value(&o.device), compute::kDeviceFlagHelp);
  try {
    po::variables_map vm;
    po::store(po::command_line_parser(argc, argv).options(opts).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts << "\n";
      return 0;
    }
    if (!vm.count("figure")) throw Error("--figure is required (1, 2 or 3)");
    if (o.figure < 1 || o.figure > 3) throw Error("--figure " + std::to_string(o.figure) + " (accepted: 1, 2, 3)");
    o.seed = seed_from_flag(seed);
    // Checked here, not by the simulation after training (its message named no flag).
    if (o.transition_start < 0) throw Error("--transition-start " + std::to_string(o.transition_start) + ": must be >= 0");
    if (o.transition_length < 0)
      throw Error("--transition-length " + std::to_string(o.transition_length) + ": must be >= 0");
    if (o.out.empty()) throw Error("--out is required (the folder to write to)");
    if (o.iterations < 1) throw Error("--iterations must be >= 1");
    if (!o.model.empty() && o.figure != 3) throw Error("--model is for --figure 3 (its hybrid model)");
    if (o.steps < 1) throw Error("--steps must be >= 1");
    if (vm.count("seeds")) {
      if (o.figure != 3) throw Error("--seeds is for --figure 3 (Fig. 5's sampled run)");
      o.seeds = experiments::parse_int_list("seeds", seeds, 0, 1 << 30);
    }
    if (o.cycles < -1) throw Error("--cycles must be >= 0");
    if (o.subjects < 1 || o.subjects > 20) throw Error("--subjects " + std::to_string(o.subjects) + " (accepted: 1-20)");
    if (o.subjects > 1 && o.figure == 2) throw Error("--subjects is for --figure 1 and 3 (Fig. 2 is one subject's 4 trials)");
    if (!o.style.empty()) parse_style(o.style);
    if (!o.pose_frame.empty()) model::parse_pose_frame(o.pose_frame, "--pose-frame");
    create_output_folder(o.out, "--out");
    auto backend = compute::make_backend(o.device);
    return o.figure == 1 ? figure1(*backend, o) : o.figure == 2 ? figure2(*backend, o) : figure3(*backend, o);
  } catch (const po::error& e) {
    std::fprintf(stderr, "figures: error: %s (accepted options: see figures --help)\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "figures: error: %s\n", e.what());
    return 1;
  }
}
