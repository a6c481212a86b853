"""damper_analysis: particle-damper studies by DEM.

A *scene* (one YAML file) describes a box on a spring partly filled with spheres and the
physical effects to include; engines (LIGGGHTS, YADE, the in-house reference DEM) turn it
into a standard trace, from which the same code computes every metric.

SI units throughout (m, kg, s, N, Pa, J), in every module, file and column.
"""

__version__ = "0.1.0"

GRAVITY = 9.81  # standard gravity along -z
