# Triggers vague-term: "Adequate" cannot be verified.
# Run: reqtool check vague-term.yaml
document: Example of vague-term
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
    text: The actuator shall have adequate stiffness against the flexible joint torque.
