# Triggers multiple-shall: Two requirements in one statement.
# Run: reqtool check multiple-shall.yaml
document: Example of multiple-shall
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
    text: The actuator shall be powered by the stage supply and shall be qualified by test.
