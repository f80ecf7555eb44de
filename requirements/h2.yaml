# yaml-language-server: $schema=../schema/requirement-document.schema.json
# H-II TVC, as its source states it (paper, Section 2 and Table 1). The source gives a
# working envelope but no bandwidth figure (Table 1: B_w N/A).
document: H-II thrust vector control
source: Ishibashi et al. (1995)
requirements:
  - id: H2-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
  - id: H2-TVC-2
    title: Vector slew rate
    kind: slew_rate
    min: 9.42 deg/s
