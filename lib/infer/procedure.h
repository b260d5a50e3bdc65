#pragma once
// The missing-data reconstruction procedures, as a type with one parser (as model/options.h
// does for the model's choices): the text of missing_data's --reconstruction and of
// Python's Model.reconstruct(procedure=...), and the labels of the result rows.
#include <optional>
#include <string>
#include <vector>

namespace tclvm::infer {

// Authors: the published procedure, the whole sequence jointly under the dynamics
// (reconstruct_authors). PerFrame: each frame alone (reconstruct_points; no dynamics).
// Sequence: the per-frame solution, then the trajectory under per-step dynamics
// (reconstruct_sequence).
enum class Procedure { Authors, PerFrame, Sequence };

std::string to_string(Procedure p);  // "authors" | "per-frame" | "sequence"
// "authors, per-frame, sequence"
std::string accepted_procedures();
std::vector<Procedure> all_procedures();  // in that order
// The procedure of that name, or nullopt (for callers that word their own message).
std::optional<Procedure> find_procedure(const std::string& text);
// tclvm::Error "<where> '<text>': accepted authors, per-frame, sequence" for other text;
// where names the flag or keyword.
Procedure parse_procedure(const std::string& text, const std::string& where);
// Whether the procedure needs the model's dynamics (all but per-frame).
bool needs_dynamics(Procedure p);

}  // namespace tclvm::infer
