#include "model/options.h"

#include "util/enum_names.h"

namespace tclvm::model {

namespace {
// Each enum's names in one table (util/enum_names.h).
constexpr Names<Approximation, 2> kApproximations{{{Approximation::Fitc, "fitc"}, {Approximation::Full, "full"}}};
constexpr Names<Initialisation, 2> kInitialisations{{{Initialisation::Pca, "pca"}, {Initialisation::Random, "random"}}};
constexpr Names<InducingPlacement, 2> kInducingPlacements{
    {{InducingPlacement::Spaced, "spaced"}, {InducingPlacement::PerActivity, "per-activity"}}};
constexpr Names<Dynamics, 3> kDynamics{{{Dynamics::None, "none"}, {Dynamics::Gp, "gp"}, {Dynamics::GpFitc, "gp-fitc"}}};
constexpr Names<Features, 5> kFeatures{{{Features::Pose, "pose"},
                                        {Features::CosPhase, "cos-phase"},
                                        {Features::SinPhase, "sin-phase"},
                                        {Features::GaitStyle, "gait-style"},
                                        {Features::GaitSpeed, "gait-speed"}}};
}  // namespace

std::string to_string(Approximation a) { return name_of(kApproximations, a); }
std::string to_string(Initialisation i) { return name_of(kInitialisations, i); }
std::string to_string(InducingPlacement p) { return name_of(kInducingPlacements, p); }
std::string to_string(Dynamics d) { return name_of(kDynamics, d); }
std::string to_string(Features f) { return name_of(kFeatures, f); }
std::string to_string(BackConstraintKind k) { return name_of(kBackConstraintKinds, k); }

Approximation parse_approximation(const std::string& text, const std::string& where) {
  return parse_name(kApproximations, text, where);
}
Initialisation parse_initialisation(const std::string& text, const std::string& where) {
  return parse_name(kInitialisations, text, where);
}
InducingPlacement parse_inducing_placement(const std::string& text, const std::string& where) {
  return parse_name(kInducingPlacements, text, where);
}
Dynamics parse_dynamics(const std::string& text, const std::string& where) { return parse_name(kDynamics, text, where); }
Features parse_features(const std::string& text, const std::string& where) { return parse_name(kFeatures, text, where); }

}  // namespace tclvm::model
