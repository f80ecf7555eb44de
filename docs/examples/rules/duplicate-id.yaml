# Triggers duplicate-id: The id T-1 used twice.
# Run: reqtool check duplicate-id.yaml
document: Example of duplicate-id
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
  - id: T-1
    kind: overshoot
    max: 10 %
