# Triggers orphan-requirement: T-3 has neither parent nor child in a document that uses derived_from.
# Run: reqtool verify orphan-requirement.yaml
document: Example of orphan-requirement
requirements:
  - id: SYS-1
    title: Controllability under wind
    kind: controllability
    wind_factor: 4.3
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
    derived_from: [SYS-1]
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
    derived_from: [SYS-1]
  - id: T-3
    kind: overshoot
    max: 10 %
