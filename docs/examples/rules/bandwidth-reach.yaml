# Triggers bandwidth-reach: At 2 Hz, 15 °/s reaches ±1.19°.
# Run: reqtool check bandwidth-reach.yaml
document: Example of bandwidth-reach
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
    min: 2 Hz
    amplitude: 1 deg
