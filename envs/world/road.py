"""ISO 8608 road profiles along a route: two coherent wheel tracks, generated online in spatial chunks.

Model (spec/excitation.md, "Road roughness"):

* Displacement PSD of each track G_d(n) = G_d(n0) (n / n0)^−w, n0 = 0.1 cycles/m, w = 2, over
  0.011–2.83 cycles/m (ISO 8608:2016); G_d(n0) follows the route's surface at s (class geometric means,
  or the equivalent level of a named rough section, ``configs/road_surfaces.yaml``).
* Left/right tracks z_L = z_m + z_h, z_R = z_m − z_h from independent mean and half-difference tracks
  with S_m = S (1 + ρ)/2, S_h = S (1 − ρ)/2 and ρ(n) = x K1(x), x = 2π n B (B the track width, isotropic
  surface with w = 2; vehicle_bridge_params.md §4.2).
* Generation by harmonic superposition z(x) = Σ_i a_i cos(2π n_i x − φ_i) (vehicle_bridge_params.md §4.2)
  with H log-spaced spatial frequencies n_i (geometric bin centres), a_i = sqrt(2 ∫_bin G_d dn) (each bin's
  exact power), and per-vehicle random phases φ_i ~ U(0, 2π). The harmonics are global, so the profile is
  one smooth function of s: the spatial chunks below are only a cache and their joins are invisible.
* Optional tyre envelopment: a moving average over the contact length ℓ, applied exactly in the harmonic
  domain as the factor sinc(n ℓ) = sin(π n ℓ)/(π n ℓ) on each amplitude (off when ℓ = 0).
* Surface changes: the amplitude gain sqrt(G_d(n0)) ramps linearly over ``transition_length`` (5 m by
  default) centred on each join where the surface changes.

Online evaluation: each vehicle keeps a window of two consecutive chunks of ``chunk_length`` (128 m) on a
``grid_spacing`` grid (0.05 m, Nyquist 10 cycles/m, about 7 points per wavelength at 2.83 cycles/m) holding
z and dz/ds for both tracks; a chunk is evaluated for all vehicles that need it in one matrix product
(harmonics x grid phasors), in fixed 16-row slices so that a vehicle's values never depend on which other
vehicles were refreshed with it. Queries between grid points use cubic Hermite interpolation with the exact
slopes (amplitude error < 0.2 % at 2.83 cycles/m). The rear axle sees the front track delayed by the wheelbase:
query the same profile at s − wheelbase; all positions asked for one vehicle in one call must lie within one
chunk length of each other. Negative s (the rear axle before the route start) is fine: the profile extends
past both ends with the end segments' surfaces.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numba
import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, shipped_config, tagged
from kinetosis.envs.world.route import ISO_8608_CLASSES, Route
from pydantic import Field, PositiveFloat, model_validator
from scipy.special import k1

SeedLike = int | np.random.SeedSequence | np.random.Generator | None
_SLICE_ROWS = 16
_EMPTY_CHUNK = np.iinfo(np.int64).min // 4


class RoughSection(FrozenModel):
    """A named rough section: Gaussian profile of standard deviation ``sd`` [m] within [band_low, band_high]."""

    description: str = ""
    sd: tagged(PositiveFloat)
    range: tagged(PositiveFloat) | None = None
    band_low: tagged(PositiveFloat)
    band_high: tagged(PositiveFloat)

    @model_validator(mode="after")
    def _band_ordered(self) -> RoughSection:
        if not self.band_low < self.band_high:
            raise ValueError(f"band_low ({self.band_low}) must be below band_high ({self.band_high}) [cycles/m]")
        return self


class RoadSurfaces(FrozenModel):
    """``configs/road_surfaces.yaml``: ISO 8608 class table and named rough sections."""

    source: str
    reference_spatial_frequency: tagged(PositiveFloat)
    waviness: tagged(PositiveFloat)
    band_low: tagged(PositiveFloat)
    band_high: tagged(PositiveFloat)
    classes: dict[str, tagged(PositiveFloat)]
    rough_sections: dict[str, RoughSection] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _all_classes(self) -> RoadSurfaces:
        if tuple(self.classes) != ISO_8608_CLASSES:
            raise ValueError(f"classes must be exactly {', '.join(ISO_8608_CLASSES)} in order")
        clash = set(self.rough_sections) & set(ISO_8608_CLASSES)
        if clash:
            raise ValueError(f"rough section names must not be class letters: {sorted(clash)}")
        return self

    def band_integral(self, band_low: float | np.ndarray, band_high: float | np.ndarray) -> float | np.ndarray:
        """∫ (n / n0)^−w dn over [band_low, band_high] [cycles/m]: variance per unit G_d(n0)."""
        n0, w = self.reference_spatial_frequency, self.waviness
        if w == 1.0:
            return n0 * np.log(band_high / band_low)
        return n0**w * (band_low ** (1 - w) - band_high ** (1 - w)) / (w - 1)

    def reference_psd(self, surface: str) -> float:
        """G_d(n0) [m³] of a class letter or named rough section."""
        if surface in self.classes:
            return self.classes[surface]
        section = self.rough_sections[surface]
        # σ² = G_d(n0) ∫_band (n/n0)^−w dn  (ISO 8608 shape over the section's measuring band)
        return section.sd**2 / self.band_integral(section.band_low, section.band_high)


@lru_cache(maxsize=1)
def load_road_surfaces() -> RoadSurfaces:
    """The shipped ``configs/road_surfaces.yaml``."""
    return load_yaml(shipped_config("road_surfaces.yaml"), RoadSurfaces)


def iso8608_psd(n: np.ndarray, reference_psd: float, n0: float = 0.1, waviness: float = 2.0) -> np.ndarray:
    """ISO 8608 displacement PSD G_d(n) = G_d(n0) (n / n0)^−w [m³] at spatial frequencies ``n`` [cycles/m]."""
    return reference_psd * (np.asarray(n, dtype=float) / n0) ** (-waviness)


def track_coherence(n: np.ndarray, track_width: float) -> np.ndarray:
    """Left/right track coherence ρ(n) = x K1(x), x = 2π n B, of an isotropic w = 2 surface (§4.2)."""
    x = 2.0 * np.pi * np.asarray(n, dtype=float) * track_width
    return np.where(x > 0, x * k1(np.maximum(x, 1e-300)), 1.0)


@dataclass(frozen=True)
class RoadElevation:
    """Road under a batch of wheel positions; every array has the shape of the queried ``s``."""

    z_left: np.ndarray
    """Left-track elevation [m]."""
    z_right: np.ndarray
    """Right-track elevation [m]."""
    slope_left: np.ndarray
    """Left-track dz/ds [-]; dz/dt = v dz/ds."""
    slope_right: np.ndarray
    """Right-track dz/ds [-]."""


def _generator(seed: SeedLike) -> np.random.Generator:
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


class RoadProfile:
    """Batched, seeded ISO 8608 left/right road profile along a route.

    Parameters
    ----------
    route
        The route; its surface at s sets the roughness level.
    n_vehicles
        Batch size N.
    track_width
        Distance between the left and right wheel tracks B [m] (> 0).
    seed
        An int/SeedSequence/Generator (vehicle i then draws from child i of its SeedSequence, or all from
        the one Generator in order), or a sequence of N of those, one per vehicle.
    common_profile
        If True, every vehicle drives the same road (drawn once from ``seed``).
    contact_length
        Tyre contact length ℓ [m] for the envelopment moving average (0 = off).
    n_harmonics
        Number H of spatial frequencies over the class band (>= 16).
    grid_spacing
        Spacing of the cached grid [m] (<= 1 / (4 · band_high)).
    chunk_length
        Length of one cached chunk [m]; positions asked for one vehicle in one call span at most this.
    transition_length
        Length of the linear roughness ramp at a surface change [m] (>= 0).
    surfaces
        Surface table (default: the shipped ``configs/road_surfaces.yaml``).
    """

    def __init__(
        self,
        route: Route,
        n_vehicles: int,
        track_width: float,
        seed: SeedLike | Sequence[SeedLike] = None,
        *,
        common_profile: bool = False,
        contact_length: float = 0.0,
        n_harmonics: int = 256,
        grid_spacing: float = 0.05,
        chunk_length: float = 128.0,
        transition_length: float = 5.0,
        surfaces: RoadSurfaces | None = None,
    ) -> None:
        self.surfaces = surfaces or load_road_surfaces()
        band_low, band_high = self.surfaces.band_low, self.surfaces.band_high
        _require(int(n_vehicles) >= 1, "n_vehicles", n_vehicles, ">= 1")
        _require(track_width > 0, "track_width", track_width, "> 0 m")
        _require(contact_length >= 0, "contact_length", contact_length, ">= 0 m")
        _require(int(n_harmonics) >= 16, "n_harmonics", n_harmonics, ">= 16")
        finest = 0.25 / band_high
        _require(0 < grid_spacing <= finest, "grid_spacing", grid_spacing, f"in (0, {finest:.3g}] m")
        _require(chunk_length >= 16 * grid_spacing, "chunk_length", chunk_length, f">= {16 * grid_spacing} m")
        _require(transition_length >= 0, "transition_length", transition_length, ">= 0 m")
        self.route = route
        self.n_vehicles = int(n_vehicles)
        self.track_width = float(track_width)
        self.common_profile = bool(common_profile)
        self.grid_spacing = float(grid_spacing)
        self.points_per_chunk = int(round(chunk_length / grid_spacing))
        self.chunk_length = self.points_per_chunk * self.grid_spacing

        edges = np.geomspace(band_low, band_high, int(n_harmonics) + 1)
        self.frequencies = np.sqrt(edges[:-1] * edges[1:])
        """Spatial frequencies n_i [cycles/m], shape (H,)."""
        # bin power per unit G_d(n0): ∫_bin (n/n0)^−w dn, exact for the power law
        bin_power = self.surfaces.band_integral(edges[:-1], edges[1:])
        rho = track_coherence(self.frequencies, self.track_width)
        envelopment = np.sinc(self.frequencies * contact_length)  # moving average over ℓ: sin(πnℓ)/(πnℓ)
        self._amplitude_mean = envelopment * np.sqrt(2.0 * bin_power * (1.0 + rho) / 2.0)  # S_m = S(1+ρ)/2
        self._amplitude_half = envelopment * np.sqrt(2.0 * bin_power * (1.0 - rho) / 2.0)  # S_h = S(1−ρ)/2
        self._wavenumber = 2.0 * np.pi * self.frequencies  # [rad/m]
        phase_step = self._wavenumber[:, None] * (self.grid_spacing * np.arange(self.points_per_chunk + 1))[None, :]
        self._grid_phasors = np.concatenate([np.cos(phase_step), np.sin(phase_step)])  # (2H, K+1)
        self._gain_breaks, self._gain_values = self._gain_table(float(transition_length))

        self._phase_mean = np.zeros((self.n_vehicles, int(n_harmonics)))
        self._phase_half = np.zeros((self.n_vehicles, int(n_harmonics)))
        self._first_chunk = np.full(self.n_vehicles, _EMPTY_CHUNK, dtype=np.int64)
        self._buffer = np.zeros((self.n_vehicles, 4, 2 * (self.points_per_chunk + 1)))
        self.reset(np.ones(self.n_vehicles, dtype=bool), self._initial_seeds(seed))

    # ----------------------------------------------------------------- seeding
    def _initial_seeds(self, seed: SeedLike | Sequence[SeedLike]) -> list:
        if isinstance(seed, Sequence) and not isinstance(seed, str):
            _require(len(seed) == self.n_vehicles, "seed", f"a sequence of {len(seed)}", f"{self.n_vehicles} seeds")
            return list(seed)
        if self.common_profile or isinstance(seed, np.random.Generator):
            return [seed] * self.n_vehicles
        sequence = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        return sequence.spawn(self.n_vehicles)

    def reset(self, mask: np.ndarray, seeds: Sequence[SeedLike]) -> None:
        """Draw new roads for the vehicles where ``mask`` is True (vector-env autoreset).

        Parameters
        ----------
        mask
            Boolean array of shape (N,).
        seeds
            One int/SeedSequence/Generator per True entry of ``mask``, in order. With ``common_profile``
            the same seed for every vehicle gives every vehicle the same road.
        """
        mask = np.asarray(mask, dtype=bool)
        _require(mask.shape == (self.n_vehicles,), "mask", f"shape {mask.shape}", f"shape ({self.n_vehicles},)")
        chosen = np.flatnonzero(mask)
        _require(len(seeds) == len(chosen), "seeds", f"{len(seeds)} seeds", f"one per masked vehicle ({len(chosen)})")
        if self.common_profile and len(chosen):
            draws = [_generator(seeds[0]).uniform(0.0, 2.0 * np.pi, (2, self._wavenumber.size))] * len(chosen)
        else:
            draws = [_generator(seed).uniform(0.0, 2.0 * np.pi, (2, self._wavenumber.size)) for seed in seeds]
        if draws:
            phases = np.stack(draws)
            self._phase_mean[chosen] = phases[:, 0]
            self._phase_half[chosen] = phases[:, 1]
        self._first_chunk[chosen] = _EMPTY_CHUNK

    # ----------------------------------------------------------------- surface level
    def _gain_table(self, transition_length: float) -> tuple[np.ndarray, np.ndarray]:
        """Breakpoints [m] and values of the amplitude gain sqrt(G_d(n0)) [m^1.5] along the route."""
        route = self.route
        level = np.array([np.sqrt(self.surfaces.reference_psd(name)) for name in route.surface_names])
        gains = level[route.segment_surface_index]
        lengths = np.diff(route.segment_start)
        breaks, values = [route.segment_start[0]], [gains[0]]
        for join in np.flatnonzero(gains[1:] != gains[:-1]) + 1:
            half = min(0.5 * transition_length, 0.5 * lengths[join - 1], 0.5 * lengths[join])
            breaks += [route.segment_start[join] - half, route.segment_start[join] + half]
            values += [gains[join - 1], gains[join]]
        return np.array(breaks), np.array(values)

    def gain(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Amplitude gain sqrt(G_d(n0)) [m^1.5] and its derivative along s [m^0.5] at positions ``s`` [m]."""
        s = np.asarray(s, dtype=float)
        value = np.interp(s, self._gain_breaks, self._gain_values)
        # slope of each piece between breakpoints, then 0 beyond the last one
        piece_slope = np.append(np.diff(self._gain_values) / np.maximum(np.diff(self._gain_breaks), 1e-300), 0.0)
        cell = np.searchsorted(self._gain_breaks, s, side="right") - 1
        return value, np.where(cell >= 0, piece_slope[np.maximum(cell, 0)], 0.0)

    # ----------------------------------------------------------------- chunks
    def _evaluate_chunks(self, vehicles: np.ndarray, chunks: np.ndarray) -> np.ndarray:
        """z_L, z_R, dz_L/ds, dz_R/ds on the grid of chunk ``chunks[p]`` for vehicle ``vehicles[p]``: (P, 4, K+1)."""
        start = chunks * self.chunk_length
        # phase of each harmonic at the chunk start: ω x0 − φ
        base = self._wavenumber[None, :] * start[:, None]
        mean = self._amplitude_mean * np.exp(1j * (base - self._phase_mean[vehicles]))
        half = self._amplitude_half * np.exp(1j * (base - self._phase_half[vehicles]))
        left, right = mean + half, mean - half  # z_L = z_m + z_h, z_R = z_m − z_h
        slope = 1j * self._wavenumber  # d/dx of e^{iωx}
        coefficients = np.stack([left, right, slope * left, slope * right], axis=1).reshape(-1, self._wavenumber.size)
        rows = coefficients.shape[0]
        padded = -(-rows // _SLICE_ROWS) * _SLICE_ROWS
        real_form = np.zeros((padded, 2 * self._wavenumber.size))
        real_form[:rows] = np.concatenate([coefficients.real, -coefficients.imag], axis=1)  # Re(c e^{iθ})
        values = np.matmul(real_form.reshape(-1, _SLICE_ROWS, real_form.shape[1]), self._grid_phasors)
        unit = values.reshape(padded, -1)[:rows].reshape(len(vehicles), 4, -1)

        grid = start[:, None] + self.grid_spacing * np.arange(self.points_per_chunk + 1)[None, :]
        gain, gain_slope = self.gain(grid)
        out = np.empty_like(unit)
        out[:, :2] = gain[:, None] * unit[:, :2]
        out[:, 2:] = gain[:, None] * unit[:, 2:] + gain_slope[:, None] * unit[:, :2]  # (g z)' = g z' + g' z
        return out

    def _cover(self, lowest: np.ndarray, highest: np.ndarray) -> None:
        """Make every vehicle's two-chunk window cover chunks [lowest, highest]."""
        stale = (lowest < self._first_chunk) | (highest > self._first_chunk + 1)
        if not stale.any():
            return
        vehicles = np.flatnonzero(stale)
        old_first, new_first = self._first_chunk[vehicles], lowest[vehicles]
        width = self.points_per_chunk + 1
        old = self._buffer[vehicles].reshape(len(vehicles), 4, 2, width).copy()
        new = np.empty_like(old)
        missing_vehicle, missing_slot = [], []
        for slot in (0, 1):
            chunk = new_first + slot
            for old_slot in (0, 1):
                reuse = chunk == old_first + old_slot
                new[reuse, :, slot] = old[reuse, :, old_slot]
            fresh = (chunk != old_first) & (chunk != old_first + 1)
            missing_vehicle.append(np.flatnonzero(fresh))
            missing_slot.append(np.full(fresh.sum(), slot))
        rows, slots = np.concatenate(missing_vehicle), np.concatenate(missing_slot)
        if rows.size:
            new[rows, :, slots] = self._evaluate_chunks(vehicles[rows], new_first[rows] + slots)
        self._buffer[vehicles] = new.reshape(len(vehicles), 4, -1)
        self._first_chunk[vehicles] = new_first

    def elevation(self, s: np.ndarray) -> RoadElevation:
        """Left/right elevation [m] and slope dz/ds [-] at arc lengths ``s`` [m] of shape (N,) or (N, k).

        Positions of one vehicle in one call must lie within :attr:`chunk_length` of each other (e.g. the
        front and rear axles over the physics samples of one policy step). Two compiled passes (the chunk
        window of every vehicle, then the Hermite evaluation); :meth:`elevation_numpy` is their reference.
        """
        s = np.asarray(s, dtype=float)
        if s.ndim < 1 or s.shape[0] != self.n_vehicles:
            _require(False, "s", f"shape {s.shape}", f"leading axis {self.n_vehicles}")
        flat = s.reshape(self.n_vehicles, -1)
        lowest = np.empty(self.n_vehicles, dtype=np.int64)
        highest = np.empty(self.n_vehicles, dtype=np.int64)
        finite, spread = _chunk_window(flat, self.chunk_length, lowest, highest)
        _require(finite, "s", "non-finite values", "finite arc lengths [m]")
        if spread > 1:  # the message's figures only on failure: formatting them costs more than the query
            _require(False, "s", f"a vehicle's positions spanning {np.ptp(flat, axis=1).max():.1f} m",
                     f"positions of one vehicle within chunk_length = {self.chunk_length} m")
        self._cover(lowest, highest)
        values = np.empty((4,) + s.shape)
        _hermite_kernel(flat, self._buffer, self._first_chunk, self.chunk_length, self.grid_spacing,
                        self.points_per_chunk, values.reshape(4, self.n_vehicles, -1))
        return RoadElevation(z_left=values[0], z_right=values[1], slope_left=values[2], slope_right=values[3])

    def elevation_numpy(self, s: np.ndarray) -> RoadElevation:
        """The numpy reference of :meth:`elevation`: the same values to the bit, one array operation at a time."""
        s = np.asarray(s, dtype=float)
        leading = f"leading axis {self.n_vehicles}"
        _require(s.ndim >= 1 and s.shape[0] == self.n_vehicles, "s", f"shape {s.shape}", leading)
        _require(bool(np.isfinite(s).all()), "s", "non-finite values", "finite arc lengths [m]")
        flat = s.reshape(self.n_vehicles, -1)
        lowest = np.floor(flat.min(axis=1) / self.chunk_length).astype(np.int64)
        highest = np.floor(flat.max(axis=1) / self.chunk_length).astype(np.int64)
        spread = flat.max(axis=1) - flat.min(axis=1)
        _require(bool((highest - lowest <= 1).all()), "s", f"a vehicle's positions spanning {spread.max():.1f} m",
                 f"positions of one vehicle within chunk_length = {self.chunk_length} m")
        self._cover(lowest, highest)

        K = self.points_per_chunk
        offset = (flat - self._first_chunk[:, None] * self.chunk_length) / self.grid_spacing
        cell = np.clip(np.floor(offset).astype(np.int64), 0, 2 * K - 1)
        t = offset - cell
        slot = cell // K
        index = (slot * (K + 1) + cell - slot * K)[:, None, :]
        lower = np.take_along_axis(self._buffer, index, axis=2)
        upper = np.take_along_axis(self._buffer, index + 1, axis=2)
        h = self.grid_spacing
        t = t[:, None, :]
        # cubic Hermite on (z, dz/ds) at the cell ends, value and derivative
        z = ((1 + 2 * t) * (1 - t) ** 2 * lower[:, :2] + t**2 * (3 - 2 * t) * upper[:, :2]
             + h * (t * (1 - t) ** 2 * lower[:, 2:] + t**2 * (t - 1) * upper[:, 2:]))
        dz = (6 * t * (t - 1) * (lower[:, :2] - upper[:, :2]) / h
              + (3 * t**2 - 4 * t + 1) * lower[:, 2:] + (3 * t**2 - 2 * t) * upper[:, 2:])
        shape = s.shape
        return RoadElevation(z_left=z[:, 0].reshape(shape), z_right=z[:, 1].reshape(shape),
                             slope_left=dz[:, 0].reshape(shape), slope_right=dz[:, 1].reshape(shape))

    def sample(self, s: np.ndarray) -> RoadElevation:
        """Offline helper: the profile of every vehicle at ascending positions ``s`` [m] of shape (M,), any extent.

        Walks the window along ``s`` one chunk at a time (for plots, spectra and tests, not for a step);
        returns arrays of shape (N, M).
        """
        s = np.asarray(s, dtype=float)
        _require(s.ndim == 1 and bool(np.all(np.diff(s) >= 0)), "s", f"shape {s.shape}", "ascending 1-D positions")
        chunk = np.floor(s / self.chunk_length).astype(np.int64)
        parts = []
        for index in np.unique(chunk):
            piece = np.broadcast_to(s[chunk == index], (self.n_vehicles, int((chunk == index).sum())))
            parts.append(self.elevation(piece))
        return RoadElevation(*(np.concatenate([getattr(p, name) for p in parts], axis=1)
                               for name in RoadElevation.__dataclass_fields__))


@numba.njit(cache=True, fastmath=False)
def _chunk_window(flat, chunk_length, lowest, highest):
    """Each vehicle's first and last chunk index of its positions ``flat`` (N, P), into ``lowest`` and ``highest``.

    Returns whether every position is finite and the largest number of chunks a vehicle's positions span
    beyond its first (``floor(min / chunk_length)`` as in :meth:`RoadProfile.elevation_numpy`).
    """
    finite = True
    widest = 0
    for i in range(flat.shape[0]):
        smallest, largest = flat[i, 0], flat[i, 0]
        for j in range(flat.shape[1]):
            value = flat[i, j]
            finite = finite and np.isfinite(value)
            smallest = min(smallest, value)
            largest = max(largest, value)
        if not finite:
            return False, 0
        lowest[i] = np.int64(np.floor(smallest / chunk_length))
        highest[i] = np.int64(np.floor(largest / chunk_length))
        widest = max(widest, highest[i] - lowest[i])
    return finite, widest


@numba.njit(cache=True, fastmath=False)
def _hermite_kernel(flat, buffer, first_chunk, chunk_length, grid_spacing, points_per_chunk, out):
    """:meth:`RoadProfile.elevation_numpy`'s interpolation per position, the same operations in the same order.

    ``buffer`` (N, 4, 2 (K + 1)) holds each vehicle's two-chunk window of z_L, z_R, dz_L/ds, dz_R/ds on the
    grid; ``out`` (4, N, P) receives the same four at the positions ``flat`` (N, P).
    """
    h = grid_spacing
    last_cell = 2 * points_per_chunk - 1
    for i in range(flat.shape[0]):
        window_start = first_chunk[i] * chunk_length
        for j in range(flat.shape[1]):
            offset = (flat[i, j] - window_start) / grid_spacing
            cell = min(max(np.int64(np.floor(offset)), 0), last_cell)
            t = offset - cell
            slot = cell // points_per_chunk
            lower = slot * (points_per_chunk + 1) + cell - slot * points_per_chunk
            upper = lower + 1
            one_minus_t = 1 - t
            square = t * t
            # cubic Hermite on (z, dz/ds) at the cell ends, value and derivative
            value_lower = (1 + 2 * t) * (one_minus_t * one_minus_t)
            value_upper = square * (3 - 2 * t)
            slope_lower = t * (one_minus_t * one_minus_t)
            slope_upper = square * (t - 1)
            derivative_lower = 3 * square - 4 * t + 1
            derivative_upper = 3 * square - 2 * t
            difference_scale = 6 * t * (t - 1)
            for side in range(2):
                z_lower, z_upper = buffer[i, side, lower], buffer[i, side, upper]
                dz_lower, dz_upper = buffer[i, side + 2, lower], buffer[i, side + 2, upper]
                out[side, i, j] = (value_lower * z_lower + value_upper * z_upper
                                   + h * (slope_lower * dz_lower + slope_upper * dz_upper))
                out[side + 2, i, j] = (difference_scale * (z_lower - z_upper) / h
                                       + derivative_lower * dz_lower + derivative_upper * dz_upper)


def _require(condition: bool, name: str, got: object, accepted: str) -> None:
    if not condition:
        raise ValueError(f"{name}: got {got}, accepted: {accepted}")
