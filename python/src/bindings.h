#pragma once
// The pieces of the tclvm._core extension, one file each: errors (module.cpp), the model
// and training (model.cpp), the data path (data.cpp), BVH files (bvh.cpp).
#include <memory>
#include <mutex>
#include <string>
#include <optional>
#include <pybind11/pybind11.h>

#include "compute/backend.h"
#include "model/latent_variable_model.h"
#include "optimise/lbfgs.h"

namespace tclvm::python {

// A model with the backend it computes on (which must outlive it) and the summary of its
// last training in this session. Its calls run without the GIL and change the model while
// they run (objective(theta) sets theta, then restores it), so each takes the model's lock:
// two threads on one model take turns instead of crashing (a segfault, found by fuzzing).
struct Model {
  std::unique_ptr<compute::Backend> backend;
  std::unique_ptr<model::LatentVariableModel> model;
  std::optional<optimise::Summary> summary;
  std::string device_choice;  // why the model runs on its backend (--device auto's line)
  std::unique_ptr<std::mutex> lock = std::make_unique<std::mutex>();

  // The model; tclvm.Error when this Model was never filled (Model.__new__ without a
  // constructor, a failed __setstate__).
  model::LatentVariableModel& get() const;
};

// The GIL released, then the model's lock taken (in this order, and given back in the
// reverse: a thread that holds the lock never waits for the GIL, so none deadlocks).
struct ModelCall {
  explicit ModelCall(const Model& pm) : lock(checked(pm)) {}
  pybind11::gil_scoped_release nogil;
  std::lock_guard<std::mutex> lock;

 private:
  static std::mutex& checked(const Model& pm) {
    pm.get();  // an empty Model (no lock either) is an error, not a wait on no mutex
    return *pm.lock;
  }
};

void bind_model(pybind11::module_& m);
void bind_train(pybind11::module_& m);
void bind_data(pybind11::module_& m);
void bind_bvh(pybind11::module_& m);

}  // namespace tclvm::python
