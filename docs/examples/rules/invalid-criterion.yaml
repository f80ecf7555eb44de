# Triggers invalid-criterion: A criterion that is not `<field> <op> <right side>`.
# Run: reqtool verify invalid-criterion.yaml
document: Example of invalid-criterion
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
        criterion: min is enough
