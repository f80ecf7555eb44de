# Triggers invalid-value: A negative operating time.
# Run: reqtool check invalid-value.yaml
document: Example of invalid-value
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
    kind: operating_time
    min: -40 s
