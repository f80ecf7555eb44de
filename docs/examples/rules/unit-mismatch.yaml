# Triggers unit-mismatch: A bandwidth given as an angular rate.
# Run: reqtool check unit-mismatch.yaml
document: Example of unit-mismatch
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
  - id: T-3
    kind: bandwidth
    min: 10 deg/s
    amplitude: 0.1 deg
