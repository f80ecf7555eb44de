# Triggers invalid-artifact: Test evidence with a cell that is not a number.
# Run: reqtool verify invalid-artifact.yaml
document: Example of invalid-artifact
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
        artifact: evidence/broken.csv
