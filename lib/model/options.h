#pragma once
// The model's choices as types, each with the one parser that turns the text of a flag, a
// Python keyword or a model-file record into it. Code past the boundary switches on the
// enum, so an unknown value cannot reach it; to_string gives back the text flags and model
// files use.
#include <string>

#include "util/enum_names.h"

namespace tclvm::model {

// A GP's approximation: FITC with M inducing points, or the exact GP.
enum class Approximation { Fitc, Full };
// Where the latent points start: PCA of Y, or N(0, 1e-2) from the seed.
enum class Initialisation { Pca, Random };
// Which training frames the M inducing points of FITC are (tied to, or start at): evenly
// spaced over all frames in the data's order, round(linspace(1, N, M)) (the published
// runs'), or M split equally over the activities and evenly spaced within each activity's
// frames (per_activity_inducing_frames; beyond the paper), so that a short activity is not
// left with the few points its share of the frames gives it.
enum class InducingPlacement { Spaced, PerActivity };
// The GPDM prior (eq. 3) per activity: none, an exact dynamics GP, or a FITC one.
enum class Dynamics { None, Gp, GpFitc };
// What a per-dimension prior or back-constraint is defined on: the normalised poses Y
// (Euclidean distance), cos(phase) (eq. 8, g^cos of section 6.1), sin(phase) (eq. 9), or
// the gait style: the trial's cadence with the phase (GaitKnowledge::cycle_rate), which tells
// walks from runs whoever moves (model_builder.cpp, gait_style_features), or the gait style
// with the trial's speed (GaitKnowledge::step_length), which also orders one activity's
// trials by how fast they go.
enum class Features { Pose, CosPhase, SinPhase, GaitStyle, GaitSpeed };
// The features computed per trial from the gait (cadence, and speed): GaitStyle, GaitSpeed.
inline bool is_gait_style(Features f) { return f == Features::GaitStyle || f == Features::GaitSpeed; }
// The back-constraint on every latent dimension (section 5): none, kernel regression with
// an RBF on the normalised poses, or an MLP (BackConstraintSpec holds its parameter).
enum class BackConstraintKind { None, Rbf, Mlp };
// Its names, in the header because BackConstraintSpec::parse reads the kind before the
// ':' of "mlp:10" from the same table (it parses the whole spec, so it has no
// parse_back_constraint_kind beside it) and BackConstraintSpec::str writes it back.
inline constexpr Names<BackConstraintKind, 3> kBackConstraintKinds{
    {{BackConstraintKind::None, "none"}, {BackConstraintKind::Rbf, "rbf"}, {BackConstraintKind::Mlp, "mlp"}}};

std::string to_string(Approximation a);  // "fitc" | "full"
std::string to_string(Initialisation i); // "pca" | "random"
std::string to_string(InducingPlacement p);  // "spaced" | "per-activity"
std::string to_string(Dynamics d);       // "none" | "gp" | "gp-fitc"
std::string to_string(Features f);       // "pose" | "cos-phase" | "sin-phase" | "gait-style"
std::string to_string(BackConstraintKind k);  // "none" | "rbf" | "mlp"

// tclvm::Error "<where> '<text>': accepted a, b, ..." for any other text; where names the
// flag ("--approx") or the record ("m.tclvm: record 'mapping.approx'").
Approximation parse_approximation(const std::string& text, const std::string& where);
Initialisation parse_initialisation(const std::string& text, const std::string& where);
InducingPlacement parse_inducing_placement(const std::string& text, const std::string& where);
Dynamics parse_dynamics(const std::string& text, const std::string& where);
Features parse_features(const std::string& text, const std::string& where);

}  // namespace tclvm::model
