# Triggers no-shall: A description, not a requirement statement.
# Run: reqtool check no-shall.yaml
document: Example of no-shall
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
    text: The actuator is powered by the hydraulic supply of the stage.
