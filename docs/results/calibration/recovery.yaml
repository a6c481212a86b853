truths: 30
cpu_seconds: 161.3
coverage:
  lambda:
    inside: 29
    intervals: 30
    coverage: 0.967
    ci:
    - 0.828
    - 0.999
    ci_label: 95 % Clopper-Pearson CI, n = 30
    median_width_share: 0.397
  r:
    inside: 29
    intervals: 30
    coverage: 0.967
    ci:
    - 0.828
    - 0.999
    ci_label: 95 % Clopper-Pearson CI, n = 30
    median_width_share: 0.271
  all:
    inside: 58
    intervals: 60
    coverage: 0.967
    ci:
    - 0.885
    - 0.996
    ci_label: 95 % Clopper-Pearson CI, n = 60
    median_width_share: 0.327
unconverged_chains: 1
