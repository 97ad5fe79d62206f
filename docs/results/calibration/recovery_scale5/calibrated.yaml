# gmix calibrate recovery_scale5.yaml (recovery_scale5), 2026-12-21:
# heap heap_angle target 22.9 +- 0.42, drum drum_angle target 40.33 +- 0.17
# design 9 points x 2 seed(s), quadratic surfaces; chi^2 0.116; correlation -1.00
# WARNING: mu_s is poorly determined: its standard error is more than half of its range
# WARNING: mu_r is poorly determined: its standard error is more than half of its range
# WARNING: 1 more solution(s) meet the targets as well (chi^2 0.198): the answer is not unique in these ranges
contact.hertz_mindlin_rolling.mu_s: 0.6902   # +- 22 (1 sigma)
contact.hertz_mindlin_rolling.mu_r: 0.2023   # +- 3.4 (1 sigma)
