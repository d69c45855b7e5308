"""Vehicle models: linear multibody assembly, 13-DOF bus, car, tyres, powertrain and brakes, driver model."""
