# The hard cases of config/studies/stability.yaml on every engine (target `stability`).
