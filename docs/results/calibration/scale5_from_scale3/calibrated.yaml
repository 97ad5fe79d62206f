# gmix calibrate scale5_from_scale3.yaml (scale5_from_scale3), 2026-12-21:
# heap heap_angle target 30.66 +- 0.65, drum drum_angle target 42.6 +- 0.066
# design 9 points x 2 seed(s), quadratic surfaces; chi^2 5.77; correlation -0.88
# WARNING: mu_r is poorly determined: its standard error is more than half of its range
# WARNING: 3 more solution(s) meet the targets as well (chi^2 5.82, 5.92, 5.93): the answer is not unique in these ranges
contact.hertz_mindlin_rolling.mu_s: 0.3731   # +- 0.039 (1 sigma)
contact.hertz_mindlin_rolling.mu_r: 0.5573   # +- 0.45 (1 sigma)
