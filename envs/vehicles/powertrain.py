"""Battery-electric and diesel powertrains with friction brakes and regen blending, batched over N vehicles.

One substep turns a commanded longitudinal tyre force per vehicle into axle forces, drive + and
brake − per axle (the ``axle_force_x`` of the shared vehicle contract), and books the energy:

* **Traction** (command > 0) on the driven axle(s), limited by shaft torque ``T_max i / r``, shaft power
  ``P_max / v``, adhesion ``μ F_z,driven`` and, for a battery, the energy left in it.
* **Braking** (command < 0) is blended between regeneration on the driven axle(s) and friction brakes
  split by the brake distribution. The regen force available is (spec ``car_and_powertrain.md``, regen limit)

      F_regen,max(v) = min(T_regen i / r, P_regen / v, μ F_z,driven, m a_regen,cap) · f_fade(v) · f_SoC

  with a smooth low-speed fade ``f_fade`` (0 below ``fade_speed_low``, 1 above ``fade_speed_high``) and a
  linear derate ``f_SoC`` from 1 at ``soc_derate_start`` to 0 at SoC = 1 [E]. The spec writes the limit as a
  deceleration "minus resistances": here the command is the force at the tyres, so the resistances (drag,
  rolling) are already taken out by the caller (:meth:`Powertrain.force_for_acceleration`).
* **Blending**: the regen target is ``share · brake demand`` with share = 1 (``regen_first``: regen up to its
  limit, friction fills the rest, as the I-PACE), a configured constant (``fixed_ratio``), or the per-vehicle
  ``regen_share`` command in [0, 1] (``commanded``, the RL action). The regen force then moves towards its
  target at most ``m a_regen,cap / onset_time`` newtons per second (onset ramp of 0.5–1 s, spec comfort
  targets); it never exceeds the brake demand or its available limit, so a fall in either is followed at
  once and the friction brakes take up whatever regen does not give.

Energy per substep (all in J, ≥ 0 except the battery change): at the wheel ``E = F v dt``; motor + inverter
efficiency η_m both ways; battery discharge and charge efficiencies η_d, η_c (their product is the round trip);
diesel: fuel energy = traction energy / engine efficiency. The books close exactly:

    fuel_energy − battery_energy_change = traction_energy − regen_wheel_energy + drive_loss + battery_loss

State (N, len(STATE_NAMES)) float64: the regen force now applied [N], the state of charge [-] and the
accumulated energies [J]. The substep is written once with numpy array operations that numba also compiles;
``Powertrain(..., fused=True)`` runs the compiled copy and ``fused=False`` the numpy one (tests: they agree).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Annotated, Literal

import numba
import numpy as np
from kinetosis.envs.config import FrozenModel, load_yaml, resolve_config, tagged
from pydantic import Field, PositiveFloat, model_validator

Fraction = Annotated[float, Field(ge=0.0, le=1.0)]
Efficiency = Annotated[float, Field(gt=0.0, le=1.0)]
NonNegativeFloat = Annotated[float, Field(ge=0.0)]

BLENDING_STRATEGIES = ("regen_first", "fixed_ratio", "commanded")
STATE_NAMES = (
    "regen_force",  # regen force now applied at the wheels [N], carried for the ramp limit
    "soc",  # battery state of charge [-]; constant for a vehicle without battery
    "traction_energy",  # drive energy delivered at the wheels [J]
    "regen_wheel_energy",  # braking energy taken back by the motors at the wheels [J]
    "regen_battery_energy",  # part of it stored in the battery [J]
    "friction_energy",  # energy dissipated by the friction brakes [J]
    "drive_loss",  # motor + inverter losses, or engine losses for a diesel [J]
    "battery_loss",  # battery charge and discharge losses [J]
    "battery_energy_change",  # net change of the energy stored in the battery [J]
    "fuel_energy",  # fuel energy burnt (diesel) [J]
)
STATE_INDEX = {name: index for index, name in enumerate(STATE_NAMES)}
_SPEED_FLOOR = 1e-2  # m/s; P / v is evaluated at max(v, this) so a power limit at stand-still stays finite
_JOULES_PER_KWH = 3.6e6


def _axle_shares_ok(shares: tuple[float, ...], what: str) -> None:
    if any(share < 0 for share in shares) or abs(sum(shares) - 1.0) > 1e-9:
        raise ValueError(f"{what} must be non-negative fractions per axle summing to 1, got {list(shares)}")


class DriveParams(FrozenModel):
    """Traction side: motors (electric) or engine (diesel) behind one fixed reduction."""

    kind: Literal["electric", "diesel"]
    torque_max: tagged(PositiveFloat)  # shaft torque of all motors (or the engine) together [N m]
    power_max: tagged(PositiveFloat)  # shaft power limit, traction [W]
    gear_ratio: tagged(PositiveFloat)  # shaft to wheel reduction [-]
    wheel_radius: tagged(PositiveFloat)  # rolling radius [m]
    efficiency: tagged(Efficiency)  # motor + inverter (electric) or engine brake efficiency (diesel) [-]
    axle_share: tuple[float, ...]  # fraction of drive and regen force per axle, front to rear [-]
    adhesion_coefficient: tagged(PositiveFloat)  # tyre-road peak friction μ used for the adhesion limit [-]

    @model_validator(mode="after")
    def _shares(self) -> DriveParams:
        _axle_shares_ok(self.axle_share, "drive.axle_share")
        return self


class RegenParams(FrozenModel):
    """Regenerative braking through the drive motors and its blending with the friction brakes."""

    torque_max: tagged(PositiveFloat)  # motor braking torque limit, all motors [N m]
    power_max: tagged(PositiveFloat)  # motor braking power limit [W]
    decel_max: tagged(PositiveFloat)  # cap on the regen deceleration m a_cap (e.g. I-PACE 0.4 g) [m/s²]
    onset_time: tagged(NonNegativeFloat)  # time to ramp from 0 to the full decel_max; 0 means no ramp [s]
    fade_speed_low: tagged(NonNegativeFloat)  # regen is 0 below this speed [m/s]
    fade_speed_high: tagged(PositiveFloat)  # regen fully available above this speed [m/s]
    soc_derate_start: tagged(Annotated[float, Field(ge=0.0, lt=1.0)])  # SoC where the linear derate to 0 starts
    blending: Literal["regen_first", "fixed_ratio", "commanded"]
    fixed_ratio: tagged(Fraction) = 1.0  # regen share of the brake demand under fixed_ratio [-]

    @model_validator(mode="after")
    def _fade(self) -> RegenParams:
        if self.fade_speed_high <= self.fade_speed_low:
            raise ValueError(
                f"regen.fade_speed_high ({self.fade_speed_high}) must exceed fade_speed_low ({self.fade_speed_low})"
            )
        return self

    @property
    def ramp_rate_per_mass(self) -> float:
        """Largest rate of change of the regen force per unit vehicle mass [N/(s kg) = m/s³]."""
        return self.decel_max / self.onset_time if self.onset_time > 0 else np.inf


class BatteryParams(FrozenModel):
    """Traction battery: usable capacity and charge/discharge efficiencies."""

    capacity_kwh: tagged(PositiveFloat)  # usable energy [kWh]
    charge_efficiency: tagged(Efficiency)  # stored / terminal energy while charging [-]
    discharge_efficiency: tagged(Efficiency)  # terminal / stored energy while discharging [-]
    initial_soc: tagged(Fraction)  # state of charge at reset [-]

    @property
    def capacity(self) -> float:
        """Usable energy [J]."""
        return self.capacity_kwh * _JOULES_PER_KWH


class BrakeParams(FrozenModel):
    """Friction (service) brakes."""

    decel_max: tagged(PositiveFloat)  # largest friction-brake deceleration [m/s²]
    axle_share: tuple[float, ...]  # brake force distribution per axle, front to rear [-]

    @model_validator(mode="after")
    def _shares(self) -> BrakeParams:
        _axle_shares_ok(self.axle_share, "brakes.axle_share")
        return self


class PowertrainParams(FrozenModel):
    """One ``configs/powertrains/*.yaml`` file."""

    name: str
    description: str
    drive: DriveParams
    brakes: BrakeParams
    regen: RegenParams | None = None
    battery: BatteryParams | None = None

    @model_validator(mode="after")
    def _consistent(self) -> PowertrainParams:
        if len(self.drive.axle_share) != len(self.brakes.axle_share):
            raise ValueError(
                f"drive.axle_share has {len(self.drive.axle_share)} axles, brakes.axle_share "
                f"{len(self.brakes.axle_share)}: they must match"
            )
        if self.drive.kind == "electric" and self.battery is None:
            raise ValueError("an electric drive needs a battery section")
        if self.drive.kind == "diesel" and (self.battery is not None or self.regen is not None):
            raise ValueError("a diesel drive takes neither battery nor regen sections")
        return self


def load_powertrain_params(name_or_path: str) -> PowertrainParams:
    """A shipped powertrain by name (``ev_saloon``, ``diesel_coach``, ...) or a YAML file path."""
    return load_yaml(resolve_config(name_or_path, "powertrains"), PowertrainParams)


@dataclass(frozen=True)
class PowertrainOutputs:
    """What one substep produced, arrays with a leading axis of N vehicles (energies of this substep)."""

    axle_force_x: np.ndarray  # (N, n_axles) longitudinal tyre force per axle, drive +, brake − [N]
    drive_force: np.ndarray  # (N,) traction force at the wheels [N]
    regen_force: np.ndarray  # (N,) regenerative braking force, magnitude [N]
    friction_force: np.ndarray  # (N,) friction braking force, magnitude [N]
    regen_available: np.ndarray  # (N,) regen force the powertrain could give now, magnitude [N]
    traction_energy: np.ndarray  # (N,) [J]
    regen_wheel_energy: np.ndarray  # (N,) [J]
    regen_battery_energy: np.ndarray  # (N,) [J]
    friction_energy: np.ndarray  # (N,) [J]
    drive_loss: np.ndarray  # (N,) [J]
    battery_loss: np.ndarray  # (N,) [J]
    battery_energy_change: np.ndarray  # (N,) [J]
    fuel_energy: np.ndarray  # (N,) [J]
    soc: np.ndarray  # (N,) state of charge after the substep [-]


def _substep_kernel(state, force_command, speed, driven_axle_load, regen_share, adhesion, dt,
                    traction_torque_force, traction_power, drive_efficiency, has_battery, capacity,
                    charge_efficiency, discharge_efficiency, has_regen, regen_torque_force, regen_power,
                    regen_decel_force, regen_rate, fade_low, fade_high, soc_derate_start, friction_force_max):
    """One substep for N vehicles; array operations only, so numba compiles the same source."""
    speed = np.maximum(speed, 0.0)
    speed_safe = np.maximum(speed, _SPEED_FLOOR)
    soc = state[:, 1]
    drive_demand = np.maximum(force_command, 0.0)
    brake_demand = np.maximum(-force_command, 0.0)
    adhesion_force = adhesion * np.maximum(driven_axle_load, 0.0)

    drive_cap = np.minimum(np.minimum(traction_torque_force, traction_power / speed_safe), adhesion_force)
    if has_battery:
        # energy drawn this substep F v dt / (η_m η_d) may not exceed what the battery holds
        drive_cap = np.minimum(drive_cap, soc * capacity * drive_efficiency * discharge_efficiency / (speed_safe * dt))
    drive_force = np.minimum(drive_demand, drive_cap)

    if has_regen:
        # spec car_and_powertrain.md, regen limit: min(T i / r, P / v, μ g · driven-axle load share), capped at m a_cap
        limit = np.minimum(np.minimum(regen_torque_force, regen_power / speed_safe),
                           np.minimum(adhesion_force, regen_decel_force))
        ramp = np.minimum(np.maximum((speed - fade_low) / (fade_high - fade_low), 0.0), 1.0)
        fade = ramp * ramp * (3.0 - 2.0 * ramp)  # smoothstep: C¹ fade-in between the two speeds [E]
        derate = np.minimum(np.maximum((1.0 - soc) / (1.0 - soc_derate_start), 0.0), 1.0)  # linear to 0 at SoC 1 [E]
        # energy stored this substep F v dt η_m η_c may not exceed the room left in the battery
        room = (1.0 - soc) * capacity / (drive_efficiency * charge_efficiency * speed_safe * dt)
        available = np.minimum(limit * fade * derate, room)
        previous = state[:, 0]
        ramped = np.minimum(np.maximum(regen_share * brake_demand, previous - regen_rate * dt),
                            previous + regen_rate * dt)
        regen_force = np.minimum(np.minimum(ramped, brake_demand), available)
    else:
        available = np.zeros_like(speed)
        regen_force = np.zeros_like(speed)
    friction_force = np.minimum(brake_demand - regen_force, friction_force_max)

    traction_energy = drive_force * speed * dt
    regen_wheel_energy = regen_force * speed * dt
    friction_energy = friction_force * speed * dt
    if has_battery:
        terminal_out = traction_energy / drive_efficiency  # battery terminals → motors, traction
        drawn = terminal_out / discharge_efficiency
        terminal_in = regen_wheel_energy * drive_efficiency  # motors → battery terminals, regen
        stored = terminal_in * charge_efficiency
        drive_loss = (terminal_out - traction_energy) + (regen_wheel_energy - terminal_in)
        battery_loss = (drawn - terminal_out) + (terminal_in - stored)
        battery_change = stored - drawn
        fuel_energy = np.zeros_like(speed)
        # clipping only removes rounding: the energy caps above keep the SoC in [0, 1]
        new_soc = np.minimum(np.maximum(soc + battery_change / capacity, 0.0), 1.0)
    else:
        stored = np.zeros_like(speed)
        battery_loss = np.zeros_like(speed)
        battery_change = np.zeros_like(speed)
        fuel_energy = traction_energy / drive_efficiency  # engine brake efficiency
        drive_loss = fuel_energy - traction_energy
        new_soc = soc

    new_state = np.empty_like(state)
    new_state[:, 0] = regen_force
    new_state[:, 1] = new_soc
    new_state[:, 2] = state[:, 2] + traction_energy
    new_state[:, 3] = state[:, 3] + regen_wheel_energy
    new_state[:, 4] = state[:, 4] + stored
    new_state[:, 5] = state[:, 5] + friction_energy
    new_state[:, 6] = state[:, 6] + drive_loss
    new_state[:, 7] = state[:, 7] + battery_loss
    new_state[:, 8] = state[:, 8] + battery_change
    new_state[:, 9] = state[:, 9] + fuel_energy
    step_energies = np.empty((state.shape[0], 8))
    step_energies[:, 0] = traction_energy
    step_energies[:, 1] = regen_wheel_energy
    step_energies[:, 2] = stored
    step_energies[:, 3] = friction_energy
    step_energies[:, 4] = drive_loss
    step_energies[:, 5] = battery_loss
    step_energies[:, 6] = battery_change
    step_energies[:, 7] = fuel_energy
    return new_state, drive_force, regen_force, friction_force, available, step_energies


_substep_fused = numba.njit(cache=True)(_substep_kernel)


def _as_vector(values, n: int, name: str) -> np.ndarray:
    array = np.asarray(values, dtype=np.float64)
    if array.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},) (one value per vehicle), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite")
    return array


@dataclass(frozen=True)
class Powertrain:
    """A powertrain and brake set for vehicles of one mass, stepping N of them at once.

    Parameters
    ----------
    params
        The validated configuration.
    mass
        Vehicle mass [kg] (the chassis's, one source of truth); turns the deceleration limits into forces.
    fused
        Run the numba-compiled substep (True) or the numpy reference (False).
    """

    params: PowertrainParams
    mass: float
    fused: bool = True

    def __post_init__(self) -> None:
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be a positive number of kg, got {self.mass}")

    @property
    def n_axles(self) -> int:
        """Number of axles the forces are given for."""
        return len(self.params.drive.axle_share)

    @property
    def has_regen(self) -> bool:
        """Whether the drive can brake regeneratively."""
        return self.params.regen is not None

    def force_for_acceleration(self, acceleration, resistance_force=0.0) -> np.ndarray:
        """Tyre force command [N] for a longitudinal acceleration [m/s²] against resistances [N] (drag, rolling,
        grade; positive when they retard): ``F = m a + F_res`` (Newton's second law along the path)."""
        return self.mass * np.asarray(acceleration, dtype=np.float64) + np.asarray(resistance_force, np.float64)

    def initial_state(self, n: int, soc=None) -> np.ndarray:
        """State (n, len(STATE_NAMES)) with zero regen and energies; SoC from ``soc`` or the config."""
        if n < 1:
            raise ValueError(f"n must be at least 1 vehicle, got {n}")
        state = np.zeros((n, len(STATE_NAMES)))
        state[:, STATE_INDEX["soc"]] = self._soc_values(n, soc)
        return state

    def reset(self, state: np.ndarray, mask, soc=None) -> np.ndarray:
        """A copy of ``state`` with the rows where ``mask`` is True set to :meth:`initial_state`."""
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != (state.shape[0],):
            raise ValueError(f"mask must have shape ({state.shape[0]},), got {mask.shape}")
        fresh = self.initial_state(state.shape[0], soc)
        return np.where(mask[:, None], fresh, state)

    def _soc_values(self, n: int, soc) -> np.ndarray:
        battery = self.params.battery
        if soc is None:
            return np.full(n, battery.initial_soc if battery is not None else 1.0)
        values = np.broadcast_to(np.asarray(soc, dtype=np.float64), (n,)).copy()
        if not np.all((values >= 0.0) & (values <= 1.0)):
            raise ValueError(f"soc must lie in [0, 1], got {values}")
        return values

    def substep(self, state: np.ndarray, force_command, speed, driven_axle_load, dt: float, regen_share=None,
                adhesion_coefficient=None) -> tuple[np.ndarray, PowertrainOutputs]:
        """Advance N powertrains by one substep.

        Parameters
        ----------
        state
            (N, len(STATE_NAMES)) from :meth:`initial_state` or a previous substep.
        force_command
            (N,) commanded longitudinal tyre force, drive + / brake − [N].
        speed
            (N,) forward speed [m/s]; negative values (numerical creep at rest) count as 0.
        driven_axle_load
            (N,) vertical tyre load on the driven axle(s) [N], from the chassis (load transfer included).
        dt
            Substep length [s], > 0.
        regen_share
            (N,) regen share of the brake demand in [0, 1]; required under ``commanded`` blending only.
        adhesion_coefficient
            (N,) tyre-road friction μ [-] under each vehicle; the config's value when None.

        Returns
        -------
        new_state, outputs
        """
        state = np.asarray(state, dtype=np.float64)
        n = state.shape[0]
        if state.shape != (n, len(STATE_NAMES)):
            raise ValueError(f"state must have shape (N, {len(STATE_NAMES)}), got {state.shape}")
        if not (np.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a positive number of seconds, got {dt}")
        force_command = _as_vector(force_command, n, "force_command")
        speed = _as_vector(speed, n, "speed")
        driven_axle_load = _as_vector(driven_axle_load, n, "driven_axle_load")
        if adhesion_coefficient is None:
            adhesion = np.full(n, self.params.drive.adhesion_coefficient)
        else:
            adhesion = _as_vector(adhesion_coefficient, n, "adhesion_coefficient")
            if np.any(adhesion < 0):
                raise ValueError("adhesion_coefficient must be ≥ 0")
        share = self._regen_share(regen_share, n)
        kernel = _substep_fused if self.fused else _substep_kernel
        new_state, drive_force, regen_force, friction_force, available, energies = kernel(
            state, force_command, speed, driven_axle_load, share, adhesion, float(dt), *self._kernel_constants
        )
        axle_force_x = self._axle_forces(drive_force, regen_force, friction_force)
        outputs = PowertrainOutputs(
            axle_force_x, drive_force, regen_force, friction_force, available, *energies.T,
            soc=new_state[:, STATE_INDEX["soc"]],
        )
        return new_state, outputs

    def advance(self, state: np.ndarray, force_command: np.ndarray, speed: np.ndarray, driven_axle_load: np.ndarray,
                dt: float, regen_share: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`substep` for the simulation core: the new state and the axle forces (N, n_axles) [N] only.

        The caller guarantees what :meth:`substep` checks (float64 (N,) finite inputs, a share in [0, 1] under
        ``commanded`` blending and None otherwise, dt > 0); the config's adhesion coefficient applies. The same
        kernel, so the same bits as :meth:`substep`; it skips the checks and the outputs record, which cost more
        than the kernel for one vehicle.
        """
        n = state.shape[0]
        if regen_share is None:
            regen_share = self._uncommanded_share(n)
        adhesion = np.full(n, self.params.drive.adhesion_coefficient)
        kernel = _substep_fused if self.fused else _substep_kernel
        new_state, drive_force, regen_force, friction_force, _, _ = kernel(
            state, force_command, speed, driven_axle_load, regen_share, adhesion, float(dt), *self._kernel_constants
        )
        return new_state, self._axle_forces(drive_force, regen_force, friction_force)

    def _axle_forces(self, drive_force, regen_force, friction_force) -> np.ndarray:
        """(N, n_axles) longitudinal tyre forces [N]: drive minus regen by the drive's axle shares, friction by the
        brakes'."""
        drive_share, brake_share = self._axle_shares
        return np.outer(drive_force - regen_force, drive_share) - np.outer(friction_force, brake_share)

    @cached_property
    def _axle_shares(self) -> tuple[np.ndarray, np.ndarray]:
        return np.asarray(self.params.drive.axle_share), np.asarray(self.params.brakes.axle_share)

    @cached_property
    def _kernel_constants(self) -> tuple:
        """The scalar parameters of :func:`_substep_kernel`, in its order, in SI units (forces at the wheels)."""
        drive, regen, battery = self.params.drive, self.params.regen, self.params.battery
        wheel_force_per_torque = drive.gear_ratio / drive.wheel_radius  # F = T i / r
        return (
            drive.torque_max * wheel_force_per_torque, drive.power_max, drive.efficiency,
            battery is not None, battery.capacity if battery else 1.0,
            battery.charge_efficiency if battery else 1.0, battery.discharge_efficiency if battery else 1.0,
            regen is not None, regen.torque_max * wheel_force_per_torque if regen else 0.0,
            regen.power_max if regen else 0.0, regen.decel_max * self.mass if regen else 0.0,
            regen.ramp_rate_per_mass * self.mass if regen else 0.0, regen.fade_speed_low if regen else 0.0,
            regen.fade_speed_high if regen else 1.0, regen.soc_derate_start if regen else 0.0,
            self.params.brakes.decel_max * self.mass,
        )

    def _uncommanded_share(self, n: int) -> np.ndarray:
        """(n,) regen share without a command: the fixed ratio under ``fixed_ratio`` blending, else 1."""
        regen = self.params.regen
        return np.full(n, regen.fixed_ratio if regen is not None and regen.blending == "fixed_ratio" else 1.0)

    def _regen_share(self, regen_share, n: int) -> np.ndarray:
        regen = self.params.regen
        if regen is None or regen.blending != "commanded":
            if regen_share is not None:
                blending = "no regen" if regen is None else f"blending {regen.blending!r}"
                raise ValueError(f"regen_share is only taken under 'commanded' blending; {self.params.name} has "
                                 f"{blending}")
            return self._uncommanded_share(n)
        if regen_share is None:
            raise ValueError(f"{self.params.name} uses 'commanded' regen blending: pass regen_share (N,) in [0, 1]")
        share = _as_vector(regen_share, n, "regen_share")
        if np.any((share < 0.0) | (share > 1.0)):
            raise ValueError(f"regen_share must lie in [0, 1], got values from {share.min()} to {share.max()}")
        return share
