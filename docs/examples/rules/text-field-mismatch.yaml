# Triggers text-field-mismatch: The text was updated, the field was not.
# Run: reqtool check text-field-mismatch.yaml
document: Example of text-field-mismatch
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
    title: Overshoot
    kind: overshoot
    max: 10 %
    text: The overshoot of the commanded signal shall not exceed 15 %.
