#pragma once
// The pieces of the tclvm._core extension, one file each: errors (module.cpp), the model
// and training (model.cpp), the data path (data.cpp).
#include <memory>
#include <string>
#include <optional>
#include <pybind11/pybind11.h>

#include "compute/backend.h"
#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"

namespace tclvm::python {

// A model with the backend it computes on (which must outlive it) and the summary of its
// last training in this session.
struct Model {
  std::unique_ptr<compute::Backend> backend;
  std::unique_ptr<model::LatentVariableModel> model;
  std::optional<optimise::Summary> summary;
  std::string device_choice;  // why the model runs on its backend (--device auto's line)
};

void bind_model(pybind11::module_& m);
void bind_train(pybind11::module_& m);
void bind_data(pybind11::module_& m);

}  // namespace tclvm::python
