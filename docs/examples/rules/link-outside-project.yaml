# Triggers link-outside-project: An artifact path that leaves the project folder.
# Run: reqtool verify link-outside-project.yaml
document: Example of link-outside-project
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
        artifact: ../../../evidence/vls1_step_3deg.csv
