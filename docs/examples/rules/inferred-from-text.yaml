# Triggers inferred-from-text: A requirement in prose; reqtool reads its bandwidth and amplitude (Ariane 5 SRB, Table 1).
# Run: reqtool check inferred-from-text.yaml
document: Example of inferred-from-text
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
      The actuator shall provide a bandwidth of at least 10 Hz
      at an amplitude of ±0.1°.
