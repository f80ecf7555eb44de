# Triggers open-ended: "etc." leaves the list open.
# Run: reqtool check open-ended.yaml
document: Example of open-ended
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
    text: >-
      The actuator shall withstand the qualification environments: random vibration,
      shock, acoustic noise, etc.
