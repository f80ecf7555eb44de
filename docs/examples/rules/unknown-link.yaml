# Triggers unknown-link: A parent that does not exist.
# Run: reqtool check unknown-link.yaml
document: Example of unknown-link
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
    kind: overshoot
    max: 10 %
    derived_from: [T-9]
