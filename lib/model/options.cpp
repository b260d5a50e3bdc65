#include "model/options.h"

#include <array>
#include <string_view>
#include <utility>

#include "util/error.h"

namespace tclvm::model {

namespace {
// Each enum's names in one table, so that printing, parsing and the accepted list agree.
template <class E, std::size_t N>
using Names = std::array<std::pair<E, std::string_view>, N>;

constexpr Names<Approximation, 2> kApproximations{{{Approximation::Fitc, "fitc"}, {Approximation::Full, "full"}}};
constexpr Names<Initialisation, 2> kInitialisations{{{Initialisation::Pca, "pca"}, {Initialisation::Random, "random"}}};
constexpr Names<Dynamics, 3> kDynamics{{{Dynamics::None, "none"}, {Dynamics::Gp, "gp"}, {Dynamics::GpFitc, "gp-fitc"}}};
constexpr Names<Features, 3> kFeatures{
    {{Features::Pose, "pose"}, {Features::CosPhase, "cos-phase"}, {Features::SinPhase, "sin-phase"}}};

template <class E, std::size_t N>
std::string name_of(const Names<E, N>& names, E value) {
  for (const auto& [e, name] : names)
    if (e == value) return std::string(name);
  throw Error("unnamed enum value " + std::to_string(static_cast<int>(value)));  // a table missing a row
}

template <class E, std::size_t N>
E parse(const Names<E, N>& names, const std::string& text, const std::string& where) {
  std::string accepted;
  for (const auto& [e, name] : names) {
    if (text == name) return e;
    accepted += (accepted.empty() ? "" : ", ") + std::string(name);
  }
  throw Error(where + " '" + text + "': accepted " + accepted);
}
}  // namespace

std::string to_string(Approximation a) { return name_of(kApproximations, a); }
std::string to_string(Initialisation i) { return name_of(kInitialisations, i); }
std::string to_string(Dynamics d) { return name_of(kDynamics, d); }
std::string to_string(Features f) { return name_of(kFeatures, f); }

Approximation parse_approximation(const std::string& text, const std::string& where) {
  return parse(kApproximations, text, where);
}
Initialisation parse_initialisation(const std::string& text, const std::string& where) {
  return parse(kInitialisations, text, where);
}
Dynamics parse_dynamics(const std::string& text, const std::string& where) { return parse(kDynamics, text, where); }
Features parse_features(const std::string& text, const std::string& where) { return parse(kFeatures, text, where); }

}  // namespace tclvm::model
