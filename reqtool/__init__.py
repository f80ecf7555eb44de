"""reqtool: requirements engineering for aerospace actuation systems.

The package flows one way: ``load`` -> ``check`` -> ``analyze`` -> ``verify`` ->
``trace`` -> ``report``; ``physics`` holds the units-free kernels every stage may call.
This module stays import-free so that ``reqtool --version`` starts instantly.
"""

__version__ = "0.1.0"
