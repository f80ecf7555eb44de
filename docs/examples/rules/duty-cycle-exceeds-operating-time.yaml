# Triggers duty-cycle-exceeds-operating-time: A 2 min duty cycle within a 100 s operating time.
# Run: reqtool check duty-cycle-exceeds-operating-time.yaml
document: Example of duty-cycle-exceeds-operating-time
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
    kind: duty_cycle
    amplitude: 1 deg
    frequency: 1 Hz
    duration: 2 min
  - id: T-4
    kind: operating_time
    min: 100 s
