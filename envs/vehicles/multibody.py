"""A small linear multibody assembler: M q̈ + C q̇ + K q = K_u u + C_u u̇ + Q.

A model is DATA: bodies with their generalised coordinates, attachment points given as kinematic
Jacobian rows, and spring-damper elements between two points (or between a point and a base
input such as the road under a tyre). :func:`assemble` turns those lists into the matrices.

* A Jacobian row maps the generalised coordinates to one scalar displacement of a point, e.g.
  the front-left suspension point of a bus body, ``z_E = z_s + e_uf φ_s − l_f θ_s``, is
  ``{"body.z": 1, "body.roll": e_uf, "body.pitch": -l_f}``. A row may equally be an angle
  (``{"body.roll": 1}``), so a rotational spring (an anti-roll bar) is the same element.
* An element with stiffness k and damping c between rows a and b (b may be absent, and a base
  input u may be attached to the lower end) stores the potential ½ k (a·q − b·q − u)² and the
  dissipation ½ c (a·q̇ − b·q̇ − u̇)²; Lagrange's equations give K = Σ k dᵀd with d = a − b,
  K_u[:, u] = Σ k dᵀ and likewise C, C_u.

Small-angle kinematics: x forward, y left, z up; a point at (x, y) on a body moves vertically by
``z + y·roll − x·pitch`` (positive pitch lowers the front).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

COORDINATE_KINDS = ("heave", "roll", "pitch")
"""Kinds of generalised coordinate a body may carry: vertical translation [m], rotations [rad]."""


@dataclass(frozen=True)
class Body:
    """A rigid body with its generalised coordinates.

    Attributes
    ----------
    name : str
        Prefix of its coordinates: ``"<name>.heave"``, ``"<name>.roll"``, ``"<name>.pitch"``.
    mass : float
        Mass [kg] (inertia of the heave coordinate).
    roll_inertia, pitch_inertia : float
        Moments of inertia about the body's x and y axes through its CoG [kg m²].
    coordinates : tuple of str
        Which of :data:`COORDINATE_KINDS` the body has, in the order they appear in q.
    """

    name: str
    mass: float
    roll_inertia: float = 0.0
    pitch_inertia: float = 0.0
    coordinates: tuple[str, ...] = ("heave",)

    def __post_init__(self):
        unknown = set(self.coordinates) - set(COORDINATE_KINDS)
        if unknown:
            raise ValueError(f"Body {self.name!r}: coordinates {sorted(unknown)} not in {COORDINATE_KINDS}")
        if self.mass <= 0:
            raise ValueError(f"Body {self.name!r}: mass must be > 0 kg, got {self.mass}")
        for kind, inertia in (("roll", self.roll_inertia), ("pitch", self.pitch_inertia)):
            if kind in self.coordinates and inertia <= 0:
                raise ValueError(f"Body {self.name!r}: {kind}_inertia must be > 0 kg m², got {inertia}")

    def coordinate(self, kind: str) -> str:
        """Name of this body's coordinate of ``kind`` (e.g. ``"sprung.roll"``)."""
        if kind not in self.coordinates:
            raise ValueError(f"Body {self.name!r} has no {kind!r} coordinate (has {self.coordinates})")
        return f"{self.name}.{kind}"

    def point(self, x: float = 0.0, y: float = 0.0) -> dict[str, float]:
        """Jacobian row of the vertical displacement of the body point at (x, y) from its CoG [m].

        Small angles: z_point = z + y·roll − x·pitch (positive pitch lowers the front).
        """
        weights = {"heave": 1.0, "roll": y, "pitch": -x}
        return {self.coordinate(kind): weights[kind] for kind in self.coordinates if weights[kind] != 0.0}

    def angle(self, kind: str) -> dict[str, float]:
        """Jacobian row of one of the body's angles (``"roll"`` or ``"pitch"``), for rotational springs."""
        return {self.coordinate(kind): 1.0}


@dataclass(frozen=True)
class Element:
    """A linear spring and damper in parallel between two Jacobian rows.

    The deflection is ``upper·q − lower·q − u`` with ``u`` the named base input (if any), so a
    compressed tyre (road up, wheel down) has negative deflection and pushes the wheel up.

    Attributes
    ----------
    name : str
        For error messages and element-force tables.
    upper : Mapping[str, float]
        Jacobian row of the upper (or first) end.
    stiffness : float
        k [N/m] or [N m/rad] for angle rows, ≥ 0.
    damping : float
        c [N s/m] or [N m s/rad], ≥ 0.
    lower : Mapping[str, float] or None
        Jacobian row of the lower end; None for an end fixed to ground or to a base input.
    base_input : str or None
        Name of the base-excitation input (displacement u, velocity u̇) at the lower end.
    """

    name: str
    upper: Mapping[str, float]
    stiffness: float
    damping: float = 0.0
    lower: Mapping[str, float] | None = None
    base_input: str | None = None

    def __post_init__(self):
        if self.stiffness < 0 or self.damping < 0:
            raise ValueError(
                f"Element {self.name!r}: stiffness and damping must be >= 0, got {self.stiffness}, {self.damping}"
            )


@dataclass(frozen=True)
class LinearSystem:
    """Assembled matrices of M q̈ + C q̇ + K q = K_u u + C_u u̇ + Q.

    Attributes
    ----------
    coordinates : tuple of str
        Names of q, in order.
    inputs : tuple of str
        Names of the base inputs u, in order.
    mass, damping, stiffness : numpy.ndarray, (n, n)
        M (diagonal), C, K.
    input_stiffness, input_damping : numpy.ndarray, (n, m)
        K_u and C_u.
    heave_mass : numpy.ndarray, (n,)
        Mass carried by each heave coordinate [kg], zero for rotations (for gravity loads).
    """

    coordinates: tuple[str, ...]
    inputs: tuple[str, ...]
    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    input_stiffness: np.ndarray
    input_damping: np.ndarray
    heave_mass: np.ndarray

    def row(self, terms: Mapping[str, float]) -> np.ndarray:
        """Dense Jacobian row (n,) from a sparse ``{coordinate: coefficient}`` mapping."""
        index = {name: i for i, name in enumerate(self.coordinates)}
        dense = np.zeros(len(self.coordinates))
        for name, coefficient in terms.items():
            if name not in index:
                raise ValueError(f"unknown coordinate {name!r}; coordinates are {self.coordinates}")
            dense[index[name]] += coefficient
        return dense

    def state_space(self) -> tuple[np.ndarray, np.ndarray]:
        """A, B of ẋ = A x + B w with x = [q, q̇] and w = [u, u̇, Q].

        Returns
        -------
        A : (2n, 2n)
        B : (2n, 2m + n)
        """
        n, m = len(self.coordinates), len(self.inputs)
        inverse_mass = np.diag(1.0 / np.diag(self.mass))
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -inverse_mass @ self.stiffness
        a[n:, n:] = -inverse_mass @ self.damping
        b = np.zeros((2 * n, 2 * m + n))
        b[n:, :m] = inverse_mass @ self.input_stiffness
        b[n:, m : 2 * m] = inverse_mass @ self.input_damping
        b[n:, 2 * m :] = inverse_mass
        return a, b

    def gravity_force(self, gravity: float = 9.81) -> np.ndarray:
        """Generalised gravity force (n,) [N]: −g times the mass on each heave coordinate."""
        return -gravity * self.heave_mass

    def static_displacement(self, force: np.ndarray) -> np.ndarray:
        """q solving K q = Q for a constant generalised force (n,) (all bases at u = 0)."""
        return np.linalg.solve(self.stiffness, force)

    def modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Damped modes: undamped natural frequencies [Hz] and damping ratios, sorted by frequency.

        From the eigenvalues λ = −ζω ± iω√(1−ζ²) of A (one of each conjugate pair; real
        eigenvalues of over-damped modes are reported with ζ ≥ 1 paired by magnitude).
        """
        a, _ = self.state_space()
        eigenvalues = np.linalg.eigvals(a)
        oscillatory = eigenvalues[eigenvalues.imag > 1e-9]
        omega = np.abs(oscillatory)
        order = np.argsort(omega)
        return omega[order] / (2 * np.pi), (-oscillatory.real / omega)[order]


def assemble(bodies: Sequence[Body], elements: Sequence[Element], inputs: Sequence[str] = ()) -> LinearSystem:
    """Assemble M, C, K, K_u, C_u from bodies and elements (Lagrange's equations, linear elements).

    Parameters
    ----------
    bodies : sequence of Body
        Their coordinates, in order, make up q.
    elements : sequence of Element
        Springs/dampers; every coordinate and base input they name must exist.
    inputs : sequence of str
        Names of the base inputs u, in order.

    Raises
    ------
    ValueError
        Naming the element and the unknown coordinate or input.
    """
    coordinates = tuple(body.coordinate(kind) for body in bodies for kind in body.coordinates)
    if len(set(coordinates)) != len(coordinates):
        raise ValueError(f"duplicate coordinate names in {coordinates}")
    inertia = {"heave": lambda b: b.mass, "roll": lambda b: b.roll_inertia, "pitch": lambda b: b.pitch_inertia}
    mass_diagonal = np.array([inertia[kind](body) for body in bodies for kind in body.coordinates], dtype=float)
    heave_mass = np.array([body.mass if kind == "heave" else 0.0 for body in bodies for kind in body.coordinates])
    n, m = len(coordinates), len(inputs)
    index = {name: i for i, name in enumerate(coordinates)}
    input_index = {name: j for j, name in enumerate(inputs)}

    stiffness = np.zeros((n, n))
    damping = np.zeros((n, n))
    input_stiffness = np.zeros((n, m))
    input_damping = np.zeros((n, m))
    for element in elements:
        relative = np.zeros(n)  # d = a − b, the element's deflection row
        for sign, terms in ((1.0, element.upper), (-1.0, element.lower or {})):
            for name, coefficient in terms.items():
                if name not in index:
                    raise ValueError(f"Element {element.name!r}: unknown coordinate {name!r}; known {coordinates}")
                relative[index[name]] += sign * coefficient
        stiffness += element.stiffness * np.outer(relative, relative)  # ∂²(½ k (d·q)²)/∂q²
        damping += element.damping * np.outer(relative, relative)
        if element.base_input is not None:
            if element.base_input not in input_index:
                raise ValueError(f"Element {element.name!r}: unknown base input {element.base_input!r}; known {inputs}")
            column = input_index[element.base_input]
            input_stiffness[:, column] += element.stiffness * relative  # −∂(½ k (d·q − u)²)/∂q, the u part
            input_damping[:, column] += element.damping * relative
    return LinearSystem(
        coordinates=coordinates,
        inputs=tuple(inputs),
        mass=np.diag(mass_diagonal),
        damping=damping,
        stiffness=stiffness,
        input_stiffness=input_stiffness,
        input_damping=input_damping,
        heave_mass=heave_mass,
    )
