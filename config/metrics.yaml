# How traces are judged (damper_analysis.metrics). SI units.
decay_threshold: 0.05
# Assumption: the paper's "amplitude decays to zero" is read as the envelope of the box
# displacement falling below 5 % of the initial amplitude and staying there. Plausible:
# 5 % of a 5 mm release is 0.25 mm, about where a lab rig's displacement trace is lost in
# sensor noise and rail stick-slip, which is what "zero" means on a measured curve.
