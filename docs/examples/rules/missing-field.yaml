# Triggers missing-field: A duty cycle without its frequency.
# Run: reqtool check missing-field.yaml
document: Example of missing-field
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
    amplitude: 1 deg
