# Triggers criterion-unit-mismatch: A slew rate compared with a frequency.
# Run: reqtool verify criterion-unit-mismatch.yaml
document: Example of criterion-unit-mismatch
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
    verified_by:
      - method: test
        artifact: evidence/step.csv
        criterion: min <= 2 Hz
