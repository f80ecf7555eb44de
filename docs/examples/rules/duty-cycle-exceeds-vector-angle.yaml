# Triggers duty-cycle-exceeds-vector-angle: A duty-cycle point at ±5.5°, beyond β_max = 5°.
# Run: reqtool check duty-cycle-exceeds-vector-angle.yaml
document: Example of duty-cycle-exceeds-vector-angle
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
    kind: duty_cycle
    amplitude: 5.5 deg
    frequency: 0.1 Hz
