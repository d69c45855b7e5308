"""Per-vehicle random streams for batched excitation generators (wind turbulence, deck motion).

A vector env of N vehicles must reproduce N single envs seeded alike, step for step, to the bit, also when
only some vehicles restart with new seeds (Gymnasium autoreset). So every vehicle owns its numpy Generator and
its draws never depend on N or on the other vehicles: :class:`VehicleNormals` holds one standard-normal stream
per vehicle, read in blocks so that a step costs an array slice and a refill one generator call per vehicle.

Seeds follow :class:`kinetosis.envs.world.road.RoadProfile`: a sequence of N seeds (one per vehicle), or one
int/SeedSequence whose N children (``SeedSequence.spawn``) seed the vehicles, or one Generator whose N spawned
children do.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

SeedLike = int | np.random.SeedSequence | np.random.Generator | None

DEFAULT_BLOCK_SIZE = 4096
"""Values drawn per vehicle per refill."""


def as_generator(seed: SeedLike, bit_generator: type[np.random.BitGenerator] = np.random.PCG64) -> np.random.Generator:
    """The Generator itself, or a new Generator on ``bit_generator`` (PCG64: numpy's default_rng) seeded from an
    int/SeedSequence/None."""
    return seed if isinstance(seed, np.random.Generator) else np.random.Generator(bit_generator(seed))


def vehicle_generators(
    seed: SeedLike | Sequence[SeedLike], n_vehicles: int, bit_generator: type[np.random.BitGenerator] = np.random.PCG64
) -> list[np.random.Generator]:
    """One independent Generator per vehicle.

    Parameters
    ----------
    seed : int, SeedSequence, Generator, None, or a sequence of N of those
        A sequence gives vehicle i its entry i. One int/SeedSequence/None is spawned into N child
        SeedSequences (vehicle i gets child i, as RoadProfile does); one Generator into N child Generators.
    n_vehicles : int
        N, ≥ 1.
    bit_generator : BitGenerator class
        What Generators built from ints/SeedSequences run on (PCG64, numpy's default; SFC64 draws normals ~1.2×
        as fast). Given Generators keep their own, and so do their spawned children.

    Raises
    ------
    ValueError
        A sequence of the wrong length, or one Generator object given for two vehicles (they would share a
        stream, so neither would be reproducible alone).
    """
    if n_vehicles < 1:
        raise ValueError(f"n_vehicles must be >= 1, got {n_vehicles}")
    if isinstance(seed, Sequence) and not isinstance(seed, str):
        if len(seed) != n_vehicles:
            raise ValueError(f"seed: got a sequence of {len(seed)}, accepted: one seed per vehicle ({n_vehicles})")
        generators = [as_generator(entry, bit_generator) for entry in seed]
        _require_distinct(generators, "seed")
        return generators
    if isinstance(seed, np.random.Generator):
        return seed.spawn(n_vehicles)
    sequence = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return [np.random.Generator(bit_generator(child)) for child in sequence.spawn(n_vehicles)]


def _require_distinct(generators: list[np.random.Generator], name: str) -> None:
    if len({id(generator) for generator in generators}) != len(generators):
        raise ValueError(f"{name}: the same Generator object appears twice, accepted: one Generator per vehicle")


class VehicleNormals:
    """N independent standard-normal streams, one numpy Generator per vehicle, read in blocks.

    Vehicle i's values are its Generator's ``standard_normal`` stream in order (numpy's normal stream does
    not depend on how it is split into calls), so its draws depend only on its own seed and the sizes
    drawn, never on N or on the other vehicles. All vehicles share one read position: :meth:`draw` is a
    slice of an (N, block) buffer; when the block runs out, a new buffer holds the unread tail plus fresh
    values, one Generator call per vehicle. :meth:`reseed` refills the reseeded vehicles' unread part
    from their new Generators.

    Parameters
    ----------
    seed : int, SeedSequence, Generator, None, or a sequence of N of those
        See :func:`vehicle_generators`.
    n_vehicles : int
        N, ≥ 1.
    block_size : int
        Values per vehicle per refill, ≥ 1 (a larger draw refills with just as many as it needs).
    """

    def __init__(
        self, seed: SeedLike | Sequence[SeedLike], n_vehicles: int, block_size: int = DEFAULT_BLOCK_SIZE
    ) -> None:
        if block_size < 1:
            raise ValueError(f"block_size must be >= 1, got {block_size}")
        self.n_vehicles = int(n_vehicles)
        self.block_size = int(block_size)
        self._generators = vehicle_generators(seed, self.n_vehicles)
        self._buffer = np.empty((self.n_vehicles, 0))
        self._readable = self._read_only(self._buffer)
        self._position = 0

    @property
    def generators(self) -> tuple[np.random.Generator, ...]:
        """The vehicles' Generators, in vehicle order (values already buffered have been taken from them)."""
        return tuple(self._generators)

    def draw(self, shape_per_vehicle: tuple[int, ...] | int) -> np.ndarray:
        """The next prod(shape) values of every vehicle's stream, shape (N, *shape), read-only.

        Parameters
        ----------
        shape_per_vehicle : int or tuple of int
            Shape of one vehicle's draw (filled in C order from its stream).
        """
        if isinstance(shape_per_vehicle, int):  # the common case, without tuple arithmetic
            shape, count = (shape_per_vehicle,), shape_per_vehicle
        else:
            shape = tuple(shape_per_vehicle)
            count = math.prod(shape)
        if min(shape, default=0) < 0:
            raise ValueError(f"shape_per_vehicle must have sizes >= 0, got {shape}")
        end = self._position + count
        if end > self._buffer.shape[1]:
            self._refill(count)
            end = count
        values = self._readable[:, self._position : end]
        self._position = end
        return values if len(shape) == 1 else values.reshape(self.n_vehicles, *shape)

    def reseed(self, mask: np.ndarray, seeds: Sequence[SeedLike]) -> None:
        """Give the vehicles where ``mask`` is True new streams; their unread buffered values are discarded.

        Parameters
        ----------
        mask : ndarray of bool, shape (N,)
        seeds : sequence
            One int/SeedSequence/Generator per True entry of ``mask``, in order. A Generator is used as it
            stands (its next values become the vehicle's stream).
        """
        chosen = masked_indices(mask, self.n_vehicles)
        if len(seeds) != chosen.size:
            raise ValueError(f"seeds: got {len(seeds)}, accepted: one per True entry of mask ({chosen.size})")
        generators = [as_generator(seed) for seed in seeds]
        for vehicle, generator in zip(chosen, generators, strict=True):
            self._generators[vehicle] = generator
        _require_distinct(self._generators, "seeds")
        for vehicle in chosen:
            self._generators[vehicle].standard_normal(out=self._buffer[vehicle, self._position :])

    def _refill(self, count: int) -> None:
        """New buffer: the unread tail, then fresh values up to max(block, count) per vehicle.

        A new array (not in place) so that arrays returned by earlier draws keep their values.
        """
        tail = self._buffer[:, self._position :]
        width = max(self.block_size, count)
        buffer = np.empty((self.n_vehicles, width))
        buffer[:, : tail.shape[1]] = tail
        for vehicle, generator in enumerate(self._generators):
            generator.standard_normal(out=buffer[vehicle, tail.shape[1] :])
        self._buffer = buffer
        self._readable = self._read_only(buffer)
        self._position = 0

    @staticmethod
    def _read_only(buffer: np.ndarray) -> np.ndarray:
        """A read-only view of the buffer, for draws (reseed still writes the unread part through the buffer)."""
        view = buffer.view()
        view.flags.writeable = False
        return view


def masked_indices(mask: np.ndarray | None, n_vehicles: int) -> np.ndarray:
    """Indices of the True entries of a boolean (N,) mask (all vehicles if None)."""
    if mask is None:
        return np.arange(n_vehicles)
    mask = np.asarray(mask, dtype=bool)
    if mask.shape != (n_vehicles,):
        raise ValueError(f"mask must have shape ({n_vehicles},), got {mask.shape}")
    return np.flatnonzero(mask)
