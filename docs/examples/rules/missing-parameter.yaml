# Triggers missing-parameter: No slew rate, which this folder's reqtool.toml requires.
# Run: reqtool check missing-parameter.yaml
document: Example of missing-parameter
requirements:
  - id: T-1
    title: Vector angle capability
    kind: vector_angle
    max: 5 deg
