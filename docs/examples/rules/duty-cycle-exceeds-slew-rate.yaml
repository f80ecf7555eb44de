# Triggers duty-cycle-exceeds-slew-rate: ±2° at 2 Hz needs 2π · 2 Hz · 2° = 25 °/s.
# Run: reqtool check duty-cycle-exceeds-slew-rate.yaml
document: Example of duty-cycle-exceeds-slew-rate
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
    amplitude: 2 deg
    frequency: 2 Hz
    duration: 40 s
