# Triggers design-point: β_max and ω_SR give the design point 15 / (2π · 5) = 0.48 Hz.
# Run: reqtool check design-point.yaml
document: Example of design-point
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
