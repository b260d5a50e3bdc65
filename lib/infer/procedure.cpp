#include "infer/procedure.h"

#include "util/enum_names.h"

namespace tclvm::infer {

namespace {
constexpr Names<Procedure, 3> kProcedures{
    {{Procedure::Authors, "authors"}, {Procedure::PerFrame, "per-frame"}, {Procedure::Sequence, "sequence"}}};
}  // namespace

std::string to_string(Procedure p) { return name_of(kProcedures, p); }
std::string accepted_procedures() { return accepted_names(kProcedures); }
std::vector<Procedure> all_procedures() {
  std::vector<Procedure> all;
  for (const auto& [p, name] : kProcedures) all.push_back(p);
  return all;
}
std::optional<Procedure> find_procedure(const std::string& text) { return find_name(kProcedures, text); }
Procedure parse_procedure(const std::string& text, const std::string& where) {
  return parse_name(kProcedures, text, where);
}
bool needs_dynamics(Procedure p) { return p != Procedure::PerFrame; }

}  // namespace tclvm::infer
