# Triggers bandwidth-exceeds-slew-rate: 2π · 10 Hz · 0.3° = 18.8 °/s, more than the 15 °/s of T-2.
# Run: reqtool check bandwidth-exceeds-slew-rate.yaml
document: Example of bandwidth-exceeds-slew-rate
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
    min: 10 Hz
    amplitude: 0.3 deg
