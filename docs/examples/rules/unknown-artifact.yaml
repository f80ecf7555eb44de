# Triggers unknown-artifact: A test link to a file that does not exist.
# Run: reqtool verify unknown-artifact.yaml
document: Example of unknown-artifact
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
        artifact: evidence/missing.csv
