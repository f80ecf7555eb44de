# Triggers conflicting-requirements: A minimum slew rate of 15 °/s and a maximum of 10 °/s.
# Run: reqtool check conflicting-requirements.yaml
document: Example of conflicting-requirements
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
    title: Maximum vector slew rate
    kind: slew_rate
    max: 10 deg/s
