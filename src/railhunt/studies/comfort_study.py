"""Parameter studies of ride comfort: a comfort index at one speed on one track against one parameter.

The output is :func:`railhunt.comfort.comfort_output` (Sperling's Wz, EN 12299 C_Cy, the rms floor
acceleration, ...) of each design, so an engineer sees the trade-off between stability and comfort
(``railhunt study rho_cy --range ... --output wz --speed 20 --track erri-low``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from railhunt.comfort.ride import COMFORT_OUTPUTS, comfort_output
from railhunt.errors import RailhuntError
from railhunt.model.results import finite_list
from railhunt.response.spectra import track_spectrum

__all__ = ["ComfortStudyResult", "comfort_study", "OUTPUT_UNITS"]

#: SI unit of each comfort output.
OUTPUT_UNITS = {"wz": "1", "cc_y": "m/s^2", "cc_y_p95": "m/s^2", "n_mv_lateral": "1", "rms_acceleration": "m/s^2"}


@dataclass(frozen=True, eq=False)
class ComfortStudyResult:
    """A comfort output against one parameter, at one speed on one track (NaN where the design is unstable).

    Attributes
    ----------
    parameter, unit : str
        The parameter and its unit.
    values : numpy.ndarray
        Its values, SI.
    output, output_unit : str
        The comfort output (``"wz"``, ``"cc_y"``, ...) and its unit.
    value : numpy.ndarray
        The output at each value (NaN where the design is unstable).
    speed : float
        Speed, m/s.
    track : str
        The track spectrum.
    settings : dict
        The study's settings.
    """

    parameter: str
    unit: str
    values: np.ndarray
    output: str
    output_unit: str
    value: np.ndarray
    speed: float
    track: str
    settings: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The study as JSON-ready numbers (NaN as None)."""
        return {
            "parameter": self.parameter,
            "unit": self.unit,
            "values": [float(x) for x in self.values],
            "output": self.output,
            "output_unit": self.output_unit,
            self.output: finite_list(self.value),
            "speed": self.speed,
            "track": self.track,
            "settings": self.settings,
        }


def comfort_study(model, params, name: str, values, output: str, speed: float, track: str = "erri-low"):
    """The comfort output ``output`` at ``speed`` (m/s) on ``track`` for each value of parameter ``name``.

    Parameters
    ----------
    model, params
        A :class:`~railhunt.model.Model` and the base parameters.
    name : str
        The parameter to vary (derived defaults follow it).
    values : sequence
        SI numbers or strings with units.
    output : str
        One of ``railhunt.comfort.ride.COMFORT_OUTPUTS`` (``wz``, ``cc_y``, ``rms_acceleration``, ...).
    speed : float
        m/s.
    track : str
        A track spectrum name (``erri-low``, ``erri-high``, ``fra-1``..``fra-6``) or a PSD CSV.

    Returns
    -------
    ComfortStudyResult

    Examples
    --------
    >>> import railhunt
    >>> m = railhunt.load_model("coach17")
    >>> r = comfort_study(m, m.parameters(), "kox", ["250 kN/m", "300 kN/m"], "wz", 15.0)
    >>> r.value.shape
    (2,)
    """
    if output not in COMFORT_OUTPUTS:
        raise RailhuntError(f"unknown comfort output {output!r} (outputs: {', '.join(COMFORT_OUTPUTS)})")
    if not (np.isfinite(speed) and speed > 0):
        raise RailhuntError(f"--speed must be a positive speed for a comfort study (got {speed!r} m/s)")
    from railhunt.studies.study import parameter_designs

    checked, designs = parameter_designs(model, params, name, values)
    spectrum = track_spectrum(track)  # checked once, named in the error
    out = np.array([comfort_output(model, p, output, float(speed), spectrum) for p in designs])
    return ComfortStudyResult(
        parameter=name,
        unit=model.parameter_table[name].unit,
        values=checked,
        output=output,
        output_unit=OUTPUT_UNITS.get(output, "1"),
        value=out,
        speed=float(speed),
        track=spectrum.name,
        settings={"model": model.name},
    )
