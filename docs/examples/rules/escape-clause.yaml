# Triggers escape-clause: "Where practicable" makes the requirement optional.
# Run: reqtool check escape-clause.yaml
document: Example of escape-clause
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
    text: The actuator shall use the flight hydraulic supply where practicable.
