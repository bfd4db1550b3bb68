"""Parameter studies of the critical speed: one parameter and 2-D maps."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from railhunt import display
from railhunt.errors import RailhuntError
from railhunt.model.results import finite_list, to_dataframe
from railhunt.studies.parallel import map_tasks

__all__ = ["StudyResult", "MapResult", "study", "study_map", "values_from_range", "parameter_designs", "MAP_LIMIT"]

#: Largest 2-D map without --force.
MAP_LIMIT = 2500


#: The models the tasks use, by reference: the caller's own, so that forked workers inherit it loaded.
_MODELS: dict = {}


def _model(ref: str):
    if ref not in _MODELS:
        from railhunt.model.load import load_model

        if len(_MODELS) >= 8:
            _MODELS.clear()
        _MODELS[ref] = load_model(ref, allow_edited=True)  # the calling process has refused an edited module
    return _MODELS[ref]


def _evaluate(task) -> list[tuple]:
    """Critical speed of each design of a chunk: (status, speed, frequency, mode name, eigensolves, method)."""
    from railhunt.studies.batch import critical_rows, design_systems

    ref, preset, explicit, designs, options = task
    options = dict(options)
    row = options.pop("row_length", None) or len(designs)
    model = _model(ref)
    base = model.parameters(preset=preset, overrides=explicit)
    params = [base.updated(design, "study") for design in designs]  # derived defaults (c_g) follow each design
    systems = design_systems(model, params)
    out = []
    for i in range(0, len(systems), row):  # continuation restarts at each row of a map
        out.extend(critical_rows(systems[i : i + row], **options))
    return out


def _explicit(params) -> dict[str, float]:
    return {k: v for k, v in params.items() if params.sources[k] != "derived"}


def _preset(params) -> str:
    for s in params.sources.values():
        if s.startswith("preset "):
            return s[len("preset ") :]
    return next(iter(params.model.presets), None)


def evaluate(model, params, designs: list[dict], *, options: dict, **run) -> list[tuple]:
    """Critical speeds of many designs (each a dict of overrides), in order, in parallel if asked."""
    for d in designs[:1]:
        for name in d:
            model.parameter_info(name)
    base = (model.ref, _preset(params), _explicit(params))
    tasks, start = [], 0
    for size in _chunk_sizes(len(designs), options, os.cpu_count() or 1):
        tasks.append((*base, designs[start : start + size], options))
        start += size
    if model.ref:
        _MODELS[model.ref] = model  # the caller's model: a forked worker need not load it again
    results = map_tasks(_evaluate, tasks, **run)
    return [row for chunk_rows in results for row in chunk_rows]


def _chunk_sizes(n: int, options: dict, cores: int) -> list[int]:
    """The designs per task: the same chunks however the tasks run (serial, process pool, Dask).

    With continuation, one task per core (its first design marched, the others continued), at least
    25 designs so that continuation has neighbours, whole rows of a map. Independent designs: up to
    200, at the end a quarter of each core's share of what is left, down to 25.
    """
    row = options.get("row_length")
    if options.get("continuation") or row:
        per_core = 1 if options.get("continuation") else 4
        chunk = max(1, min(200, max(25, math.ceil(n / (per_core * cores)))))
        if row:
            chunk = max(row, chunk // row * row)  # whole rows per task
        return [min(chunk, n - i) for i in range(0, n, chunk)]
    sizes, left = [], n
    while left > 0:
        sizes.append(min(left, max(25, min(200, math.ceil(left / (4 * cores))))))
        left -= sizes[-1]
    return sizes


def values_from_range(start: float, stop: float, n: int, name: str = "range") -> np.ndarray:
    """n values from start to stop, checked.

    Parameters
    ----------
    start, stop : float
        Ends of the range (SI), included.
    n : int
        Number of values (at least 2).
    name : str
        What the error messages call the range.

    Returns
    -------
    numpy.ndarray
        ``numpy.linspace(start, stop, n)``.
    """
    if int(n) != n or n < 2:
        raise RailhuntError(f"{name}: N must be a whole number of at least 2, got {n!r}")
    if not (math.isfinite(start) and math.isfinite(stop)):
        raise RailhuntError(f"{name}: start and stop must be finite, got {start!r} and {stop!r}")
    if stop <= start:
        raise RailhuntError(f"{name}: the range is empty or reversed (start {start:g} >= stop {stop:g})")
    return np.linspace(start, stop, int(n))


def parameter_designs(model, params, name: str, values) -> tuple[np.ndarray, list]:
    """The designs of a one-parameter study: ``params`` with ``name`` at each value, derived defaults following.

    The one place a study turns its values into parameter sets (:func:`study`, the comfort study,
    ``railhunt curving --vary``).

    Parameters
    ----------
    model : Model
        The model; an unknown ``name`` is refused with the nearest known name.
    params : Parameters
        The base parameter set.
    name : str
        The parameter to vary.
    values : sequence
        SI numbers or strings with units (``"300 kN/m"``), each checked against the parameter's limits.

    Returns
    -------
    values : numpy.ndarray
        The values in SI.
    designs : list of Parameters
        One parameter set per value (derived defaults such as c_g recomputed).

    Examples
    --------
    >>> import railhunt
    >>> m = railhunt.load_model("coach17")
    >>> values, designs = parameter_designs(m, m.parameters(), "kox", ["250 kN/m", 3e5])
    >>> values.tolist(), designs[1]["kox"]
    ([250000.0, 300000.0], 300000.0)
    """
    model.parameter_info(name)
    values = list(values)
    if not values:
        raise RailhuntError(f"study of {name!r}: no values given")
    designs = [params.updated({name: v}, "study") for v in values]  # units and limits, named
    return np.array([float(p[name]) for p in designs]), designs


@dataclass(frozen=True, eq=False)
class StudyResult:
    """Critical speed against one parameter.

    Attributes
    ----------
    parameter, unit : str
        The parameter and its unit.
    values : numpy.ndarray
        Its values, SI.
    critical_speed : numpy.ndarray
        m/s, NaN where stable up to vmax.
    frequency_hz : numpy.ndarray
        Frequency of the critical mode, Hz.
    mode, status : list of str
        The critical mode's name and the status of each design.
    eigensolves : int
        Eigen-decompositions the study took.
    settings : dict
        The study's settings (method, range, continuation).
    """

    parameter: str
    unit: str
    values: np.ndarray
    critical_speed: np.ndarray  # m/s, nan where stable up to vmax
    frequency_hz: np.ndarray
    mode: list[str]
    status: list[str]
    eigensolves: int
    settings: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        return display.study_text(self)

    def _repr_html_(self) -> str:
        return display.study_html(self)

    def to_dict(self) -> dict:
        """The study as JSON-ready numbers (NaN as None)."""
        return {
            "parameter": self.parameter,
            "unit": self.unit,
            "values": [float(x) for x in self.values],
            "critical_speed": finite_list(self.critical_speed),
            "critical_speed_kmh": finite_list(self.critical_speed * 3.6),
            "frequency_hz": finite_list(self.frequency_hz),
            "mode": self.mode,
            "status": self.status,
            "eigensolves": self.eigensolves,
            "settings": self.settings,
        }

    def to_dataframe(self):
        """One row per value of the parameter (needs pandas)."""
        return to_dataframe(
            {
                self.parameter: self.values,
                "critical_speed_m_per_s": self.critical_speed,
                "frequency_hz": self.frequency_hz,
                "mode": self.mode,
                "status": self.status,
            }
        )


def study(
    model,
    params,
    name: str,
    values,
    *,
    vmin: float = 1.0,
    vmax: float = 150.0,
    step: float = 0.5,
    tol: float | None = None,
    method: str = "adaptive",
    continuation: bool = True,
    **run,
) -> StudyResult:
    """The critical speed for each value of parameter ``name``.

    Parameters
    ----------
    model, params
        A :class:`~railhunt.model.Model` and the base :class:`~railhunt.parameters.Parameters`.
    name : str
        The parameter to vary; each design changes it alone (derived defaults such as c_g follow).
    values : sequence
        SI numbers or strings with units (``"300 kN/m"``).
    vmin, vmax, step, tol : float
        Passed to :func:`railhunt.critical_speed`.
    method : {"adaptive", "exact", "sweep"}
        The method of :func:`railhunt.critical_speed` for each design.
    continuation : bool
        Start each design from its neighbour's crossing (:mod:`railhunt.studies.batch`); the
        designs where that fails are searched by ``method``.
    **run
        ``workers`` (a local Dask cluster), ``scheduler`` (an existing one), ``serial`` or
        ``progress``, for :func:`railhunt.parallel.map_tasks`; by default all local cores.

    Returns
    -------
    StudyResult

    Examples
    --------
    >>> import railhunt
    >>> m = railhunt.load_model("coach17")
    >>> r = study(m, m.parameters(), "kox", ["250 kN/m", "300 kN/m"], serial=True)
    >>> [round(float(v), 2) for v in r.critical_speed]
    [23.93, 25.89]
    """
    checked, _ = parameter_designs(model, params, name, values)
    options = {"vmin": vmin, "vmax": vmax, "step": step, "tol": tol, "method": method, "continuation": continuation}
    rows = evaluate(model, params, [{name: float(v)} for v in checked], options=options, **run)
    return StudyResult(
        parameter=name,
        unit=model.parameter_table[name].unit,
        values=checked,
        critical_speed=np.array([r[1] for r in rows]),
        frequency_hz=np.array([r[2] for r in rows]),
        mode=[r[3] for r in rows],
        status=[r[0] for r in rows],
        eigensolves=int(sum(r[4] for r in rows)),
        settings={**options, "model": model.name},
    )


@dataclass(frozen=True, eq=False)
class MapResult:
    """Critical speed over a grid of two parameters: ``critical_speed[i, j]`` at (values1[i], values2[j]).

    Attributes
    ----------
    parameters, units : tuple of str
        The two parameters and their units.
    values1, values2 : numpy.ndarray
        Their values, SI.
    critical_speed : numpy.ndarray
        (values1, values2), m/s; NaN where stable up to vmax.
    eigensolves : int
        Eigen-decompositions the map took.
    base : tuple of float
        The parameters' values in the base set, SI.
    """

    parameters: tuple[str, str]
    units: tuple[str, str]
    values1: np.ndarray
    values2: np.ndarray
    critical_speed: np.ndarray
    eigensolves: int
    base: tuple[float, float]

    def to_dict(self) -> dict:
        """The map as JSON-ready numbers (NaN as None)."""
        return {
            "parameters": list(self.parameters),
            "units": list(self.units),
            "values1": self.values1.tolist(),
            "values2": self.values2.tolist(),
            "critical_speed": [finite_list(row) for row in self.critical_speed],
            "eigensolves": self.eigensolves,
        }

    def to_dataframe(self):
        """One row per design, in long form: p1, p2, critical speed (needs pandas)."""
        a, b = np.meshgrid(self.values1, self.values2, indexing="ij")
        return to_dataframe(
            {
                self.parameters[0]: a.ravel(),
                self.parameters[1]: b.ravel(),
                "critical_speed_m_per_s": self.critical_speed.ravel(),
            }
        )


def study_map(
    model,
    params,
    p1: str,
    values1,
    p2: str,
    values2,
    *,
    force: bool = False,
    vmin: float = 1.0,
    vmax: float = 150.0,
    step: float = 2.0,
    tol: float | None = None,
    method: str = "adaptive",
    continuation: bool = True,
    workers: int | None = None,
    scheduler: str | None = None,
    serial: bool = False,
    progress: bool | None = None,
) -> MapResult:
    """Critical speed over the grid values1 x values2 of parameters p1 and p2.

    Parameters
    ----------
    model, params
        A :class:`~railhunt.model.Model` and the base parameters.
    p1, p2 : str
        The two parameters (different).
    values1, values2 : sequence of float
        Their values, SI.
    force : bool
        Allow more than :data:`MAP_LIMIT` designs.
    vmin, vmax, step, tol : float
        Passed to :func:`railhunt.critical_speed` (``step`` is the sweep's, for ``method="sweep"``).
    method : {"adaptive", "exact", "sweep"}
        The method of :func:`railhunt.critical_speed`.
    continuation : bool
        Along each row (values2), start from the neighbour's crossing (:mod:`railhunt.studies.batch`).
    workers, scheduler, serial, progress
        How to run the designs, as for :func:`railhunt.studies.parallel.map_tasks`.

    Returns
    -------
    MapResult
        ``critical_speed[i, j]`` at (values1[i], values2[j]).
    """
    for name in (p1, p2):
        model.parameter_info(name)
    if p1 == p2:
        raise RailhuntError(f"a map needs two different parameters, got {p1!r} twice")
    n = len(values1) * len(values2)
    if n > MAP_LIMIT and not force:
        raise RailhuntError(f"a map of {n} designs is more than {MAP_LIMIT}; pass --force to run it")
    run = {"workers": workers, "scheduler": scheduler, "serial": serial, "progress": progress}
    options = {"vmin": vmin, "vmax": vmax, "step": step, "tol": tol}
    options.update(method=method, continuation=continuation, row_length=len(values2))
    designs = [{p1: float(a), p2: float(b)} for a in values1 for b in values2]
    for d in designs[:1] + designs[-1:]:
        params.updated(d, "map")
    rows = evaluate(model, params, designs, options=options, **run)
    grid = np.array([r[1] for r in rows]).reshape(len(values1), len(values2))
    return MapResult(
        (p1, p2),
        (model.parameter_table[p1].unit, model.parameter_table[p2].unit),
        np.asarray(values1, dtype=float),
        np.asarray(values2, dtype=float),
        grid,
        int(sum(r[4] for r in rows)),
        (params[p1], params[p2]),
    )
