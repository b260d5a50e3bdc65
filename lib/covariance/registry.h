#pragma once
// The one table of covariances by name (registry.cpp): how each is made from a kernel spec
// and loaded from the records it saved. The model spec (model/kernel_spec.h), the
// back-constraint I/O, `tclvm train --kernel` and its help all go through it, so a new
// kernel is its own files plus one row in the table (or one register_kernel call).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "covariance/covariance.h"
#include "covariance/records.h"

namespace tclvm::covariance {

using Parts = std::vector<std::unique_ptr<Covariance>>;

struct KernelEntry {
  std::string name;     // as written in a spec and in the saved "kind" record
  std::string summary;  // one line for a person (help texts, error messages)
  // The kernel at its default hyperparameters on input_dim inputs, given its spec arguments
  // (sum(...) and product(...) take parts; a leaf is called with none: the registry rejects
  // arguments to a leaf before calling it).
  std::function<std::unique_ptr<Covariance>(Index input_dim, Parts parts)> make = nullptr;
  bool takes_parts = false;
  // Rebuilds what Covariance::save wrote under prefix. Left empty: make(input_dim, {}),
  // then set_params(prefix + "params").
  std::function<std::unique_ptr<Covariance>(const RecordReader& r, const std::string& prefix,
                                            Index input_dim)>
      load = nullptr;
};

// The built-in table, then anything registered since, in that order.
const std::vector<KernelEntry>& kernel_registry();
// Adds a kernel (a test, a plugin); throws when the name is taken or `make` is empty.
void register_kernel(KernelEntry entry);
// Throws naming `context` and the known names when there is no such kernel.
const KernelEntry& find_kernel(const std::string& name, const std::string& context);
// "rbf, rbfard, ..." for help texts and errors.
std::string kernel_names();

// A kernel spec (spec.cpp's grammar: "rbf", "sum(product(rbf,periodic),white)") at default
// hyperparameters. Throws naming the spec, the position and what was expected.
std::unique_ptr<Covariance> make_covariance(const std::string& spec, Index input_dim);
// The covariance that save(w, prefix) wrote, with its parameters.
std::unique_ptr<Covariance> load_covariance(const RecordReader& r, const std::string& prefix,
                                            Index input_dim);

}  // namespace tclvm::covariance
