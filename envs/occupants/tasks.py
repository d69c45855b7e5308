"""Gaze schedules (occupant tasks) for the eye camera: time → (gaze yaw, gaze pitch) in the occupant frame.

Angles in radians; yaw positive to the occupant's left, pitch positive DOWN (as in
:mod:`~kinetosis.envs.occupants.camera`). Every schedule evaluates a whole array of times at once.

* :class:`FixedGaze` — look forward (0, 0), rearward (π, 0), or any fixed direction.
* :class:`ReadingGaze` — read a tablet or book line by line: the gaze drops to the display (pitch from its
  position relative to the eye, so a high or low display changes it: Salter case C) and sweeps a line in yaw,
  then flicks back to the start of the next line.
* :class:`LookAroundGaze` — look around and out of a side window: a sinusoidal yaw scan about a centre yaw.
* :class:`GazeSequence` — segments one after another; the last one holds to the end of the ride.

:func:`standard_task` is Salter et al.'s task sequence (look forward, read, look around and out, return forward
with the gaze down); :func:`read_then` is case B's "read for the first 50 s, then gaze forward / rearward".
"""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from kinetosis.envs.config import FrozenModel, tagged
from pydantic import Field, PositiveFloat, confloat


class FixedGaze(FrozenModel):
    """A constant gaze.

    Attributes
    ----------
    yaw, pitch : float
        Gaze yaw [rad] (π for rearward) and pitch [rad] (positive down), occupant frame.
    """

    kind: Literal["fixed"] = "fixed"
    yaw: tagged(confloat(ge=-np.pi, le=np.pi)) = 0.0
    pitch: tagged(confloat(ge=-np.pi / 2, le=np.pi / 2)) = 0.0

    def gaze(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(yaw, pitch) [rad] at times ``t`` [s], each of ``t``'s shape."""
        t = np.asarray(t, dtype=float)
        return np.full(t.shape, self.yaw), np.full(t.shape, self.pitch)


class ReadingGaze(FrozenModel):
    """Reading a display or book held or mounted ahead of the eye, line by line.

    The gaze points at the display centre, ``display_distance`` ahead and ``display_drop`` below the eye:
    pitch = atan2(drop, distance). Along a line the yaw moves linearly from +half-width to −half-width (left to
    right) over ``line_duration``, then returns at once to the next line.

    Attributes
    ----------
    display_distance : float
        Horizontal distance from the eye to the display [m].
    display_drop : float
        Display centre below the eye [m] (negative: above the eye).
    line_duration : float
        Time to read one line [s].
    line_half_width : float
        Half the yaw sweep of one line [rad].
    """

    kind: Literal["read"] = "read"
    display_distance: tagged(PositiveFloat) = 0.45
    display_drop: tagged(float) = 0.35
    line_duration: tagged(PositiveFloat) = 3.0
    line_half_width: tagged(confloat(ge=0.0, le=np.pi / 2)) = float(np.radians(8.0))

    @property
    def pitch(self) -> float:
        """Gaze pitch to the display centre [rad] (positive down)."""
        return float(np.arctan2(self.display_drop, self.display_distance))

    def gaze(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(yaw, pitch) [rad] at times ``t`` [s], each of ``t``'s shape."""
        t = np.asarray(t, dtype=float)
        phase = np.mod(t, self.line_duration) / self.line_duration  # 0 at the line start
        return self.line_half_width * (1.0 - 2.0 * phase), np.full(t.shape, self.pitch)


class LookAroundGaze(FrozenModel):
    """Looking around and out of a window: yaw = centre + amplitude · sin(2π t / period).

    Attributes
    ----------
    centre_yaw : float
        Mean yaw [rad] (e.g. +π/2 toward a left window).
    amplitude : float
        Yaw scan amplitude [rad].
    period : float
        Scan period [s].
    pitch : float
        Gaze pitch [rad] (positive down).
    """

    kind: Literal["look_around"] = "look_around"
    centre_yaw: tagged(confloat(ge=-np.pi, le=np.pi)) = float(np.radians(60.0))
    amplitude: tagged(confloat(ge=0.0, le=np.pi)) = float(np.radians(30.0))
    period: tagged(PositiveFloat) = 8.0
    pitch: tagged(confloat(ge=-np.pi / 2, le=np.pi / 2)) = 0.0

    def gaze(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(yaw, pitch) [rad] at times ``t`` [s], each of ``t``'s shape."""
        t = np.asarray(t, dtype=float)
        yaw = self.centre_yaw + self.amplitude * np.sin(2.0 * np.pi * t / self.period)
        return np.arctan2(np.sin(yaw), np.cos(yaw)), np.full(t.shape, self.pitch)


SimpleGaze = Annotated[FixedGaze | ReadingGaze | LookAroundGaze, Field(discriminator="kind")]


class GazeSegment(FrozenModel):
    """One segment of a :class:`GazeSequence`: ``gaze`` for ``duration`` seconds (local time from 0)."""

    duration: tagged(PositiveFloat)
    gaze: SimpleGaze


class GazeSequence(FrozenModel):
    """Segments played in order from t = 0; the last one continues after its duration."""

    kind: Literal["sequence"] = "sequence"
    segments: list[GazeSegment] = Field(min_length=1)

    @property
    def starts(self) -> np.ndarray:
        """Start time of each segment [s]."""
        return np.concatenate([[0.0], np.cumsum([segment.duration for segment in self.segments])[:-1]])

    def gaze(self, t) -> tuple[np.ndarray, np.ndarray]:
        """(yaw, pitch) [rad] at times ``t`` [s] (t ≥ 0), each of ``t``'s shape."""
        t = np.asarray(t, dtype=float)
        starts = self.starts
        active = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        yaw, pitch = np.zeros(t.shape), np.zeros(t.shape)
        for index, segment in enumerate(self.segments):  # a handful of segments, each evaluated on its times
            here = active == index
            yaw[here], pitch[here] = segment.gaze.gaze(t[here] - starts[index])
        return yaw, pitch


GazeSchedule = Annotated[FixedGaze | ReadingGaze | LookAroundGaze | GazeSequence, Field(discriminator="kind")]
"""Any gaze schedule (a pydantic field type; YAML picks the class by ``kind``)."""

LOOK_FORWARD = FixedGaze()
LOOK_REARWARD = FixedGaze(yaw=float(np.pi))


def standard_task(display: ReadingGaze | None = None, forward_duration: float = 60.0, reading_duration: float = 300.0,
                  look_around_duration: float = 120.0, return_pitch: float = float(np.radians(15.0))) -> GazeSequence:
    """Salter et al.'s standard task: look forward, read, look around and out, then forward with the gaze down.

    Parameters
    ----------
    display : ReadingGaze, optional
        The reading segment (display position and line timing); default :class:`ReadingGaze`.
    forward_duration, reading_duration, look_around_duration : float
        Segment durations [s] (the paper gives the order, not the times: these are estimates).
    return_pitch : float
        Pitch of the final forward gaze [rad] (positive down).
    """
    return GazeSequence(segments=[
        GazeSegment(duration=forward_duration, gaze=LOOK_FORWARD),
        GazeSegment(duration=reading_duration, gaze=display or ReadingGaze()),
        GazeSegment(duration=look_around_duration, gaze=LookAroundGaze()),
        GazeSegment(duration=1.0, gaze=FixedGaze(pitch=return_pitch)),
    ])


def read_then(after: FixedGaze | LookAroundGaze, reading_duration: float = 50.0,
              display: ReadingGaze | None = None) -> GazeSequence:
    """Read for ``reading_duration`` seconds, then hold ``after`` (Salter case B: forward or rearward gaze)."""
    return GazeSequence(segments=[GazeSegment(duration=reading_duration, gaze=display or ReadingGaze()),
                                  GazeSegment(duration=1.0, gaze=after)])
