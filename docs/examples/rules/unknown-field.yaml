# Triggers unknown-field: A typo that would otherwise hide a missing amplitude.
# Run: reqtool check unknown-field.yaml
document: Example of unknown-field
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
    min: 1 Hz
    amplitud: 0.1 deg
