# Triggers derivation-cycle: T-3 derives from T-4 and T-4 from T-3.
# Run: reqtool check derivation-cycle.yaml
document: Example of derivation-cycle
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
    kind: overshoot
    max: 10 %
    derived_from: [T-4]
  - id: T-4
    kind: steady_state_error
    max: 1 %
    derived_from: [T-3]
