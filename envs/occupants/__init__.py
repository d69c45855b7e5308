"""Occupant points (specific force and angular motion at seats), task schedules, cabin geometry and eye camera."""
