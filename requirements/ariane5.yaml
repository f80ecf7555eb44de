# yaml-language-server: $schema=../schema/requirement-document.schema.json
# Ariane 5 solid rocket booster TVC, as its source states it (paper, Section 2).
# The bandwidth is given without an amplitude: the ambiguity the paper points out.
document: Ariane 5 SRB thrust vector control
source: Caye and Descamps (1994)
requirements:
  - id: A5-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
    text: The TVC shall deflect the nozzle up to ±5° in any direction.
  - id: A5-TVC-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 15 deg/s
  - id: A5-TVC-3
    title: Bandwidth
    kind: bandwidth
    min: 10 Hz
