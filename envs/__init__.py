"""kinetosis.envs: the simulated world, vehicles, occupants, ISO 2631-1 meters and the Gymnasium environments.

This module only registers environment ids (string entry points); nothing heavy is imported here.
"""
