# Triggers unknown-result: A step test measures no vector angle capability.
# Run: reqtool verify unknown-result.yaml
document: Example of unknown-result
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
    verified_by:
      - method: test
        artifact: evidence/step.csv
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
