# Triggers acceleration-insufficient: Following ±0.1° at 10 Hz needs 0.1° · (2π · 10 Hz)² = 395 °/s².
# Run: reqtool check acceleration-insufficient.yaml
document: Example of acceleration-insufficient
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
    amplitude: 0.1 deg
  - id: T-4
    kind: acceleration
    min: 300 deg/s^2
