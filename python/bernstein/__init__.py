"""Bernstein from Python: the paper's experiments (Arimoto, Sekimoto & Tahara 2010) from
the same Rust core as the app and the command line — no re-implementation, no subprocess.

Every function takes a built-in preset's name (``preset="paper-alpha"``) or a preset file
(``config="my.toml"``) and keyword overrides with the command line's names, written with
underscores (``kappa=20.0`` is ``--kappa 20``, ``noise_x=1e-4`` is ``--noise-x 1e-4``,
``target=(-0.05, 0.3)`` is ``--target=-0.05,0.3``, ``True`` is a flag). The gains and the
task have the gain map's short names: ``kappa``, ``zeta1``, ``zeta0``, ``phi``,
``duration``, ``dt``; the world outside the model ``plant_error``, ``noise_x``,
``noise_xdot``, ``disturbance``, ``forget``, ``q_filter`` (and their seeds). Any other
field of the preset goes by its name in the preset file when one field has it
(``masses=[2.2, 1.1, 0.4, 0.03]`` is ``arm.masses``) or by its dotted path in ``set=``
(``set={"task.curve.amplitude": [0.06, 0.09]}``): the command line's ``--set``. A keyword
given as ``None`` is left out: its default holds (``trials=None`` is ``trials=10``). A wrong
name or value raises ``ValueError`` naming it as it was given (``kappa=-1`` says
"`kappa` (gains.stiffness) = -1: …"), as the command line does; a ``progress`` that is not
callable is a ``TypeError``.

``sweep`` and ``compare`` take ``executor=`` (any ``concurrent.futures``-style executor:
``ProcessPoolExecutor``, Dask's ``Client.get_executor()``, submitit's, or a
``multiprocessing.Pool``): the work is split into ``shards=`` shares (default: 4 per
worker), each one plain call :func:`run_shard` of the command line's ``--shard K/N``,
and the shares are joined into exactly the result of the call in one process (see
``docs/cluster.md``).

Calls release the GIL while they work, can be stopped with Ctrl-C (``KeyboardInterrupt``,
whose ``partial`` attribute holds what finished: the trials, the gain map's cells, the
comparison's curves, the handwriting trials) and report their progress in [0, 1] to
``progress=callable``. Results carry the command
line's JSON (``.json``, the same schema as ``bernstein <command> --json``) and, where
there are series, numpy arrays in SI units (see each result's ``units``).

>>> import bernstein
>>> r = bernstein.run(preset="paper-alpha", trials=10, kappa=10.0, phi=10.0)
>>> r.rms_pos_err[-1] < r.rms_pos_err[0]
True
"""

from __future__ import annotations

import json as _json
from typing import Any, Callable, Dict, List, Optional, Sequence

import numpy as np

from . import _core
from ._sharded import ShardError, run_shard, run_sharded

__all__ = [
    "run",
    "reach",
    "geodesic",
    "variability",
    "contrast",
    "handwriting",
    "arm",
    "sweep",
    "compare",
    "cmaes",
    "presets",
    "experiments",
    "Run",
    "Trial",
    "Result",
    "Sweep",
    "Compare",
    "ShardError",
    "run_shard",
    "merge_shards",
]

Progress = Optional[Callable[[float], Any]]


def _check_progress(progress: Progress) -> None:
    """Refuses a ``progress`` that cannot be called, before any work."""
    if progress is not None and not callable(progress):
        raise TypeError(
            f"progress: expected a callable taking the fraction done in [0, 1], or None; "
            f"got {type(progress).__name__} {progress!r}"
        )


def _value(v: Any) -> str:
    if isinstance(v, bool):
        raise TypeError("a flag is given as True")
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_value(x) for x in v)
    return str(v)


def _toml(v: Any) -> str:
    """A Python value as a TOML value (for ``--set FIELD=VALUE``)."""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, str):
        return _json.dumps(v)
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_json.dumps(str(k))} = {_toml(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"{v!r} has no TOML form")


def _argv(command: str, options: Dict[str, Any]) -> List[str]:
    """The command line of keyword arguments (None: left out).

    A keyword is the command's option of that name (``noise_x`` is ``--noise-x``); else
    a field of the preset by its name in the preset file when one field has it
    (``masses`` is ``arm.masses``), or ``set={"task.curve.amplitude": [0.06, 0.09]}`` by
    its dotted path: both ``--set FIELD=VALUE``.
    """
    known = set(_core.options(command))
    argv: List[str] = []
    fields: Optional[List[str]] = None
    sets: List[tuple] = []
    for name, v in options.items():
        if v is None or v is False:
            continue
        flag = name.replace("_", "-")
        if name == "set":
            if not isinstance(v, dict):
                raise TypeError("set= takes a dict of {dotted.field: value}")
            sets.extend(v.items())
        elif flag in known:
            if v is True:
                argv.append("--" + flag)
            else:
                argv.append(f"--{flag}={_value(v)}")
        else:
            if fields is None:
                config = options.get("config")
                fields = _core.fields(
                    command, options.get("preset"), None if config is None else str(config)
                )
            hits = [f for f in fields if f == name or f.endswith("." + name)]
            if len(hits) == 1:
                sets.append((hits[0], v))
            elif hits:
                raise ValueError(
                    f"{command}: `{name}` is more than one field of the preset "
                    f"({', '.join(hits)}): give it as set={{\"{hits[0]}\": ...}}"
                )
            else:
                raise ValueError(
                    f"{command}: `{name}` is neither an option nor a field of the preset "
                    f"(options: {', '.join(sorted(o.replace('-', '_') for o in known))})"
                )
    for path, v in sets:
        argv.append(f"--set={path}={_toml(v)}")
    return argv


def presets() -> List[str]:
    """The names of the built-in presets (``bernstein presets``)."""
    return list(_core.presets())


def experiments() -> List[tuple]:
    """The experiments of the registry: (key, label, what it shows)."""
    return list(_core.experiments())


class Trial:
    """One learning trial's time series, sampled at ``Run.t`` (SI units).

    ``x`` [m] and ``x_dot`` [m/s], shape (n, 2): the endpoint; ``q`` [rad] and ``q_dot``
    [rad/s], shape (n, 4): the joints; ``v`` [N], shape (n, 2): the feedforward this trial
    applied (v_{k-1}); ``v_next`` [N]: the signal learnt from it (v_k, eq. 41).
    """

    units = {"x": "m", "x_dot": "m/s", "q": "rad", "q_dot": "rad/s", "v": "N", "v_next": "N"}

    def __init__(self, d: Dict[str, Any]):
        self.trial: int = d["trial"]
        self.x: np.ndarray = d["x"]
        self.x_dot: np.ndarray = d["x_dot"]
        self.q: np.ndarray = d["q"]
        self.q_dot: np.ndarray = d["q_dot"]
        self.v: np.ndarray = d["v"]
        self.v_next: np.ndarray = d["v_next"]

    def __repr__(self) -> str:
        return f"Trial({self.trial}, {len(self.x)} samples)"


class Run:
    """A learning run (``bernstein run``): the trials of eq. (41) on the settings given.

    Series (numpy, SI units, ``units`` names them): ``t`` [s] shape (n,); ``x_d`` [m]
    (n, 2), the target curve; ``v_d`` [N] (n, 2) and ``q_d`` [rad] (n, 4), the ideal signal
    and motion of Section 4 (absent without one); ``trials``, a list of :class:`Trial`
    (as ``series=`` kept them); per trial, shape (trials,): ``rms_pos_err`` and
    ``max_pos_err`` [m], ``rms_v_err`` [N], ``rms_q_err`` [rad]. ``json`` is the document
    of ``bernstein run --json``; ``error`` why the run stopped early, if it did.
    """

    units = {
        "t": "s",
        "x_d": "m",
        "v_d": "N",
        "q_d": "rad",
        "rms_pos_err": "m",
        "max_pos_err": "m",
        "rms_v_err": "N",
        "rms_q_err": "rad",
    }

    def __init__(self, doc: str, arrays: Dict[str, Any]):
        self.json: Dict[str, Any] = _json.loads(doc)
        self.t: np.ndarray = arrays["t"]
        self.x_d: np.ndarray = arrays["x_d"]
        self.v_d: Optional[np.ndarray] = arrays.get("v_d")
        self.q_d: Optional[np.ndarray] = arrays.get("q_d")
        self.trials: List[Trial] = [Trial(d) for d in arrays["trials"]]
        metrics = self.json["trials"]

        def per_trial(key: str) -> np.ndarray:
            return np.array(
                [m.get(key) if m.get(key) is not None else np.nan for m in metrics], dtype=float
            )

        self.rms_pos_err = per_trial("rms_pos_err")
        self.max_pos_err = per_trial("max_pos_err")
        self.rms_v_err = per_trial("rms_v_err")
        self.rms_q_err = per_trial("rms_q_err")
        self.error: Optional[str] = self.json.get("error")

    def __repr__(self) -> str:
        e = self.rms_pos_err
        last = f", last RMS error {e[-1] * 1e3:.4g} mm" if len(e) else ""
        return f"Run({len(e)} trials{last})"


def run(
    preset: Optional[str] = None,
    config: Optional[str] = None,
    trials: int = 10,
    series: str = "all",
    progress: Progress = None,
    **overrides: Any,
) -> Run:
    """Learns ``trials`` trials by eq. (41) (``bernstein run``).

    ``preset``/``config``: the settings (default ``paper-alpha``); ``trials``: 1 ..= 10 000
    (``None``: the default, 10); ``overrides``: the command line's options (``kappa``,
    ``zeta1``, ``zeta0``, ``phi``, ``duration``, ``dt``, ``gravity``, ``compensation``,
    ``plant_error``, ``noise_x``, …; ``None`` leaves one out). ``series``: the trials whose
    time series are kept, ``"all"``, ``"last"`` or ``"none"`` (metrics are kept for every
    trial). ``progress``: a callable given the fraction done. Raises ``ValueError`` naming
    a wrong option or value, ``TypeError`` for a ``progress`` that cannot be called.

    ``robot="panda"`` (a shipped arm) or ``robot="my_arm.urdf"`` (with ``tip``, ``lock``,
    ``q0``, ``tip_offset``) runs on an arm from a robot description instead: the same as
    :func:`arm`, and its :class:`ArmRun` is returned (``series`` is then not used).
    """
    if overrides.get("robot") is not None:
        return arm(preset, config, progress, trials=trials, **overrides)
    _check_progress(progress)
    argv = _argv("run", {"preset": preset, "config": config, "trials": trials, **overrides})
    try:
        out = _core.run(argv, series, progress)
    except KeyboardInterrupt as e:
        # The trials that finished, as the command line keeps them.
        if getattr(e, "partial", None) is not None:
            e.partial = Run(**e.partial)
        raise
    return Run(**out)


class Result:
    """An experiment's result: ``json`` (the document of ``bernstein <key> --json``),
    ``summary`` (the command line's text), ``notes`` and ``failure`` (why it failed, if
    it did); ``series``, its time series as numpy arrays in SI units by name (``units``
    names each one's unit), also as attributes (``result.x``). ``result["name"]`` reads
    the JSON.

    The series: reach ``t``, ``q``, ``q_dot``, ``x``, ``x_dot``, ``speed``, ``energy``;
    geodesic ``s``, ``q``, ``x`` and ``reach_x``; variability ``endpoint_paths`` (cases,
    n, 2); contrast ``t``, ``q_ik``, ``x_ik``, ``q_arm``, ``x_arm``, ``torque``, ``x_d``;
    handwriting the last trial's ``x``, ``x_dot`` (n, 3), ``q``, ``force``, ``v``,
    ``sigma``."""

    def __init__(
        self,
        key: str,
        doc: str,
        summary: str,
        notes: Sequence[str],
        failure: Optional[str],
        series: Sequence[tuple] = (),
    ):
        self.key = key
        self.json: Dict[str, Any] = _json.loads(doc)
        self.summary = summary
        self.notes = list(notes)
        self.failure = failure
        self.series: Dict[str, np.ndarray] = {name: a for name, _, a in series}
        self.units: Dict[str, str] = {name: unit for name, unit, _ in series}

    def __getattr__(self, name: str) -> Any:
        series = self.__dict__.get("series", {})
        if name in series:
            return series[name]
        raise AttributeError(name)

    def __getitem__(self, name: str) -> Any:
        return self.json[name]

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.key!r})"


class Sweep(Result):
    """A gain map (``bernstein sweep``): ``x``, ``y`` the axes' values, ``x_name``,
    ``y_name`` their parameters; ``final_rms`` [m], ``trials_to`` and ``v_err`` [N] as 2-D
    arrays of shape (len(y), len(x)) (NaN where a cell has none)."""

    def __init__(self, *a: Any, **kw: Any):
        super().__init__(*a, **kw)
        axes = self.json["axes"]
        self.x = np.array(axes["x"]["values"], dtype=float)
        self.y = np.array(axes["y"]["values"], dtype=float)
        self.x_name = axes["x"]["name"]
        self.y_name = axes["y"]["name"]
        shape = (len(self.y), len(self.x))
        self.final_rms = np.full(shape, np.nan)
        self.trials_to = np.full(shape, np.nan)
        self.v_err = np.full(shape, np.nan)
        for c in self.json["cells"]:
            for grid, key in ((self.final_rms, "final_rms"), (self.trials_to, "trials_to"), (self.v_err, "v_err")):
                if c.get(key) is not None:
                    grid[c["iy"], c["ix"]] = c[key]


class Compare(Result):
    """ILC beside CMA-ES, PI², PI^BB and computed torque (``bernstein compare``):
    ``learners``, a dict by key (``ilc``, ``cmaes``, ``pi2``, ``pibb``, ``model``) of dicts
    with ``rollouts`` and ``rms_median``, ``rms_q25``, ``rms_q75`` [m] as arrays, and the
    JSON's other fields (``basis_fit``, v_d fitted in the basis, and ``basis_optimum``, the
    weights minimising the closed-loop error, [m])."""

    def __init__(self, *a: Any, **kw: Any):
        super().__init__(*a, **kw)
        self.learners: Dict[str, Dict[str, Any]] = {}
        for l in self.json["learners"]:
            d = dict(l)
            curve = l["curve"]
            d["rollouts"] = np.array([p["rollouts"] for p in curve], dtype=int)
            for k in ("rms_median", "rms_q25", "rms_q75"):
                d[k] = np.array([p[k] for p in curve], dtype=float)
            self.learners[l["key"]] = d


def _experiment(cls: type, key: str, preset: Optional[str], config: Optional[str], progress: Progress, options: Dict[str, Any]) -> Any:
    _check_progress(progress)
    argv = _argv(key, {"preset": preset, "config": config, **options})
    try:
        out = _core.experiment(key, argv, progress)
    except KeyboardInterrupt as e:
        # What finished (the gain map's cells), as the command line keeps it.
        if getattr(e, "partial", None) is not None:
            e.partial = cls(key, **e.partial)
        raise
    return cls(key, **out)


def reach(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> Result:
    """Reaching by the virtual spring-damper, eqs. (13)–(15) (``bernstein reach``);
    options as its command's (``target=(x, y)``, ``stiffness``, …) and the settings'."""
    return _experiment(Result, "reach", preset, config, progress, options)


def geodesic(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> Result:
    """The geodesic from q(0) to N_P', eqs. (6), (18), (19) (``bernstein geodesic``)."""
    return _experiment(Result, "geodesic", preset, config, progress, options)


def variability(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> Result:
    """Perturbed initial postures, Section 8 (``bernstein variability``; ``cases``,
    ``spread``, ``mode``, ``trials``, ``seed``)."""
    return _experiment(Result, "variability", preset, config, progress, options)


def contrast(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> Result:
    """Pseudo-inverse IK + computed torque, eqs. (9)–(10) (``bernstein contrast``)."""
    return _experiment(Result, "contrast", preset, config, progress, options)


def handwriting(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> Result:
    """Handwriting on a 3-D surface with pressing-force learning, Sections 7–8
    (``bernstein handwriting``; ``preset`` names a handwriting preset)."""
    return _experiment(Result, "handwriting", preset, config, progress, options)


class ArmRun(Result):
    """A run on an arm from a robot description (``bernstein arm``): per trial, shape
    (trials,), ``rms_pos_err`` and ``max_pos_err`` [m], ``rms_v_err`` [N], ``rms_q_err``
    [rad] (NaN where there is none); ``robot``, the JSON's account of the arm (its joints,
    tip, and every trial's joint excursions beyond their ranges, ``limits``); the last
    trial's series ``x``, ``x_dot`` (n, 3), ``q`` (n, dof), ``v`` (n, 3)."""

    def __init__(self, *a: Any, **kw: Any):
        super().__init__(*a, **kw)
        metrics = self.json["trials"]

        def per_trial(key: str) -> np.ndarray:
            return np.array(
                [m.get(key) if m.get(key) is not None else np.nan for m in metrics], dtype=float
            )

        self.rms_pos_err = per_trial("rms_pos_err")
        self.max_pos_err = per_trial("max_pos_err")
        self.rms_v_err = per_trial("rms_v_err")
        self.rms_q_err = per_trial("rms_q_err")
        self.robot: Dict[str, Any] = self.json["robot"]
        self.error: Optional[str] = self.json.get("error")


def arm(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, **options: Any) -> ArmRun:
    """The paper's controller and learning on any arm from a URDF or MJCF file
    (``bernstein arm``): ``robot`` (a shipped arm, ``panda``, ``human7``, ``planar4``,
    ``writing4``, ``planar3``, or a file), ``tip``, ``lock=["finger=0.02", …]``, ``q0``
    [deg], ``tip_offset``, ``trials`` and the gains (``kappa``, ``zeta1``, ``zeta0``,
    ``phi``); ``preset`` names an arm preset (``arm-panda``)."""
    return _experiment(ArmRun, "arm", preset, config, progress, options)


def _shared_out(cls: type, key: str, preset: Optional[str], config: Optional[str], progress: Progress, executor: Any, shards: Optional[int], options: Dict[str, Any]) -> Any:
    """``key`` shared out over ``executor`` (see :mod:`bernstein._sharded`)."""
    _check_progress(progress)
    argv = _argv(key, {"preset": preset, "config": config, **options})

    def result(parts: Dict[str, Any]) -> Any:
        parts = dict(parts)
        parts.pop("complete", None)
        return cls(key, **parts)

    return run_sharded(key, argv, executor, shards, progress, result)


def merge_shards(key: str, docs: Sequence[str]) -> Any:
    """The result of ``key`` (``"sweep"``, ``"compare"``) from the JSON documents of its
    shares (:func:`run_shard`'s, or the command line's ``--shard K/N --json``), as the call
    in one process returns it (a :class:`Sweep`, a :class:`Compare`); shares of another
    piece of work raise ``ValueError`` naming the field that differs."""
    cls = {"sweep": Sweep, "compare": Compare}.get(key)
    if cls is None:
        raise ValueError(f"`{key}`: only sweep and compare are shared out")
    parts = dict(_core.merge(key, list(docs)))
    parts.pop("complete", None)
    return cls(key, **parts)


def sweep(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, executor: Any = None, shards: Optional[int] = None, **options: Any) -> Sweep:
    """The gain map (``bernstein sweep``): ``x="kappa=1:100:log:16"``,
    ``y="phi=0.5:50:log:16"``, ``trials``, ``metric``, ``threshold``; on an arm from a
    file with ``robot="panda"`` (or a URDF/MJCF path) and ``tip``, ``tip_offset``,
    ``lock``, ``q0`` (``preset``/``config`` then name an arm preset). Ctrl-C stops it
    within one cell.

    ``executor``: the cells shared out over it in ``shards`` shares (every N-th cell a
    share; default 4 per worker), joined into the map one process computes, bit for bit.
    Ctrl-C cancels the shares not started (``partial``: the map of those finished); a
    share that raises is named with its cells in a :class:`ShardError` (``partial``: the
    others' map); a share lost with its worker is submitted once more."""
    if executor is not None:
        return _shared_out(Sweep, "sweep", preset, config, progress, executor, shards, options)
    return _experiment(Sweep, "sweep", preset, config, progress, options)


def compare(preset: Optional[str] = None, config: Optional[str] = None, progress: Progress = None, executor: Any = None, shards: Optional[int] = None, **options: Any) -> Compare:
    """Without reward (``bernstein compare``): ``learners="ilc,cmaes,pi2,pibb,model"``,
    ``budget``, ``seeds``, ``basis``, ``rollouts_per_update``, ``sigma0``, ``schedule``,
    ``decay`` (default: fitted to the budget, ``final_sigma``), ``reuse``,
    ``count="perturbed"``, ``no_basis_optimum=True``, and the world's options
    (``plant_error="mass=+20%"``, …); on an arm from a robot description with ``robot``
    (``tip``, ``lock``, ``q0``; ``preset`` then names an arm preset, ``arm-panda``; no
    ``model`` there).

    ``executor``: the (learner, seed) units shared out over it in ``shards`` shares, joined
    into the comparison one process computes, bit for bit (as :func:`sweep`)."""
    if executor is not None:
        return _shared_out(Compare, "compare", preset, config, progress, executor, shards, options)
    return _experiment(Compare, "compare", preset, config, progress, options)


def cmaes(
    f: Any,
    x0: Sequence[float],
    sigma0: float,
    seed: int = 1,
    ftarget: Optional[float] = None,
    max_evals: Optional[int] = None,
) -> Dict[str, Any]:
    """Minimises ``f`` by CMA-ES, the comparison's (Hansen's tutorial, arXiv:1604.00772:
    full covariance, cumulative step-size adaptation, default population λ = 4 + ⌊3 ln n⌋
    and weights), from ``x0`` with step size ``sigma0``, seeded by ``seed``.

    ``f``: a callable taking a numpy array and returning a float, or the name of a
    built-in test function (``"sphere"``, ``"ellipsoid"``, ``"rosenbrock"``, evaluated in
    Rust). It stops at a value at or below ``ftarget`` or after ``max_evals`` evaluations
    (default 1000 (n + 5)² / √λ, as pycma's). Returns a dict: ``x`` (the best point) and
    ``f`` (its value), ``evaluations`` (up to the one that reached ``ftarget``),
    ``generations``, ``reached``, the last ``mean`` and ``sigma``.

    >>> r = bernstein.cmaes("sphere", [1.0] * 5, 0.5, ftarget=1e-10)
    >>> r["reached"]
    True
    """
    return dict(_core.cmaes(f, [float(v) for v in x0], float(sigma0), int(seed), ftarget, max_evals))
