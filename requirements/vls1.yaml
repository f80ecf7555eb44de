# VLS-1 first-stage TVC actuation requirements, derived from the control design with the
# paper's six-step approach (Section 4): β_max from the design, ω_SR from dβ/dt at the
# critical wind factor (Section 4.5), minimum bandwidth = design point (Eq. 16).
document: VLS-1 first-stage TVC actuation system
source: Wekerle, Brito and Trabasso, Section 4
requirements:
  - id: VLS-SYS-1
    title: Attitude controllability under wind
    kind: controllability
    wind_factor: 4.3
    text: >-
      The vehicle shall remain controllable in the pitch plane with the nozzle deflection
      limited to ±3°, for the design wind profile multiplied by the design wind factor.
    rationale: Maximum used nozzle deflection of VLS-1 (paper, Section 4.3).
  - id: VLS-TVC-1
    title: Vector angle capability
    kind: vector_angle
    max: 3 deg
    derived_from: [VLS-SYS-1]
  - id: VLS-TVC-2
    title: Minimum vector slew rate
    kind: slew_rate
    min: 2.5 deg/s
    derived_from: [VLS-SYS-1]
    rationale: dβ/dt at the critical wind factor 4.3 (paper, Section 4.5, Fig. 12).
  - id: VLS-TVC-3
    title: Minimum bandwidth
    kind: bandwidth
    min: 0.13 Hz
    amplitude: 3 deg
    derived_from: [VLS-TVC-2]
    rationale: Design point D_P = ω_SR / (2π β_max), Eq. 16.
