# yaml-language-server: $schema=../schema/requirement-document.schema.json
# M-3SII strap-on booster TVC, as its source states it (paper, Section 2).
document: M-3SII strap-on booster thrust vector control
source: Akiba et al. (1983)
requirements:
  - id: M3-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 3 deg
  - id: M3-TVC-2
    title: Maximum angular velocity
    kind: slew_rate
    min: 13 deg/s
    text: The actuator shall reach an angular velocity of 13°/s.
  - id: M3-TVC-3
    kind: duty_cycle
    amplitude: 1.5 deg
    frequency: 1.5 Hz
    duration: 40 s
