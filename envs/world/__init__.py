"""The world the vehicle drives through: routes, ISO 8608 road profiles, wind, floating-bridge deck motion."""
