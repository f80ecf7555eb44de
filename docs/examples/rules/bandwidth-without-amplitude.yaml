# Triggers bandwidth-without-amplitude: A bandwidth with no amplitude (the Ariane 5 SRB case).
# Run: reqtool check bandwidth-without-amplitude.yaml
document: Example of bandwidth-without-amplitude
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
    title: Bandwidth
    kind: bandwidth
    min: 10 Hz
