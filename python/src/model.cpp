// tclvm.Model: load and save, the objective and its gradient, the posterior at latent
// points, reconstruction of NaN-marked values, simulation. Computation runs without the
// GIL (other Python threads go on) under the model's lock (bindings.h: ModelCall).
#include <pybind11/stl.h>

#include "arrays.h"
#include "bindings.h"
#include "compute/make_backend.h"
#include "infer/model_reconstruction.h"
#include "infer/model_simulation.h"
#include "priors/gpdm_prior.h"

namespace tclvm::python {

namespace {
using Lvm = model::LatentVariableModel;

std::vector<std::string> dynamics_activities(Lvm& m) {
  const auto* g = m.find_term<const model::GpdmPrior>();
  return g ? g->activities() : std::vector<std::string>{};
}

std::string describe(const Model& pm) {
  const Lvm& m = pm.get();
  const auto& c = m.config();
  std::string s = "tclvm.Model(" + model::to_string(c.mapping.approx) + ", N = " + std::to_string(m.Y().rows()) +
                  ", D = " + std::to_string(m.Y().cols()) + ", q = " + std::to_string(c.latent_dim);
  if (c.mapping.approx == model::Approximation::Fitc)
    s += ", M = " + std::to_string(c.inducing) + (c.tie_inducing ? " tied" : " free");
  s += ", kernel " + c.mapping.kernel;
  for (const auto& t : m.terms()) s += t->name() == "mapping" ? "" : ", " + t->name();
  s += ", " + std::to_string(m.num_params()) + " parameters, backend " + pm.backend->name() + ")";
  return s;
}

Model from_file_bytes(const py::bytes& data, const std::string& device) {
  Model pm;
  pm.backend = compute::make_backend(device);
  pm.model = Lvm::from_archive(*pm.backend, model::Archive::parse(std::string(data), "<model bytes>"));
  return pm;
}

// The objective at theta (default: the model's parameters), the model's own parameters
// left as they were, also when theta is refused (they stayed at the refused theta, and the
// model could be neither evaluated nor saved and loaded again).
std::pair<double, Eigen::VectorXd> objective_at(Model& pm, const std::optional<py::array>& theta, bool gradient) {
  Lvm& m = pm.get();
  const Eigen::VectorXd t = theta ? Eigen::VectorXd(vector_view(*theta, "theta", m.num_params())) : Eigen::VectorXd();
  Eigen::VectorXd g;
  double f;
  {
    ModelCall call(pm);
    const Eigen::VectorXd before = m.params();
    try {
      f = m.objective(theta ? t : before, gradient ? &g : nullptr);
    } catch (...) {
      m.set_params(before);
      throw;
    }
    m.set_params(before);
  }
  return {f, std::move(g)};
}

// The model file's bytes, read under the model's lock.
py::bytes model_bytes(const Model& pm) {
  std::string bytes;
  {
    ModelCall call(pm);
    bytes = pm.get().to_archive().bytes();
  }
  return py::bytes(bytes);
}

// A path argument: std::string takes an embedded NUL, which the file system would cut the
// name at (save("a\0b") wrote "a"); refused, as Python's open() refuses it.
const std::string& path_arg(const std::string& path, const char* name) {
  if (path.find('\0') != std::string::npos) throw py::value_error(std::string(name) + ": embedded null byte");
  return path;
}
}  // namespace

Lvm& Model::get() const {
  if (!model || !lock)
    throw Error("tclvm.Model: this model holds nothing (made with Model.__new__, or its unpickling failed); "
                "get one from tclvm.train, Model.load or Model.from_bytes");
  return *model;
}

void bind_model(py::module_& mod) {
  py::class_<optimise::Summary>(mod, "Summary", "How a training run ended (optimise/lbfgs.h).")
      .def_readonly("termination", &optimise::Summary::termination)
      .def_readonly("message", &optimise::Summary::message)
      .def_readonly("converged", &optimise::Summary::converged)
      .def_readonly("interrupted", &optimise::Summary::interrupted)
      .def_readonly("iterations", &optimise::Summary::iterations)
      .def_readonly("interrupted_at", &optimise::Summary::interrupted_at)
      .def_readonly("segments", &optimise::Summary::segments)
      .def_readonly("restarts", &optimise::Summary::restarts)
      .def_readonly("initial_objective", &optimise::Summary::initial_objective)
      .def_readonly("final_objective", &optimise::Summary::final_objective)
      .def_readonly("seconds", &optimise::Summary::seconds)
      .def("brief_report", &optimise::Summary::brief_report)
      .def("__repr__", [](const optimise::Summary& s) { return "tclvm.Summary(" + s.brief_report() + ")"; });

  py::class_<Model>(mod, "Model", "A trained (or loaded) GP-LVM and the backend it computes on.")
      .def_static(
          "load",
          [](const std::string& path, const std::string& device) {
            Model pm;
            pm.backend = compute::make_backend(device);
            pm.model = Lvm::load(*pm.backend, path_arg(path, "path"));
            return pm;
          },
          py::arg("path"), py::arg("device") = "",
          "Reads a model file (.tclvm) onto a device: 'cpu', 'opencl', 'opencl:P:D', '' for the default.")
      .def(
          "save",
          [](const Model& pm, const std::string& path) {
            path_arg(path, "path");
            ModelCall call(pm);
            pm.get().save(path);
          },
          py::arg("path"), "Writes the model file (atomically: a temporary file renamed over `path`).")
      .def("to_bytes", &model_bytes, "The model file's bytes, as save() writes them (what pickle stores).")
      .def_static(
          "from_bytes",
          [](const py::bytes& data, const std::string& device) { return from_file_bytes(data, device); },
          py::arg("data"), py::arg("device") = "",
          "A model from a model file's bytes (to_bytes(), or a file read in), checked as load() checks a file.")
      // Pickle (and copy.deepcopy) through the model file: the unpickled model is on the
      // default device ($TCLVM_DEVICE), as a loaded one, and has no session summary.
      // __reduce__ (tclvm._model_from_bytes(bytes), a Python function: pickle refers to it by
      // name) serves every protocol: pybind11's own pickling
      // aborted the interpreter under protocols 0 and 1; __setstate__ still reads the
      // pickles it wrote.
      .def("__reduce__",
           [](py::object self) {
             return py::make_tuple(py::module_::import("tclvm").attr("_model_from_bytes"),
                                   py::make_tuple(model_bytes(self.cast<const Model&>())));
           })
      .def(py::pickle([](const Model& pm) { return model_bytes(pm); },
                      [](const py::bytes& data) { return from_file_bytes(data, ""); }))
      .def("__repr__", &describe)
      .def_property_readonly("X", [](py::object self) { return readonly_view(self.cast<Model&>().get().X(), self); },
                             "latent points, N x q (a read-only view)")
      .def_property_readonly("Y", [](py::object self) { return readonly_view(self.cast<Model&>().get().Y(), self); },
                             "the training data, normalised, N x D (a read-only view)")
      .def_property_readonly("bias", [](py::object self) { return readonly_view(self.cast<Model&>().get().normalisation().bias, self); },
                             "per-column mean of the raw training data: raw = Y / scale + bias")
      .def_property_readonly("scale", [](py::object self) { return readonly_view(self.cast<Model&>().get().normalisation().scale, self); },
                             "per-column 1 / standard deviation of the raw training data")
      .def_property_readonly("latent_dim", [](const Model& pm) { return pm.get().config().latent_dim; })
      .def_property_readonly("approx", [](const Model& pm) { return model::to_string(pm.get().config().mapping.approx); })
      .def_property_readonly("kernel", [](const Model& pm) { return pm.get().config().mapping.kernel; })
      .def_property_readonly("inducing", [](const Model& pm) { return pm.get().config().inducing; })
      .def_property_readonly("terms", [](const Model& pm) {
        std::vector<std::string> names;
        for (const auto& t : pm.get().terms()) names.push_back(t->name());
        return names;
      })
      .def_property_readonly("activities", [](const Model& pm) { return dynamics_activities(pm.get()); },
                             "activities with dynamics (empty without dynamics)")
      .def_property_readonly("backend", [](const Model& pm) { return pm.backend->name(); })
      .def_property_readonly(
          "device_choice", [](const Model& pm) { return pm.device_choice; },
          "Why a trained model runs on its backend: what device='auto' (the default) timed, or that the device "
          "was named; empty for a loaded model.")
      .def_property_readonly("num_params", [](const Model& pm) { return pm.get().num_params(); })
      .def_property_readonly("params",
                             [](const Model& pm) {
                               Eigen::VectorXd theta;
                               {
                                 ModelCall call(pm);
                                 theta = pm.get().params();
                               }
                               return to_numpy(std::move(theta));
                             },
                             "the packed parameter vector theta (a copy)")
      .def_property_readonly("param_names", [](const Model& pm) { return pm.get().param_names(); })
      .def_property_readonly("fixed_names", [](const Model& pm) { return pm.get().fixed_names(); },
                             "the parameters held fixed (train(fix=...), tclvm train --fix): not in params")
      .def_property_readonly("output_scales",
                             [](const Model& pm) { return to_numpy(Eigen::VectorXd(pm.get().mapping().output_scales().transpose())); },
                             "the learned output scale of each column (train(learn_scales=True)); ones without them")
      .def_property_readonly("jitter", [](const Model& pm) { return pm.get().mapping().likelihood().jitter(); })
      .def_property_readonly("training", [](const Model& pm) {
        const auto& t = pm.get().training;
        py::dict d;
        d["iterations"] = t.iterations;
        d["objective"] = t.objective;
        d["segment_length"] = t.segment_length;
        d["termination"] = t.termination;
        d["dynamics_fit"] = t.dynamics_fit;
        d["optimiser"] = t.optimiser;
        return d;
      }, "training state saved in the model file: iterations, objective, segment_length, termination, "
         "dynamics_fit (evaluations of the dynamics fit after training, 0: none), optimiser (the L-BFGS "
         "engine of the last run: 'nlopt' or 'eigen'; '' before training)")
      .def_property_readonly("summary", [](const Model& pm) { return pm.summary; },
                             "how the last train() of this session ended (None for a loaded model)")
      .def(
          "objective",
          [](Model& pm, const std::optional<py::array>& theta) { return objective_at(pm, theta, false).first; },
          py::arg("theta") = py::none(),
          "The negative log posterior at theta (default: the model's parameters), as training minimises it.")
      .def(
          "objective_gradient",
          [](Model& pm, const std::optional<py::array>& theta) {
            auto [f, g] = objective_at(pm, theta, true);
            return py::make_tuple(f, to_numpy(std::move(g)));
          },
          py::arg("theta") = py::none(), "(objective, gradient) at theta (default: the model's parameters).")
      .def(
          "predict",
          [](Model& pm, const py::array& Xs) {
            Eigen::MatrixXd x = matrix_view(Xs, "X", pm.get().config().latent_dim);
            Eigen::MatrixXd mean;
            Eigen::VectorXd var;
            {
              ModelCall call(pm);
              pm.get().predict(x, mean, var);
            }
            return py::make_tuple(to_numpy(std::move(mean)), to_numpy(std::move(var)));
          },
          py::arg("X"),
          "Posterior at latent points X (n x q): (mean n x D in the data's original units, variance n of the "
          "normalised f).")
      .def(
          "reconstruct",
          [](Model& pm, const py::array& Y, const std::string& procedure, const std::string& activity, long iterations,
             bool dynamics_starts, const std::string& dynamics_choice) {
            const Eigen::MatrixXd y = matrix_view(Y, "Y", pm.get().Y().cols(), 1, Missing::NanMarks);
            infer::Observed observed;
            observed.mask = y.array().isNaN() == false;
            infer::ModelReconstructionOptions o;
            o.procedure = infer::parse_procedure(procedure, "procedure");
            o.activity = activity;
            o.iterations = iterations;
            o.dynamics_starts = dynamics_starts;
            o.dynamics_choice = infer::parse_dynamics_criterion(dynamics_choice, "dynamics_choice");
            infer::ModelReconstruction r;
            {
              ModelCall call(pm);
              r = infer::reconstruct_with_model(pm.get(), y, observed, o);
            }
            return py::make_tuple(to_numpy(std::move(r.result.Y)), to_numpy(std::move(r.result.X)), r.activity);
          },
          py::arg("Y"), py::kw_only(), py::arg("procedure") = "authors", py::arg("activity") = "",
          py::arg("iterations") = 200, py::arg("dynamics_starts") = false, py::arg("dynamics_choice") = "evidence",
          "Fills the NaN entries of Y (T x D, original units, consecutive frames) with the posterior mean at latent "
          "points found for the present values. procedure: 'authors' (the published one: the whole sequence jointly "
          "under the dynamics), 'per-frame' (each frame alone), 'sequence' (per-frame, then the trajectory under the "
          "dynamics). activity: whose dynamics ('' = the one that explains the complete frames best). "
          "dynamics_starts: start the frames on the path of inducing points chosen for the whole sequence under the "
          "dynamics, not each at its own best (beyond the paper). dynamics_choice: how the dynamics are chosen when no "
          "activity is named: 'evidence' (the Laplace evidence of the complete frames) or 'validation' (the missing "
          "columns rehearsed on the last complete frames, the dynamics that reconstruct them best; beyond the "
          "paper). Returns (Y filled, latent points T x q, the "
          "activity whose dynamics were used or '').")
      .def(
          "simulate",
          [](Model& pm, const std::string& activity, const std::string& to, long steps, long transition_start,
             long transition_length, bool sample, unsigned seed, const std::string& noise,
             const std::optional<py::array>& x0) {
            infer::ModelSimulationOptions o;
            o.from = activity;
            o.to = to.empty() ? activity : to;
            o.steps = steps;
            o.transition_start = transition_start;
            o.transition_length = transition_length;
            o.sample = sample;
            o.seed = seed;
            o.noise = noise;
            if (x0) o.x0 = Eigen::RowVectorXd(vector_view(*x0, "x0", pm.get().config().latent_dim).transpose());
            infer::ModelSimulation s;
            {
              ModelCall call(pm);
              s = infer::simulate_model(pm.get(), o);
            }
            py::dict d;
            d["activities"] = s.activities;
            d["weights"] = to_numpy(std::move(s.weights));
            d["X"] = to_numpy(std::move(s.X));
            d["poses"] = to_numpy(std::move(s.poses));
            d["variance"] = to_numpy(std::move(s.variance));
            return d;
          },
          py::arg("activity"), py::kw_only(), py::arg("to") = "", py::arg("steps") = 200,
          py::arg("transition_start") = 60, py::arg("transition_length") = 60, py::arg("sample") = false,
          py::arg("seed") = 1, py::arg("noise") = "predictive", py::arg("x0") = py::none(),
          "Runs the model's mixture of activity dynamics from `activity` (ramping to `to`) and returns a dict: "
          "X ((steps+1) x q), poses ((steps+1) x D, original units), weights, variance, activities.");
}

}  // namespace tclvm::python
