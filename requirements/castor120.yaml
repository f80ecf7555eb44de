# yaml-language-server: $schema=../schema/requirement-document.schema.json
# Castor 120 TVC, as its source states it (paper, Section 2): the bandwidth has no amplitude.
document: Castor 120 thrust vector control
source: Lee and Olsen (1993)
requirements:
  - id: C120-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: C120-TVC-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 20 deg/s
  - id: C120-TVC-3
    title: Minimum bandwidth
    kind: bandwidth
    min: 3 Hz
