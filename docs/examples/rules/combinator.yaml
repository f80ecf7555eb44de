# Triggers combinator: "unless" joins a requirement and its exception.
# Run: reqtool check combinator.yaml
document: Example of combinator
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
    text: The actuator shall hold the nozzle at null position unless commanded by the flight computer.
