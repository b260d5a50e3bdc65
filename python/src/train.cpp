// tclvm._core.train: the run `tclvm train` makes (optimise/train_config.h: the same fields,
// validation and model builder), on a numpy array instead of files. Training releases the
// GIL; the progress callback takes it back for each call. Ctrl-C reaches the library's
// SIGINT handler (installed for the run in place of Python's), which stops training
// after the current iteration and writes the checkpoint.
#include <csignal>
#include <map>
#include <set>
#include <utility>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "compute/make_backend.h"
#include "mocap/bvh.h"
#include "mocap/bvh_pose.h"
#include "model/device_choice.h"
#include "optimise/train.h"
#include "optimise/train_config.h"
#include "util/error.h"
#include "util/safe_file.h"

namespace tclvm::python {

namespace {
// The Python callback, called with the GIL; an exception it raises stops training like
// Ctrl-C (SIGINT to the library's handler, so the checkpoint is written) and is raised
// again when train() returns. Each iteration also runs the Python signal handlers that
// became due (signal.alarm's, SIGUSR1's...: Python runs them only when it holds the GIL, so
// they waited for train() to return); an exception one raises stops training the same way.
struct ProgressRelay {
  py::object callback;
  bool failed = false;

  void operator()(const optimise::Progress& p) {
    if (failed) return;
    py::gil_scoped_acquire gil;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback.is_none()) callback(p);
    } catch (py::error_already_set& e) {
      failed = true;
      e.restore();  // raised again by train() below
      std::raise(SIGINT);
    }
  }
};

Model train(const optimise::TrainConfig& cfg, const std::optional<py::array>& Y, std::vector<Index> lengths,
            std::vector<std::string> activities, const std::string& device, const std::string& out,
            const std::string& resume, const std::map<std::string, std::string>& given,
            const std::optional<mocap::Bvh>& bvh, const py::object& progress) {
  const bool labelled = !activities.empty();
  cfg.validate(labelled);
  for (const auto& [name, path] : {std::pair<const char*, const std::string*>{"out", &out}, {"resume", &resume}})
    if (path->find('\0') != std::string::npos) throw py::value_error(std::string("train: ") + name + ": embedded null byte");
  // Before any work, as tclvm train does: a bad out= was reported once training had ended,
  // and the trained model was lost.
  if (!out.empty()) check_writable_output(out, "out");
  Model pm;
  pm.backend = model::make_backend_for_model(device);  // auto: the CPU backend until the model is built
  if (!resume.empty()) {
    if (Y) throw py::value_error("train: give either Y (a new model) or resume (a model file to continue), not both");
    if (bvh) throw py::value_error("train: bvh with resume: the model being resumed keeps its own hierarchy");
    cfg.check_resume();
    pm.model = model::LatentVariableModel::load(*pm.backend, resume);
    // The check tclvm train --resume makes, naming each option as the caller wrote it (q, M).
    std::set<std::string> fields;
    for (const auto& [field, keyword] : given) fields.insert(field);
    try {
      cfg.check_resume_against(*pm.model, resume, fields,
                               {[&](const std::string& field) { return given.at(field); }, "resume="});
    } catch (const Error& e) {
      throw py::value_error(e.what());
    }
  } else {
    if (!Y) throw py::value_error("train: Y (N x D training data) is required unless resume is given");
    const Eigen::MatrixXd y = matrix_view(*Y, "Y", -1, 2);
    if (lengths.empty()) lengths = {y.rows()};
    if (activities.empty()) activities.assign(lengths.size(), "unknown");
    Index total = 0;
    for (Index n : lengths) {
      if (n < 1) throw py::value_error("train: sequence lengths must be >= 1, got " + std::to_string(n));
      total += n;
    }
    if (total != y.rows())
      throw py::value_error("train: the sequence lengths add up to " + std::to_string(total) + " rows, Y has " +
                            std::to_string(y.rows()));
    if (activities.size() != lengths.size())
      throw py::value_error("train: " + std::to_string(activities.size()) + " activity labels for " +
                            std::to_string(lengths.size()) + " sequences");
    pm.model = cfg.build(*pm.backend, y, lengths, activities);
    // Y holds Bvh.pose() rows: the model file keeps the hierarchy, as tclvm train --data *.bvh's does.
    if (bvh) pm.model->set_bvh_hierarchy(mocap::bvh_hierarchy_text(*bvh));
  }
  pm.device_choice = model::place_on_fastest_device(device, pm.backend, pm.model).reason;
  if (cfg.checkpoint_every > 0 && out.empty())
    throw py::value_error("train: checkpoint_every = " + std::to_string(cfg.checkpoint_every) +
                          " needs out= (the checkpoint file)");
  ProgressRelay relay{progress};
  {
    py::gil_scoped_release nogil;
    pm.summary = optimise::train(*pm.model, cfg.train_options(out), std::ref(relay));
    if (!out.empty()) pm.model->save(out);
  }
  if (relay.failed) throw py::error_already_set();
  return pm;
}
}  // namespace

void bind_train(py::module_& mod) {
  py::class_<optimise::Progress>(mod, "Progress", "One training iteration, as the progress callback sees it.")
      .def_readonly("iteration", &optimise::Progress::iteration)
      .def_readonly("objective", &optimise::Progress::objective)
      .def_readonly("best_objective", &optimise::Progress::best_objective)
      .def_readonly("gradient_norm", &optimise::Progress::gradient_norm)
      .def_readonly("seconds_per_iteration", &optimise::Progress::seconds_per_iteration)
      .def_readonly("eta_seconds", &optimise::Progress::eta_seconds)
      .def("__repr__", [](const optimise::Progress& p) {
        return "tclvm.Progress(iteration " + std::to_string(p.iteration) + ", objective " + std::to_string(p.objective) + ")";
      });

  // The fields are the `tclvm train` flags with '_' for '-'; tclvm.train sets them from
  // its keyword arguments, so their names and defaults live here only.
  using C = optimise::TrainConfig;
  py::class_<C>(mod, "TrainConfig", "The options of `tclvm train` (optimise/train_config.h).")
      .def(py::init<>())
      .def_readwrite("latent_dim", &C::latent_dim)
      .def_readwrite("inducing", &C::inducing)
      .def_readwrite("free_inducing", &C::free_inducing)
      .def_readwrite("inducing_placement", &C::inducing_placement)
      .def_readwrite("iterations", &C::iterations)
      .def_readwrite("approx", &C::approx)
      .def_readwrite("kernel", &C::kernel)
      .def_readwrite("init", &C::init)
      .def_readwrite("beta", &C::beta)
      .def_readwrite("no_hyperprior", &C::no_hyperprior)
      .def_readwrite("no_latent_prior", &C::no_latent_prior)
      .def_readwrite("learn_scales", &C::learn_scales)
      .def_readwrite("dynamics", &C::dynamics)
      .def_readwrite("dynamics_diff", &C::dynamics_diff)
      .def_readwrite("dynamics_inducing", &C::dynamics_inducing)
      .def_readwrite("fixed_dynamics", &C::fixed_dynamics)
      .def_readwrite("back_constraint", &C::back_constraint)
      .def_readwrite("seed", &C::seed)
      .def_readwrite("checkpoint_every", &C::checkpoint_every)
      .def_readwrite("restart_every", &C::restart_every)
      .def_readwrite("fix", &C::fix)
      .def_readwrite("dynamics_fit", &C::dynamics_fit)
      .def_readwrite("optimiser", &C::optimiser)
      .def("validate", &C::validate, py::arg("activity_labels") = false)
      .def_static("published_table1", &C::published_table1, py::arg("q"), py::arg("M"),
                  "The published Table 1 model's options (the missing_data driver's model).");

  mod.def("train", &train, py::arg("config"), py::arg("Y"), py::arg("lengths"), py::arg("activities"),
          py::arg("device"), py::arg("out"), py::arg("resume"), py::arg("given"), py::arg("bvh"), py::arg("progress"),
          "Low-level training entry; use tclvm.train(Y, **options).");
}

}  // namespace tclvm::python
