# Triggers amplitude-exceeds-vector-angle: A bandwidth stated at 6°, beyond β_max = 5°.
# Run: reqtool check amplitude-exceeds-vector-angle.yaml
document: Example of amplitude-exceeds-vector-angle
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
    kind: bandwidth
    min: 0.1 Hz
    amplitude: 6 deg
