"""tclvm from Python: GP latent variable models of human motion (Urtasun, Fleet and
Lawrence) on the C++ library, not a re-implementation.

    import numpy as np, tclvm
    d = tclvm.generated_gait()                       # or tclvm.cmu35_training("../shared/data")
    m = tclvm.train(d["Y"], lengths=d["lengths"], q=3, M=100, iterations=200,
                    progress=lambda p: print(p.iteration, p.objective))
    mean, var = m.predict(m.X[:5])
    filled, X = m.reconstruct(Y_with_nans)

train() takes the options of `tclvm train` as keyword arguments (the flag's name with
'_' for '-'); library errors arrive as tclvm.Error with the library's message.
"""
from ._core import (Error, ParseError, NumericalError, Model, Summary, Progress, TrainConfig,
                    read_asf, read_amc, write_amc, pose59, pose59_start, pose59_to_channels,
                    pose59_column_names, check_pose59_layout, write_bvh, write_pose_bvh, Bvh, read_bvh,
                    generated_gait, cmu35_training, MissingDataProtocol, missing_data_protocol,
                    __version__)
from . import _core

__all__ = ["train", "TrainingInterrupted", "train_options", "published_table1", "Error", "ParseError", "NumericalError",
           "Model", "Summary", "Progress", "read_asf", "read_amc", "write_amc", "pose59",
           "pose59_start", "pose59_to_channels", "pose59_column_names", "check_pose59_layout",
           "write_bvh", "write_pose_bvh", "Bvh", "read_bvh", "generated_gait", "cmu35_training",
           "MissingDataProtocol", "missing_data_protocol"]

# The short names `tclvm train` also accepts (-q, -M).
_ALIASES = {"q": "latent_dim", "M": "inducing"}


def _fields(c):
    return {k: getattr(c, k) for k in dir(c) if not k.startswith("_") and not callable(getattr(c, k))}


def train_options():
    """The keyword options of train() with their defaults (those of `tclvm train`)."""
    return _fields(TrainConfig())


# What a run sets rather than the model: left to the caller of published_table1().
_RUN_OPTIONS = ("iterations", "seed", "checkpoint_every", "fix", "optimiser")
def published_table1(q=3, M=100):
    """The published Table 1 model at latent dimension q with M inducing points, as train()'s
    keyword options: the missing_data driver's model (C++ ModelSpec::published_table1: FITC
    with inducing points tied to frames, RBF + bias + white, MLP back-constraint, a FITC GPDM
    per activity on differences, the authors' objective without latent prior or hyperpriors),
    trained as the driver trains it, in one L-BFGS run (restart_every=0; periodic checkpoints
    need restarts: replace it, e.g. dict(published_table1(), restart_every=100)).

        m = tclvm.train(Y, lengths=..., activities=..., **tclvm.published_table1(3, 100),
                        iterations=1000, seed=1)
    """
    options = _fields(TrainConfig.published_table1(q, M))
    return {k: v for k, v in options.items() if k not in _RUN_OPTIONS}


def _model_from_bytes(data):
    """What a pickled Model is rebuilt by (Model.__reduce__): Model.from_bytes on the default device."""
    return Model.from_bytes(data)


class TrainingInterrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) stopped train(): .model is the model at its best point so far and,
    when train() was given out=, .checkpoint the file written (resume=.checkpoint goes on)."""

    def __init__(self, message, model, checkpoint):
        super().__init__(message)
        self.model = model
        self.checkpoint = checkpoint


def train(Y=None, *, lengths=None, activities=None, device="", out=None, resume=None, progress=None,
          bvh=None, **options):
    """Trains a GP-LVM on Y (N x D float64, C or Fortran order; raw values, normalised per
    column here as `tclvm train` does) and returns a tclvm.Model.

    lengths     consecutive sequences (trials) of Y, default one; dynamics never link two
    activities  an activity label per sequence (dynamics are one GP per activity)
    device      'auto', 'cpu', 'opencl', 'opencl:P:D'; '' = $TCLVM_DEVICE, else 'auto' (the faster
                backend for this model, timed once and cached; model.device_choice says which)
    out         model file written at the end, every checkpoint_every iterations and on Ctrl-C
    resume      a model/checkpoint file to continue (instead of Y); iterations is the total
    progress    called with a tclvm.Progress after every iteration; an exception it raises
                stops training (the checkpoint is written) and is raised here
    bvh         a tclvm.Bvh whose pose() rows Y holds: the model file keeps its hierarchy, so that
                `tclvm simulate` writes the model's motion on it (as after tclvm train --data *.bvh)
    **options   `tclvm train`'s flags: latent_dim (q), inducing (M), approx, kernel,
                dynamics, dynamics_diff, dynamics_inducing, fixed_dynamics, back_constraint,
                free_inducing, inducing_placement ('spaced' or 'per-activity'), init, beta, no_hyperprior, no_latent_prior, learn_scales, seed, iterations,
                checkpoint_every, restart_every, fix (a list of parameter names or globs held fixed),
                dynamics_fit (evaluations of the dynamics hyperparameters' fit after training; 0: none),
                optimiser ('auto', 'nlopt' or 'eigen': the L-BFGS engine; auto takes the own
                one, eigen, above NLopt's 2,149,633 parameters)
                (see train_options() for the defaults; published_table1() for Table 1's)

    Ctrl-C stops training after the current iteration, writes `out` and raises
    TrainingInterrupted (a KeyboardInterrupt) holding the model.
    """
    config = TrainConfig()
    accepted = train_options()
    given = {}
    for key, value in options.items():
        name = _ALIASES.get(key, key)
        if name not in accepted:
            raise TypeError("train() got an unknown option '%s' (accepted: %s)"
                            % (key, ", ".join(sorted(list(accepted) + list(_ALIASES)))))
        if name in given:  # M=5, inducing=7: one would win silently
            raise TypeError("train() got option %s twice (as %s and %s)" % (name, given[name], key))
        given[name] = key
        # True is an int to Python: iterations=True would train 1 iteration.
        if isinstance(value, bool) and not isinstance(accepted[name], bool):
            raise TypeError("train() option %s = %r: expected %s" % (key, value, type(accepted[name]).__name__))
        try:
            setattr(config, name, value)
        except TypeError:
            raise TypeError("train() option %s = %r: expected %s" % (
                key, value, type(accepted[name]).__name__)) from None
    if resume is not None:
        if lengths is not None or activities is not None:
            raise ValueError("train(resume=%r): lengths and activities cannot be given with resume (the model being "
                             "resumed keeps its sequences)" % str(resume))
    if isinstance(activities, (str, bytes)):
        raise TypeError("train() activities: a list of labels, one per sequence, not a string (%r)" % (activities,))
    lengths = [] if lengths is None else [int(n) for n in lengths]
    activities = [] if activities is None else list(activities)
    model = _core.train(config, Y, lengths, activities, device,
                        "" if out is None else str(out), "" if resume is None else str(resume),
                        given, bvh, progress)
    if model.summary.interrupted:
        where = (" and wrote %s; continue with tclvm.train(resume=%r, out=%r, iterations=%d, "
                 "checkpoint_every=%d)" % (out, str(out), str(out), config.iterations,
                                            config.checkpoint_every)) if out else " (no out= given: nothing written)"
        # The state kept is where the interrupted segment began (optimise/lbfgs.h), so that
        # resuming repeats the uninterrupted run exactly.
        raise TrainingInterrupted("training interrupted at iteration %d, kept the state at iteration %d%s"
                                  % (model.summary.interrupted_at, model.summary.iterations, where), model, out)
    return model
