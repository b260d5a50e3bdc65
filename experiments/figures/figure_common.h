#pragma once
// What the figures driver's Figs. 1-5 share: their training data, a trained model, the
// CSVs the plot script reads, and the printed measures of a latent space and of a
// simulation's gait.
#include <Eigen/Dense>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "compute/backend.h"
#include "data/dataset.h"
#include "data/gait_criteria.h"
#include "data/gait_cycles.h"
#include "infer/model_simulation.h"
#include "model/latent_variable_model.h"
#include "optimise/train.h"

namespace tclvm::figures {

struct Options {
  int figure = 0;
  std::string data, out, device;  // device: make_backend's spec ("" = $TCLVM_DEVICE, else cpu)
  std::string model;              // Fig. 3: a trained hybrid model to load instead of training
  long iterations = 300;
  int cycles = -1;  // -1: the figure's own (Fig. 2: 4 per trial, Figs. 1 and 3: 1)
  long steps = 200;
  long transition_start = 30, transition_length = 20;
  unsigned seed = 5;
  std::vector<int> seeds;  // Fig. 5: further sampling seeds to count its criteria over (--seeds)
  int subjects = 1;  // Figs. 1 and 3: people in the training set (load_data)
  std::string style;  // the hybrid's style features, comma-separated ("pose", "gait-style,pose";
                      // "": style_features' default)
  std::string pose_frame;  // "world", "heading" or "" (pose_frame_of's default)
};

// --pose-frame, else world for one subject and heading for several: their trials go
// different ways (generated subjects: -73 to +71 degrees), and in the protocol's world-frame
// vector a mapping that puts two trials' like frames at one latent point predicts the mean
// of their steps, shorter than either (README: walks reconstructed at 0.7 of their speed).
model::PoseFrame pose_frame_of(const Options& o);

// The features of the hybrid model's style priors, one latent dimension each: dimension 1
// takes the first, dimensions 4, 5, ... the others (2 and 3 are the phase's). --style, else
// the poses for one subject; for several, the gait style (cadence and phase,
// model::Features::GaitStyle), where the poses tell people apart rather than walks from runs,
// then the poses again on a fourth dimension (README: with one style coordinate the sampled
// runs of several people stopped or lost their flight phase).
std::vector<model::Features> style_features(const Options& o);
// The features --style names (the first checked against the accepted ones): an Error naming
// the flag otherwise.
std::vector<model::Features> parse_style(const std::string& style);
// The hybrid's latent dimensions: the phase's two and one per style prior.
Eigen::Index hybrid_latent_dim(const Options& o);

// large: Figs. 1 and 3 (CMU walks 01-09, runs 17-26; 6 + 6 generated trials), else Fig. 2
// (CMU 01, 02, 17, 18; 2 + 2 generated). `source` says which.
// With o.subjects > 1 (Figs. 1 and 3): o.subjects people, CMU-35 (6 walks + 6 runs) and
// generated subjects 2.. when --data is given, else generated subjects 1..; max(2, 6 / K)
// walks and runs per generated subject.
data::Dataset load_data(const Options& o, bool large, std::string& source);

// Who performed a trial, from its name: "cmu35", "s1", "s2", ...
std::string subject_of(const std::string& trial);

// Per subject (when the set has several): roughness, phase misalignment to the first
// subject's cycles, and the walks' and runs' mean style coordinate, so that one cylinder
// holding every subject's walks at one end and runs at the other shows as numbers.
void print_subject_measures(const Eigen::MatrixXd& X, const data::GaitCycleSet& set);

struct Trained {
  std::unique_ptr<model::LatentVariableModel> model;
  double seconds = 0;
  optimise::Summary summary;
};

// Trains ModelSpec::paper_figure(kind) on the cut cycles, printing one progress line.
// Trains on set's rows in pose_frame_of(o) (from d's trials, the set's source, for the heading frame).
Trained train(compute::Backend& backend, const std::string& kind, const data::GaitCycleSet& set,
              const data::Dataset& d, const Options& o);

void write_latent(const std::filesystem::path& path, const model::LatentVariableModel& m,
                  const data::GaitCycleSet& set);

// Activity per row of the cut cycles.
std::vector<std::string> row_activities(const data::GaitCycleSet& set);

// Prints, for one model: per-trial roughness (median over trials, and its range), the
// walk-run gap, the same-foot contact gaps and the phase misalignment.
void print_latent_measures(const std::string& kind, const Eigen::MatrixXd& X, const data::GaitCycleSet& set);

// Per activity, how the style dimension (the first) holds its trials apart and whether it
// orders them by speed (data::style_order against each trial's mean window speed).
void print_style_order(const Eigen::MatrixXd& X, const data::GaitCycleSet& set, const data::Dataset& d);

// Per activity, the gait of the mapping's mean pose at the training points against the
// data's own (first 30-frame window of each trial long enough): what the model reproduces
// of its training gait, and so the best a simulation on the data can move like.
void print_reconstructed_gait(model::LatentVariableModel& m, const data::GaitCycleSet& set, const data::Dataset& d);

// Gait windows of a simulation, their classes and the variance ratio to the training points.
data::SimulatedGait simulated_gait(model::LatentVariableModel& m, const infer::ModelSimulation& s,
                                   const data::Dataset& d, const std::vector<data::GaitProfile>& profiles);

// One line per window (class and measures) and one per criterion; returns whether all hold.
bool print_gait(const std::string& name, const data::SimulatedGait& g, const std::vector<data::Criterion>& criteria);

void write_simulation(const std::filesystem::path& path, const infer::ModelSimulation& s,
                      const std::vector<std::string>& nearest);

}  // namespace tclvm::figures
