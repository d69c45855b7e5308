"""Fixtures shared by the test folders."""

from __future__ import annotations

import signal

import pytest


@pytest.fixture(scope="session")
def sigint_at():
    """``sigint_at(N)``: a training callback that gives a real SIGINT, Ctrl-C as a user gives it, at timestep N
    (mid-rollout). SB3 is imported here, not at collection."""
    from stable_baselines3.common.callbacks import BaseCallback

    class RaiseSigint(BaseCallback):
        def __init__(self, at: int) -> None:
            super().__init__()
            self.at = at

        def _on_step(self) -> bool:
            if self.num_timesteps == self.at:
                signal.raise_signal(signal.SIGINT)
            return True

    return RaiseSigint
