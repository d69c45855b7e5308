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


@numba.njit(cache=True)
def _load_state(state, i, z0, z1, first):
    """Copy vehicle ``i``'s filter state (n_sections, N, channels, 2) into columns ``first...`` of z0, z1."""
    for s in range(state.shape[0]):
        for c in range(state.shape[2]):
            z0[s, first + c] = state[s, i, c, 0]
            z1[s, first + c] = state[s, i, c, 1]


@numba.njit(cache=True)
def _store_state(state, i, z0, z1, first):
    """Inverse of :func:`_load_state`."""
    for s in range(state.shape[0]):
        for c in range(state.shape[2]):
            state[s, i, c, 0] = z0[s, first + c]
            state[s, i, c, 1] = z1[s, first + c]


@numba.njit(cache=True)
def _chain_kernel(accel_cog, omega, alpha, roll, pitch, seat_accel, gravity, fs,
                  coefficients, seat_channels, seat_columns, sections,
                  msdv_state, msdv_squared, msdv_increment,
                  comfort_state, comfort_mean_square, comfort_k_squared, comfort_occupant, decay, comfort_dose):
    """Every channel (MSDV ones first, then comfort ones) in structure-of-arrays form, so the loops over channels
    vectorise; each channel's own operations run in a fixed order, so a vehicle's bits do not depend on N."""
    n_vehicles, n_samples = accel_cog.shape[0], accel_cog.shape[1]
    n_channels, n_sections = coefficients.shape[1], sections.shape[0]
    n_msdv = msdv_state.shape[2]
    z0, z1 = np.empty((n_sections, n_channels)), np.empty((n_sections, n_channels))
    x = np.empty(n_channels)
    total = np.empty(n_channels)
    mean_square = np.empty(n_channels - n_msdv)
    a0, a1, a2, b0, b1, b2 = coefficients[0], coefficients[1], coefficients[2], coefficients[3], coefficients[4], \
        coefficients[5]
    spin0, spin1, spin2, r0, r1, r2 = coefficients[6], coefficients[7], coefficients[8], coefficients[9], \
        coefficients[10], coefficients[11]
    centripetal, static = coefficients[12], coefficients[13]
    for i in range(n_vehicles):
        z0[:] = 0.0  # rows past a meter's own sections are pass-through ones, whose state stays zero
        z1[:] = 0.0
        _load_state(msdv_state, i, z0, z1, 0)
        _load_state(comfort_state, i, z0, z1, n_msdv)
        mean_square[:] = comfort_mean_square[i]
        total[:] = 0.0
        for j in range(n_samples):
            # a_cog + |g| u with u = (−sin θ, sin φ cos θ, cos φ cos θ) (points.gravity_up_in_body)
            cos_pitch = np.cos(pitch[i, j])
            t0 = accel_cog[i, j, 0] + gravity * -np.sin(pitch[i, j])
            t1 = accel_cog[i, j, 1] + gravity * (np.sin(roll[i, j]) * cos_pitch)
            t2 = accel_cog[i, j, 2] + gravity * (np.cos(roll[i, j]) * cos_pitch)
            alpha0, alpha1, alpha2 = alpha[i, j, 0], alpha[i, j, 1], alpha[i, j, 2]
            omega0, omega1, omega2 = omega[i, j, 0], omega[i, j, 1], omega[i, j, 2]
            omega_squared = omega0 * omega0 + omega1 * omega1 + omega2 * omega2
            for c in range(n_channels):  # occupant-point signal, module docstring step 1
                value = (a0[c] * t0 + a1[c] * t1 + a2[c] * t2 + b0[c] * alpha0 + b1[c] * alpha1 + b2[c] * alpha2)
                spin = spin0[c] * omega0 + spin1[c] * omega1 + spin2[c] * omega2
                reach = r0[c] * omega0 + r1[c] * omega1 + r2[c] * omega2
                x[c] = value + (spin * reach - centripetal[c] * omega_squared)  # ω × (ω × r) = ω (ω·r) − r |ω|²
            for q in range(seat_channels.shape[0]):
                x[seat_channels[q]] += seat_accel[i, j, seat_columns[q]]
            for c in range(n_channels):
                x[c] = x[c] - static[c]
            for s in range(n_sections):  # transposed direct form II, as scipy.signal.sosfilt
                g0, g1, g2, f1, f2 = sections[s, 0], sections[s, 1], sections[s, 2], sections[s, 3], sections[s, 4]
                state0, state1 = z0[s], z1[s]
                for c in range(n_channels):
                    y = g0[c] * x[c] + state0[c]
                    state0[c] = g1[c] * x[c] - f1[c] * y + state1[c]
                    state1[c] = g2[c] * x[c] - f2[c] * y
                    x[c] = y
            for c in range(n_channels):
                total[c] += x[c] * x[c]
            for c in range(n_channels - n_msdv):
                squared = x[n_msdv + c] * x[n_msdv + c]
                # ISO 2631-1 eq. 4, discrete: y[n] = (1 − α) a_w² + α y[n−1]
                mean_square[c] = (1.0 - decay) * squared + decay * mean_square[c]
        _store_state(msdv_state, i, z0, z1, 0)
        _store_state(comfort_state, i, z0, z1, n_msdv)
        comfort_mean_square[i] = mean_square
        for c in range(n_msdv):
            msdv_increment[i, c] = total[c] / fs  # ISO 2631-1 eq. D.1, rectangle sum
            msdv_squared[i, c] += msdv_increment[i, c]
        comfort_dose[i, :] = 0.0
        for c in range(n_channels - n_msdv):  # ISO 2631-1 eq. 9: Σ_i k_i² a_w,i²
            comfort_dose[i, comfort_occupant[c]] += comfort_k_squared[c] * total[n_msdv + c]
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
        msdv_coefficients, msdv_seat = channel_coefficients(points, msdv_channels, gravity)
        comfort_coefficients, comfort_seat = channel_coefficients(points, comfort_channels, gravity)
        seat_column = np.concatenate([msdv_seat, comfort_seat])
        self._seat_columns = int(seat_column.max(initial=-1)) + 1
        # structure of arrays over every channel, MSDV channels first: (14, C) coefficients, seat-heave pairs
        self._coefficients = np.ascontiguousarray(np.concatenate([msdv_coefficients, comfort_coefficients]).T)
        self._seat_channels = np.flatnonzero(seat_column >= 0)
        self._seat_column = seat_column[self._seat_channels]
        msdv_buffers, comfort_buffers = msdv_meter.buffers(), comfort_meter.buffers()
        # sections per channel (the MSDV meter's one weighting for all; comfort: its axis's, repeated per occupant),
        # padded with pass-through sections [1, 0, 0, 1, 0, 0] (exact: their state stays zero) to one count
        n_sections_max = max(msdv_buffers.sections.shape[1], comfort_buffers.sections.shape[1])
        per_channel = np.zeros((n_msdv + n_occupants * n_axes, n_sections_max, 6))
        per_channel[:n_msdv, : msdv_buffers.sections.shape[1]] = msdv_buffers.sections
        per_channel[n_msdv:, : comfort_buffers.sections.shape[1]] = np.tile(comfort_buffers.sections,
                                                                            (n_occupants, 1, 1))
        n_sections = np.concatenate([np.full(n_msdv, msdv_buffers.n_sections[0]),
                                     np.tile(comfort_buffers.n_sections, n_occupants)])
        unused = np.arange(n_sections_max)[None, :] >= n_sections[:, None]
        per_channel[unused] = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0]
        self._sections = np.ascontiguousarray(per_channel[:, :, [0, 1, 2, 4, 5]].transpose(1, 2, 0))  # (S, 5, C)
        self._comfort_k_squared = np.tile(comfort_meter.k_squared, n_occupants)
        self._comfort_occupant = np.repeat(np.arange(n_occupants, dtype=np.int64), n_axes)
        self._n_msdv = n_msdv
        self._take_views()

    def _take_views(self) -> None:
        """Views of the meters' carried state: they update these arrays in place for their whole life."""
        self._msdv_state, self._msdv_squared = _per_vehicle(self.msdv_meter.buffers(), self.n)
        self._comfort_state, self._comfort_mean_square = _per_vehicle(self.comfort_meter.buffers(), self.n)

    def __getstate__(self) -> dict:
        # a pickle (training checkpoints) would store the views as copies and break the aliasing: drop them
        state = self.__dict__.copy()
        for name in ("_msdv_state", "_msdv_squared", "_comfort_state", "_comfort_mean_square"):
            del state[name]
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._take_views()

    def update(self, outputs: ChassisOutputs) -> tuple[np.ndarray, np.ndarray]:
        """Advance both meters over the step's chassis outputs (fields of shape (N, k, ...)).

        Returns
        -------
        msdv_increment : ndarray, shape msdv_meter.shape
            Σ a_wf² Δt this step per channel [m²/s³] (what :meth:`MSDVMeter.update` returns).
        comfort_dose_increment : ndarray, shape comfort_meter.shape
            Σ_i k_i² Σ_n a_w,i² Δt this step [m²/s³] (``ComfortStep.dose_increment``).
        """
        accel_cog, seat_accel = outputs.accel_cog, outputs.seat_heave_accel
        if accel_cog.ndim != 3 or accel_cog.shape[0] != self.n or accel_cog.shape[2] != 3:
            raise ValueError(f"outputs.accel_cog must have shape ({self.n}, k, 3), got {accel_cog.shape}")
        if seat_accel.shape[-1] < self._seat_columns:
            raise ValueError(f"points: seat index {self._seat_columns - 1} out of range; this vehicle has "
                             f"{seat_accel.shape[-1]} sprung seats")
        lead = accel_cog.shape[:2]
        if (outputs.angular_velocity.shape != accel_cog.shape or outputs.angular_acceleration.shape != accel_cog.shape
                or outputs.roll.shape != lead or outputs.pitch.shape != lead or seat_accel.shape[:2] != lead):
            raise ValueError(f"outputs: angular_velocity, angular_acceleration must have accel_cog's shape "
                             f"{accel_cog.shape}, roll, pitch and seat_heave_accel its leading {lead}")
        msdv_increment = np.empty((self.n, self._n_msdv))
        comfort_dose = np.empty(self.comfort_meter.shape)
        _chain_kernel(accel_cog, outputs.angular_velocity, outputs.angular_acceleration, outputs.roll, outputs.pitch,
                      seat_accel, self.gravity, self.msdv_meter.fs, self._coefficients, self._seat_channels,
                      self._seat_column, self._sections, self._msdv_state, self._msdv_squared, msdv_increment,
                      self._comfort_state, self._comfort_mean_square, self._comfort_k_squared,
                      self._comfort_occupant, self.comfort_meter.alpha, comfort_dose)
        return msdv_increment.reshape(self.msdv_meter.shape), comfort_dose
