"""Units-free physics kernels on plain floats and arrays (degrees, seconds, hertz)."""
