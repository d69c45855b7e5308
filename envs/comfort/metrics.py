"""ISO 2631-1:1997 metrics on already frequency-weighted signals.

Every function takes arrays of any leading shape with time on ``axis`` (default: the last axis) and
reduces that axis; sampling rates ``fs`` are in Hz, accelerations in m/s² (rad/s² for We-weighted
rotations). The definitions and their discrete forms are those of
``spec/iso2631_and_sickness_models.md`` §3.1 (time-domain metrics), §3.2 (axis multiplying factors),
§3.3 (Annex C comfort reactions) and Annex D (motion sickness dose value).

Discretisation (Δt = 1/fs): integrals are rectangle sums, ∫ x dt ≈ Σ x[n] Δt; the linear running
r.m.s. averages the last M = round(τ·fs) samples; the exponential running mean square is
y[n] = α y[n−1] + (1 − α) a[n]², α = e^{−Δt/τ}, exact for sample-and-hold input. Both running forms
take the signal as zero before its first sample.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from scipy.signal import lfilter

RUNNING_RMS_METHODS = ("linear", "exponential")

# ISO 2631-1 §6.2.1 and §6.3.3 eqs. (6)-(7) [R]: above these ratios the basic r.m.s. method underestimates.
CREST_FACTOR_LIMIT = 9.0
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75

# eVDV = 1.4 a_w T^¼ (BS 6841 practice, valid for crest factors below 6) [V: S6].
EVDV_FACTOR = 1.4

# ISO 2631-1 Annex D [R]: percentage who may vomit = K_m · MSDV_z, K_m ≈ 1/3 % per m/s^1.5.
VOMITING_KM_MIXED_POPULATION = 1.0 / 3.0


def check_sampling_rate(fs: float) -> float:
    """``fs`` as a float, or a ValueError naming it unless it is a finite rate > 0 Hz."""
    if not (isinstance(fs, (int, float, np.integer, np.floating)) and math.isfinite(fs) and fs > 0):
        raise ValueError(f"fs must be a finite sampling rate > 0 Hz, got {fs!r}")
    return float(fs)


def check_integration_time(tau: float) -> float:
    """``tau`` as a float, or a ValueError naming it unless it is a finite time > 0 s."""
    if not (isinstance(tau, (int, float, np.integer, np.floating)) and math.isfinite(tau) and tau > 0):
        raise ValueError(f"tau must be a finite integration time > 0 s, got {tau!r}")
    return float(tau)


def _time_last(signal, axis: int, name: str) -> np.ndarray:
    """``signal`` as a float array with its time axis moved last; rejects empty and non-finite input."""
    array = np.asarray(signal, dtype=float)
    if array.ndim == 0:
        raise ValueError(f"{name} must be an array with a time axis, got a scalar")
    if not -array.ndim <= axis < array.ndim:
        raise ValueError(f"axis {axis} is out of range for {name} with {array.ndim} dimension(s)")
    array = np.moveaxis(array, axis, -1)
    if array.shape[-1] == 0:
        raise ValueError(f"{name} is empty along its time axis (axis={axis}); at least one sample is needed")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return array


def _ratio(numerator: np.ndarray, denominator: np.ndarray) -> np.ndarray:
    """numerator / denominator, NaN where the denominator is zero (an all-zero signal has no ratio)."""
    numerator, denominator = np.broadcast_arrays(np.asarray(numerator, float), np.asarray(denominator, float))
    out = np.full(numerator.shape, np.nan)
    np.divide(numerator, denominator, out=out, where=denominator > 0)
    return out[()] if out.ndim == 0 else out


def rms(a_w, axis: int = -1) -> np.ndarray:
    """Weighted r.m.s. a_w = [(1/T) ∫ a_w² dt]^½ (ISO 2631-1 §6.2.1, eq. 1), in the signal's unit."""
    a = _time_last(a_w, axis, "a_w")
    return np.sqrt(np.mean(a * a, axis=-1))


def running_mean_square(a_w, fs: float, tau: float = 1.0, method: str = "linear", axis: int = -1) -> np.ndarray:
    """Running mean square of ``a_w`` (same shape as the input; square it back with :func:`running_rms`).

    Parameters
    ----------
    a_w : array_like
        Weighted signal, time on ``axis``.
    fs : float
        Sampling rate in Hz.
    tau : float
        Integration time τ in s (ISO "slow": 1 s).
    method : {"linear", "exponential"}
        ``"linear"``: mean of a_w² over the last M = round(τ fs) samples (ISO 2631-1 eq. 3), samples before
        the record counted as zero; ``"exponential"``: y[n] = α y[n−1] + (1 − α) a_w[n]², α = e^{−Δt/τ},
        y[−1] = 0 (ISO 2631-1 §6.3.1, spec §3.1).
    axis : int
        Time axis.
    """
    fs, tau = check_sampling_rate(fs), check_integration_time(tau)
    if method not in RUNNING_RMS_METHODS:
        raise ValueError(f"method must be one of {RUNNING_RMS_METHODS}, got {method!r}")
    a = _time_last(a_w, axis, "a_w")
    squared = a * a
    if method == "exponential":
        alpha = math.exp(-1.0 / (fs * tau))
        mean_square = lfilter([1.0 - alpha], [1.0, -alpha], squared, axis=-1)  # spec §3.1, discrete form
    else:
        window = round(tau * fs)
        if window < 1:
            raise ValueError(f"tau·fs = {tau * fs:g} rounds to 0 samples; the linear window needs tau >= 0.5/fs")
        cumulative = np.cumsum(squared, axis=-1)
        lagged = np.zeros_like(cumulative)
        lagged[..., window:] = cumulative[..., :-window]
        # Differences of a cumulative sum can dip a few ulps below zero on silent stretches.
        mean_square = np.maximum(cumulative - lagged, 0.0) / window
    return np.moveaxis(mean_square, -1, axis)


def running_rms(a_w, fs: float, tau: float = 1.0, method: str = "linear", axis: int = -1) -> np.ndarray:
    """Running r.m.s. (ISO 2631-1 §6.3.1, eqs. 3-4): square root of :func:`running_mean_square`."""
    return np.sqrt(running_mean_square(a_w, fs, tau=tau, method=method, axis=axis))


def mtvv(a_w, fs: float, tau: float = 1.0, method: str = "linear", axis: int = -1) -> np.ndarray:
    """Maximum transient vibration value: the maximum over time of :func:`running_rms` (ISO 2631-1 eq. 5)."""
    return np.max(running_rms(a_w, fs, tau=tau, method=method, axis=axis), axis=axis)


def vdv(a_w, fs: float, axis: int = -1) -> np.ndarray:
    """Vibration dose value VDV = (Σ a_w⁴ Δt)^¼ in m/s^1.75 (ISO 2631-1 §6.3.2, eq. 8)."""
    fs = check_sampling_rate(fs)
    a = _time_last(a_w, axis, "a_w")
    return np.sum(a**4, axis=-1) ** 0.25 / fs**0.25


def evdv(a_w_rms, duration: float) -> np.ndarray:
    """Estimated VDV = 1.4 · a_w · T^¼ in m/s^1.75 from the r.m.s. a_w (m/s²) over ``duration`` T (s).

    Valid for crest factors below 6 only (BS 6841 practice; spec §3.1).
    """
    a = np.asarray(a_w_rms, dtype=float)
    if np.any(~np.isfinite(a)) or np.any(a < 0):
        raise ValueError("a_w_rms must be finite and >= 0 m/s²")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a finite time > 0 s, got {duration!r}")
    return EVDV_FACTOR * a * duration**0.25


def crest_factor(a_w, axis: int = -1) -> np.ndarray:
    """Crest factor max|a_w| / a_w,rms (ISO 2631-1 §6.2.1); NaN for an all-zero signal."""
    a = _time_last(a_w, axis, "a_w")
    return _ratio(np.max(np.abs(a), axis=-1), np.sqrt(np.mean(a * a, axis=-1)))


@dataclass(frozen=True, eq=False)
class BasicMethodCheck:
    """Ratios that decide whether the basic r.m.s. method suffices (ISO 2631-1 §6.2.1, §6.3.3).

    Attributes
    ----------
    crest_factor : ndarray
        max|a_w| / a_w.
    mtvv_ratio : ndarray
        MTVV / a_w (ISO 2631-1 eq. 6).
    vdv_ratio : ndarray
        VDV / (a_w T^¼) (ISO 2631-1 eq. 7).
    """

    crest_factor: np.ndarray
    mtvv_ratio: np.ndarray
    vdv_ratio: np.ndarray

    @property
    def crest_factor_exceeded(self) -> np.ndarray:
        """Crest factor above 9."""
        return np.asarray(self.crest_factor) > CREST_FACTOR_LIMIT

    @property
    def mtvv_ratio_exceeded(self) -> np.ndarray:
        """MTVV / a_w above 1.5."""
        return np.asarray(self.mtvv_ratio) > MTVV_RATIO_LIMIT

    @property
    def vdv_ratio_exceeded(self) -> np.ndarray:
        """VDV / (a_w T^¼) above 1.75."""
        return np.asarray(self.vdv_ratio) > VDV_RATIO_LIMIT

    @property
    def insufficient(self) -> np.ndarray:
        """True where any of the three limits is exceeded: report MTVV or VDV besides a_w."""
        return self.crest_factor_exceeded | self.mtvv_ratio_exceeded | self.vdv_ratio_exceeded


def basic_method_insufficient(
    a_w, fs: float, tau: float = 1.0, method: str = "linear", axis: int = -1
) -> BasicMethodCheck:
    """Crest factor, MTVV and VDV ratios of ``a_w`` and the flags that the basic method is insufficient.

    Ratios are NaN (and flags False) for an all-zero signal. ``tau`` and ``method`` choose the running
    r.m.s. used for MTVV.
    """
    fs = check_sampling_rate(fs)
    a = _time_last(a_w, axis, "a_w")
    a_rms = rms(a)
    duration = a.shape[-1] / fs
    return BasicMethodCheck(
        crest_factor=crest_factor(a),
        mtvv_ratio=_ratio(mtvv(a, fs, tau=tau, method=method), a_rms),
        vdv_ratio=_ratio(vdv(a, fs), a_rms * duration**0.25),
    )


def msdv(a_wf, fs: float, axis: int = -1) -> np.ndarray:
    """Motion sickness dose value MSDV = (Σ a_wf² Δt)^½ in m/s^1.5 (ISO 2631-1 Annex D, eq. D.1).

    ``a_wf`` is the Wf-weighted vertical acceleration (m/s²).
    """
    fs = check_sampling_rate(fs)
    a = _time_last(a_wf, axis, "a_wf")
    return np.sqrt(np.sum(a * a, axis=-1) / fs)


def vomiting_incidence(msdv_value, km: float = VOMITING_KM_MIXED_POPULATION) -> np.ndarray:
    """Percentage of people who may vomit, K_m · MSDV_z (ISO 2631-1 Annex D, eq. D.2).

    Parameters
    ----------
    msdv_value : array_like
        MSDV_z in m/s^1.5 (>= 0).
    km : float
        K_m in % per m/s^1.5; 1/3 for a mixed population of unadapted adult men and women.

    Returns
    -------
    ndarray
        Percent. The relation is the standard's linear one and is not clipped at 100 %: the standard
        states it for exposures of up to about 6 h, where it stays well below that.
    """
    value = np.asarray(msdv_value, dtype=float)
    if np.any(~np.isfinite(value)) or np.any(value < 0):
        raise ValueError("msdv_value must be finite and >= 0 m/s^1.5")
    if not (math.isfinite(km) and km > 0):
        raise ValueError(f"km must be a finite factor > 0 %/(m/s^1.5), got {km!r}")
    return km * value


@dataclass(frozen=True)
class AxisFactor:
    """Frequency weighting and multiplying factor k of one measuring axis (ISO 2631-1 §8.2, Table 1).

    ``k`` is dimensionless for translations; for rotations it is in m/rad, so k · a_w (rad/s²) is in m/s².
    """

    weighting: str
    k: float


LOCATIONS = ("seat", "backrest", "floor")
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
ROTATION_AXES = ("roll", "pitch", "yaw")


def _preset(entries: dict[str, tuple[str, float]]) -> Mapping[str, AxisFactor]:
    return MappingProxyType({name: AxisFactor(weighting, k) for name, (weighting, k) in entries.items()})


# Axis names are "<location>_<axis>"; "floor" is the ISO "feet" measuring point of a seated person.
TOTAL_VALUE_PRESETS: Mapping[str, Mapping[str, AxisFactor]] = MappingProxyType(
    {
        # ISO 2631-1 §8.2.3 comfort, seated, all twelve axes (spec §3.2) [R].
        "iso_comfort": _preset(
            {
                "seat_x": ("Wd", 1.0), "seat_y": ("Wd", 1.0), "seat_z": ("Wk", 1.0),
                "seat_roll": ("We", 0.63), "seat_pitch": ("We", 0.40), "seat_yaw": ("We", 0.20),
                "backrest_x": ("Wc", 0.8), "backrest_y": ("Wd", 0.5), "backrest_z": ("Wd", 0.4),
                "floor_x": ("Wk", 0.25), "floor_y": ("Wk", 0.25), "floor_z": ("Wk", 0.4),
            }
        ),
        # ISO 2631-1 §7.2.3 health, seat surface (spec §3.2) [V: S5].
        "health": _preset({"seat_x": ("Wd", 1.4), "seat_y": ("Wd", 1.4), "seat_z": ("Wk", 1.0)}),
        # Eight axes of the bus/floating-bridge report (spec bus13dof.md, "ISO 2631-1 multiplying factors").
        "bus_study": _preset(
            {
                "floor_z": ("Wk", 0.40), "floor_y": ("Wk", 0.25),
                "backrest_z": ("Wd", 0.40), "backrest_y": ("Wd", 0.50),
                "seat_z": ("Wk", 1.0), "seat_y": ("Wd", 1.0),
                "seat_roll": ("We", 0.63), "seat_pitch": ("We", 0.40),
            }
        ),
    }
)


def resolve_preset(factors: str | Mapping[str, AxisFactor]) -> Mapping[str, AxisFactor]:
    """A preset by name (see :data:`TOTAL_VALUE_PRESETS`) or a mapping axis name -> :class:`AxisFactor`."""
    if isinstance(factors, str):
        if factors not in TOTAL_VALUE_PRESETS:
            raise ValueError(f"unknown multiplying-factor preset {factors!r}; known: {', '.join(TOTAL_VALUE_PRESETS)}")
        return TOTAL_VALUE_PRESETS[factors]
    for name, factor in factors.items():
        if not isinstance(factor, AxisFactor):
            raise ValueError(f"factors[{name!r}] must be an AxisFactor(weighting, k), got {factor!r}")
    return factors


def total_value(rms_by_axis: Mapping[str, object], factors: str | Mapping[str, AxisFactor] = "iso_comfort",
                *, allow_missing: bool = False) -> np.ndarray:
    """Total vibration value a_v = (Σ_i k_i² a_w,i²)^½ in m/s² (ISO 2631-1 §6.5, eq. 9; spec §3.2).

    Over several measuring points this is the root-sum-of-squares of the point values, so passing the axes
    of one location gives that point's value and passing all axes gives the overall value.

    Parameters
    ----------
    rms_by_axis : mapping
        Axis name (``"seat_z"``, ``"seat_roll"``, ...) -> weighted r.m.s. (m/s², rad/s² for rotations),
        scalars or arrays of one broadcastable shape. Each axis must use the weighting its preset names.
    factors : str or mapping
        Preset name from :data:`TOTAL_VALUE_PRESETS` or a mapping axis -> :class:`AxisFactor`.
    allow_missing : bool
        If False, every axis of the preset must be given; if True, absent axes count as not measured.
    """
    preset = resolve_preset(factors)
    unknown = sorted(set(rms_by_axis) - set(preset))
    if unknown:
        raise ValueError(f"axes {unknown} are not in the multiplying-factor set; accepted: {', '.join(preset)}")
    missing = [name for name in preset if name not in rms_by_axis]
    if missing and not allow_missing:
        raise ValueError(f"axes {missing} of the multiplying-factor set are missing (pass allow_missing=True)")
    if not rms_by_axis:
        raise ValueError("rms_by_axis is empty; give at least one axis")
    total_square = 0.0
    for name, value in rms_by_axis.items():  # a handful of named axes, each value may be batched over N
        a = np.asarray(value, dtype=float)
        if np.any(~np.isfinite(a)) or np.any(a < 0):
            raise ValueError(f"rms_by_axis[{name!r}] must be finite and >= 0")
        total_square = total_square + (preset[name].k * a) ** 2  # ISO 2631-1 eq. 9
    return np.sqrt(total_square)


# ISO 2631-1 Annex C.2.3, public transport (spec §3.3) [R]: (label, lower edge, upper edge) in m/s².
# The bands overlap on purpose; a value belongs to every band with lower <= a_v < upper.
COMFORT_BANDS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)
_BAND_LOWER_EDGES = np.array([lower for _, lower, _ in COMFORT_BANDS[1:]])


@dataclass(frozen=True)
class ComfortReactions:
    """Annex C reactions that apply to one a_v and its monotone comfort index.

    Attributes
    ----------
    labels : tuple of str
        Every Annex C reaction whose band [lower, upper) contains a_v (one or two, the bands overlap).
    index : int
        :func:`comfort_index` of a_v, 0 (not uncomfortable) to 5 (extremely uncomfortable).
    """

    labels: tuple[str, ...]
    index: int


def comfort_index(a_v) -> np.ndarray:
    """Monotone comfort index: the number of Annex C band lower edges (0.315, 0.5, 0.8, 1.25, 2 m/s²) at or
    below a_v, i.e. the position 0-5 in :data:`COMFORT_BANDS` of the most severe reaction that applies.

    Vectorised over any shape of a_v (m/s², >= 0).
    """
    a = np.asarray(a_v, dtype=float)
    if np.any(~np.isfinite(a)) or np.any(a < 0):
        raise ValueError("a_v must be finite and >= 0 m/s²")
    return np.searchsorted(_BAND_LOWER_EDGES, a, side="right")


def comfort_band(a_v: float) -> ComfortReactions:
    """Annex C comfort reactions for one overall value a_v in m/s² (ISO 2631-1 Annex C.2.3, spec §3.3)."""
    array = np.asarray(a_v, dtype=float)
    if array.ndim != 0:
        raise ValueError(f"comfort_band takes one a_v value, got shape {array.shape}; use comfort_index for arrays")
    value = float(array)
    index = int(comfort_index(value))
    labels = tuple(label for label, lower, upper in COMFORT_BANDS if lower <= value < upper)
    return ComfortReactions(labels=labels, index=index)
