# Triggers tbd: A placeholder left in the specification.
# Run: reqtool check tbd.yaml
document: Example of tbd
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
    text: The actuator mass shall not exceed TBD.
