"""Sickness predictors beyond the dose: 6-DOF subjective-vertical conflict, Salter vision-motion model."""
