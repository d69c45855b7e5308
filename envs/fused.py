"""Compiled occupant-and-meter chain of one policy step: chassis outputs → occupant signals → ISO meters.

One numba kernel replaces, at the step level, :func:`~kinetosis.envs.occupants.points.occupant_motion`, the
reshapes into the per-occupant table and the ``sosfilt`` / ``lfilter`` calls of
:meth:`~kinetosis.envs.comfort.meters.MSDVMeter.update` and :meth:`~kinetosis.envs.comfort.meters.ComfortMeter.update`.
For every vehicle and physics sample it

1. forms the signal of each metered channel at its occupant point, in the occupant frame (rigid body,
   ``occupants/points.py``; R the point's body-to-occupant rotation, u the world "up" in the body frame)::

       translational   f_c = R_c·(a_cog + |g| u) + (R (−[r]ₓ))_c·α + (R_c·ω)(r·ω) − (R r)_c |ω|²
                             (+ seat-heave acceleration on a sprung seat's z) − |g| [c = z]
       rotational      α_c = R_c·α

2. weights it with its weighting's second-order sections, transposed direct form II as
   ``scipy.signal.sosfilt``, carrying the meters' own filter state
   (:class:`~kinetosis.envs.comfort.meters.StreamingBuffers`);
3. accumulates Σ a_w² Δt (MSDV², ISO 2631-1 Annex D, eq. D.1) and the exponential running mean square
   y[n] = α y[n−1] + (1 − α) a_w[n]² (ISO 2631-1 §6.3.1, eq. 4), and the comfort dose Σ_i k_i² Σ_n a_w,i² Δt
   (eq. 9), writing only the per-step increments.

The meters stay the owners of their state, so ``reset(mask)``, ``msdv_squared`` and ``total_mean_square`` keep
working and the numpy path (``occupant_motion`` + ``update``) stays the reference: the two agree to rounding
(≈ 1e-12 relative; the sums of products are formed in another order). Each vehicle's numbers come from its own
rows only (a loop over vehicles, no BLAS across the batch), so a vehicle gives the same bits in any batch.
"""

from __future__ import annotations

import numba
import numpy as np
from kinetosis.envs.comfort.meters import ComfortMeter, MSDVMeter, StreamingBuffers
from kinetosis.envs.occupants.points import GRAVITY, OccupantPoints
from kinetosis.envs.vehicles.protocol import ChassisOutputs

__all__ = ["COMPONENTS", "OccupantMeterChain", "channel_coefficients"]

COMPONENTS = ("x", "y", "z", "roll", "pitch", "yaw")
"""Channel components: specific force along occupant x, y, z [m/s²], then angular acceleration about them [rad/s²]."""

# columns of a channel's coefficient row (channel_coefficients)
_TRANSLATION, _ROTATION, _SPIN, _POSITION, _CENTRIPETAL, _STATIC = 0, 3, 6, 9, 12, 13
_N_COEFFICIENTS = 14


def channel_coefficients(points: OccupantPoints, channels: np.ndarray,
                         gravity: float = GRAVITY) -> tuple[np.ndarray, np.ndarray]:
    """Per-channel coefficients of the occupant-point signal (module docstring, step 1).

    Parameters
    ----------
    points : OccupantPoints
        The measuring points.
    channels : ndarray of int, shape (C, 2)
        Rows of (point index, component index into :data:`COMPONENTS`).
    gravity : float
        |g| [m/s²].

    Returns
    -------
    coefficients : ndarray, shape (C, 14)
        Per channel: R_c (3, multiplies a_cog + |g| u), the α row (3), R_c again (3, multiplies ω in the
        centripetal term), r (3), (R r)_c (multiplies |ω|²) and the static offset |g| [c = z].
    seat_column : ndarray of int, shape (C,)
        Column of ``seat_heave_accel`` added to the channel, −1 for none.
    """
    channels = np.asarray(channels, dtype=np.int64).reshape(-1, 2)
    n_points = points.positions.shape[0]
    if channels.size and (channels[:, 0].min() < 0 or channels[:, 0].max() >= n_points
                          or channels[:, 1].min() < 0 or channels[:, 1].max() >= len(COMPONENTS)):
        raise ValueError(f"channels must be rows of (point 0..{n_points - 1}, component 0..{len(COMPONENTS) - 1}), "
                         f"got {channels.tolist()}")
    rotation = points.body_to_occupant  # (P, 3, 3)
    tangential = points.tangential_columns.reshape(3, n_points, 3).transpose(1, 2, 0)  # (P, 3 rows, 3 α)
    coefficients = np.zeros((channels.shape[0], _N_COEFFICIENTS))
    seat_column = np.full(channels.shape[0], -1, dtype=np.int64)
    for row, (point, component) in enumerate(channels):
        if component < 3:  # specific force: a_point − g_vec (points.py), static 1 g removed along z
            coefficients[row, _TRANSLATION:_TRANSLATION + 3] = rotation[point, component]
            coefficients[row, _ROTATION:_ROTATION + 3] = tangential[point, component]
            coefficients[row, _SPIN:_SPIN + 3] = rotation[point, component]
            coefficients[row, _POSITION:_POSITION + 3] = points.positions[point]
            coefficients[row, _CENTRIPETAL] = points.positions_occupant[point, component]
            coefficients[row, _STATIC] = gravity if component == 2 else 0.0
            if component == 2:
                seat_column[row] = points.seat_index[point]
        else:  # angular acceleration in the occupant frame
            coefficients[row, _ROTATION:_ROTATION + 3] = rotation[point, component - 3]
    return coefficients, seat_column


@numba.njit(cache=True, inline="always")
def _channel_signal(coefficients, c, t0, t1, t2, alpha0, alpha1, alpha2, omega0, omega1, omega2, omega_squared):
    """Occupant-point signal of channel ``c`` at one sample, seat heave aside (module docstring, step 1).

    Scalars in, and the coefficients indexed in place: a row view per call would cost an allocation.
    """
    value = (coefficients[c, 0] * t0 + coefficients[c, 1] * t1 + coefficients[c, 2] * t2
             + coefficients[c, 3] * alpha0 + coefficients[c, 4] * alpha1 + coefficients[c, 5] * alpha2)
    spin = coefficients[c, 6] * omega0 + coefficients[c, 7] * omega1 + coefficients[c, 8] * omega2
    reach = coefficients[c, 9] * omega0 + coefficients[c, 10] * omega1 + coefficients[c, 11] * omega2
    return value + (spin * reach - coefficients[c, 12] * omega_squared)  # ω × (ω × r) = ω (ω·r) − r |ω|²


@numba.njit(cache=True, inline="always")
def _weighted(x, sections, n_sections, state, i, c):
    """One sample through channel ``c``'s sections, transposed direct form II (as scipy.signal.sosfilt)."""
    for s in range(n_sections[c]):
        y = sections[c, s, 0] * x + state[s, i, c, 0]
        state[s, i, c, 0] = sections[c, s, 1] * x - sections[c, s, 4] * y + state[s, i, c, 1]
        state[s, i, c, 1] = sections[c, s, 2] * x - sections[c, s, 5] * y
        x = y
    return x


@numba.njit(cache=True)
def _chain_kernel(accel_cog, omega, alpha, roll, pitch, seat_accel, gravity, fs,
                  msdv_coefficients, msdv_seat, msdv_sections, msdv_n_sections, msdv_state, msdv_squared,
                  msdv_increment,
                  comfort_coefficients, comfort_seat, comfort_sections, comfort_n_sections, comfort_state,
                  comfort_mean_square, comfort_k_squared, comfort_occupant, decay, comfort_dose):
    n_vehicles, n_samples = accel_cog.shape[0], accel_cog.shape[1]
    n_msdv, n_comfort = msdv_coefficients.shape[0], comfort_coefficients.shape[0]
    msdv_sum = np.empty(n_msdv)
    comfort_sum = np.empty(n_comfort)
    for i in range(n_vehicles):
        msdv_sum[:] = 0.0
        comfort_sum[:] = 0.0
        for j in range(n_samples):
            # a_cog + |g| u with u = (−sin θ, sin φ cos θ, cos φ cos θ) (points.gravity_up_in_body)
            cos_pitch = np.cos(pitch[i, j])
            t0 = accel_cog[i, j, 0] + gravity * -np.sin(pitch[i, j])
            t1 = accel_cog[i, j, 1] + gravity * (np.sin(roll[i, j]) * cos_pitch)
            t2 = accel_cog[i, j, 2] + gravity * (np.cos(roll[i, j]) * cos_pitch)
            alpha0, alpha1, alpha2 = alpha[i, j, 0], alpha[i, j, 1], alpha[i, j, 2]
            omega0, omega1, omega2 = omega[i, j, 0], omega[i, j, 1], omega[i, j, 2]
            omega_squared = omega0 * omega0 + omega1 * omega1 + omega2 * omega2
            for c in range(n_msdv):
                x = _channel_signal(msdv_coefficients, c, t0, t1, t2, alpha0, alpha1, alpha2,
                                    omega0, omega1, omega2, omega_squared)
                if msdv_seat[c] >= 0:
                    x += seat_accel[i, j, msdv_seat[c]]
                weighted = _weighted(x - msdv_coefficients[c, 13], msdv_sections, msdv_n_sections, msdv_state, i, c)
                msdv_sum[c] += weighted * weighted
            for c in range(n_comfort):
                x = _channel_signal(comfort_coefficients, c, t0, t1, t2, alpha0, alpha1, alpha2,
                                    omega0, omega1, omega2, omega_squared)
                if comfort_seat[c] >= 0:
                    x += seat_accel[i, j, comfort_seat[c]]
                weighted = _weighted(x - comfort_coefficients[c, 13], comfort_sections, comfort_n_sections,
                                     comfort_state, i, c)
                squared = weighted * weighted
                comfort_sum[c] += squared
                # ISO 2631-1 eq. 4, discrete: y[n] = (1 − α) a_w² + α y[n−1]
                comfort_mean_square[i, c] = (1.0 - decay) * squared + decay * comfort_mean_square[i, c]
        for c in range(n_msdv):
            msdv_increment[i, c] = msdv_sum[c] / fs  # ISO 2631-1 eq. D.1, rectangle sum
            msdv_squared[i, c] += msdv_increment[i, c]
        comfort_dose[i, :] = 0.0
        for c in range(n_comfort):  # ISO 2631-1 eq. 9: Σ_i k_i² a_w,i²
            comfort_dose[i, comfort_occupant[c]] += comfort_k_squared[c] * comfort_sum[c]
        comfort_dose[i, :] /= fs


def _per_vehicle(buffers: StreamingBuffers, n_vehicles: int) -> tuple[np.ndarray, np.ndarray]:
    """Filter state as (n_sections, N, channels, 2) and accumulator as (N, channels): views, vehicle axis split out."""
    state = buffers.filter_state
    return (state.reshape(state.shape[0], n_vehicles, -1, 2),
            buffers.accumulator.reshape(n_vehicles, -1))


class OccupantMeterChain:
    """The step's occupant signals, MSDV and comfort meters in one compiled pass (module docstring).

    Parameters
    ----------
    points : OccupantPoints
        The measuring points (P of them).
    msdv_meter : MSDVMeter
        Shape (N, M, A): per vehicle, M occupants × A Wf axes; its state is advanced in place.
    msdv_channels : ndarray of int, shape (M·A, 2)
        (point, component) of every MSDV channel, in the meter's channel order (occupant-major).
    comfort_meter : ComfortMeter
        Shape (N, M) over its ``axes``; its state is advanced in place.
    comfort_channels : ndarray of int, shape (M·len(axes), 2)
        (point, component) of every comfort channel, occupant-major, axes in the meter's order.
    gravity : float
        |g| [m/s²].
    """

    def __init__(self, points: OccupantPoints, msdv_meter: MSDVMeter, msdv_channels, comfort_meter: ComfortMeter,
                 comfort_channels, gravity: float = GRAVITY) -> None:
        if msdv_meter.fs != comfort_meter.fs:
            raise ValueError(f"msdv_meter and comfort_meter must share fs, got {msdv_meter.fs} and {comfort_meter.fs}")
        if len(comfort_meter.shape) != 2 or msdv_meter.shape[0] != comfort_meter.shape[0]:
            raise ValueError(f"comfort_meter must have shape (N, M) with msdv_meter's N, got {comfort_meter.shape} "
                             f"and {msdv_meter.shape}")
        if not gravity > 0.0:
            raise ValueError(f"gravity must be > 0 m/s², got {gravity!r}")
        self.n = msdv_meter.shape[0]
        self.msdv_meter, self.comfort_meter = msdv_meter, comfort_meter
        self.gravity = float(gravity)
        n_msdv = int(np.prod(msdv_meter.shape[1:]))
        n_occupants, n_axes = comfort_meter.shape[1], len(comfort_meter.axes)
        msdv_channels = np.asarray(msdv_channels, dtype=np.int64)
        comfort_channels = np.asarray(comfort_channels, dtype=np.int64)
        if msdv_channels.shape != (n_msdv, 2):
            raise ValueError(f"msdv_channels must have shape ({n_msdv}, 2) for msdv_meter {msdv_meter.shape}, "
                             f"got {msdv_channels.shape}")
        if comfort_channels.shape != (n_occupants * n_axes, 2):
            raise ValueError(f"comfort_channels must have shape ({n_occupants * n_axes}, 2) for comfort_meter "
                             f"{comfort_meter.shape} x {n_axes} axes, got {comfort_channels.shape}")
        self._msdv_coefficients, self._msdv_seat = channel_coefficients(points, msdv_channels, gravity)
        self._comfort_coefficients, self._comfort_seat = channel_coefficients(points, comfort_channels, gravity)
        self._seat_columns = int(max(self._msdv_seat.max(initial=-1), self._comfort_seat.max(initial=-1))) + 1
        msdv_buffers, comfort_buffers = msdv_meter.buffers(), comfort_meter.buffers()
        # sections per channel (the MSDV meter's one weighting for all; comfort: its axis's, repeated per occupant)
        self._msdv_sections = np.repeat(msdv_buffers.sections, n_msdv, axis=0)
        self._msdv_n_sections = np.full(n_msdv, msdv_buffers.n_sections[0], dtype=np.int64)
        self._comfort_sections = np.tile(comfort_buffers.sections, (n_occupants, 1, 1))
        self._comfort_n_sections = np.tile(comfort_buffers.n_sections, n_occupants).astype(np.int64)
        self._comfort_k_squared = np.tile(comfort_meter.k_squared, n_occupants)
        self._comfort_occupant = np.repeat(np.arange(n_occupants, dtype=np.int64), n_axes)
        self._msdv_increment = np.empty((self.n, n_msdv))
        self._comfort_dose = np.empty((self.n, n_occupants))

    def update(self, outputs: ChassisOutputs) -> tuple[np.ndarray, np.ndarray]:
        """Advance both meters over the step's chassis outputs (fields of shape (N, k, ...)).

        Returns
        -------
        msdv_increment : ndarray, shape msdv_meter.shape
            Σ a_wf² Δt this step per channel [m²/s³] (what :meth:`MSDVMeter.update` returns).
        comfort_dose_increment : ndarray, shape comfort_meter.shape
            Σ_i k_i² Σ_n a_w,i² Δt this step [m²/s³] (``ComfortStep.dose_increment``).
        """
        accel_cog = outputs.accel_cog
        if accel_cog.ndim != 3 or accel_cog.shape[0] != self.n or accel_cog.shape[2] != 3:
            raise ValueError(f"outputs.accel_cog must have shape ({self.n}, k, 3), got {accel_cog.shape}")
        for label in ("angular_velocity", "angular_acceleration"):
            if getattr(outputs, label).shape != accel_cog.shape:
                raise ValueError(f"outputs.{label}: shape {getattr(outputs, label).shape}, "
                                 f"expected accel_cog's {accel_cog.shape}")
        seat_accel = outputs.seat_heave_accel
        if seat_accel.shape[-1] < self._seat_columns:
            raise ValueError(f"points: seat index {self._seat_columns - 1} out of range; this vehicle has "
                             f"{seat_accel.shape[-1]} sprung seats")
        msdv_state, msdv_squared = _per_vehicle(self.msdv_meter.buffers(), self.n)
        comfort_state, comfort_mean_square = _per_vehicle(self.comfort_meter.buffers(), self.n)
        _chain_kernel(accel_cog, outputs.angular_velocity, outputs.angular_acceleration, outputs.roll, outputs.pitch,
                      seat_accel, self.gravity, self.msdv_meter.fs,
                      self._msdv_coefficients, self._msdv_seat, self._msdv_sections, self._msdv_n_sections,
                      msdv_state, msdv_squared, self._msdv_increment,
                      self._comfort_coefficients, self._comfort_seat, self._comfort_sections,
                      self._comfort_n_sections, comfort_state, comfort_mean_square, self._comfort_k_squared,
                      self._comfort_occupant, self.comfort_meter.alpha, self._comfort_dose)
        return (self._msdv_increment.reshape(self.msdv_meter.shape).copy(),
                self._comfort_dose.copy())
