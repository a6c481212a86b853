# The accuracy-versus-cost study (target `accuracy`).
