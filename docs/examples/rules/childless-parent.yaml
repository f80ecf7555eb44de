# Triggers childless-parent: A system requirement that nothing derives from.
# Run: reqtool verify childless-parent.yaml
document: Example of childless-parent
requirements:
  - id: SYS-1
    title: Controllability under wind
    kind: controllability
    wind_factor: 4.3
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: T-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
