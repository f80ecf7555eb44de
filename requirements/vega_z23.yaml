# yaml-language-server: $schema=../schema/requirement-document.schema.json
# Vega Z23 TVC (paper, Section 2). Vanthuyne (2009) gives the bandwidth and slew rate without
# an amplitude; Carnevale and Resta (2007) give the pass/fail oscillation amplitude of 0.3°.
document: Vega Z23 thrust vector control
source: Vanthuyne (2009); Carnevale and Resta (2007)
requirements:
  - id: Z23-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 5.4 deg
  - id: Z23-TVC-2
    title: Vector slew rate
    kind: slew_rate
    min: 15 deg/s
    source: Vanthuyne (2009)
  - id: Z23-TVC-3
    title: Bandwidth
    kind: bandwidth
    min: 8 Hz
    amplitude: 0.3 deg
    source: Vanthuyne (2009); amplitude from Carnevale and Resta (2007)
