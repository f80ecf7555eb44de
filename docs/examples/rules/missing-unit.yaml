# Triggers missing-unit: A value of a TVC parameter written without its unit.
# Run: reqtool check missing-unit.yaml
document: Example of missing-unit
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
    kind: text
    text: The overshoot of the commanded signal shall not exceed 10.
