# The tip-gap calibration's confirmation at the paper's size scale 3 (docs/hsbr.md, "The tip
# gap"): the paper's 40 %/40 rpm case (full PSD, the generated scale-3 config, 112 313 particles)
# at 7 mm, the gap the scale-3 runs at 10 mm (finished, tipgap_scale3.yaml) and 6 mm (stopped
# after 3.8 s of production) interpolate for t99_xy = 6 s. Its fitted t99_xy = t0 + ln(100)
# tm_xy of the cross-section Lacey index is compared with the paper's ~6 s, the one number
# taken from the paper's results.
# 4.5 s of production: what one 3-hour session of this 2-core machine carries on 2 threads
# (about 2.3 h); M_xy reaches about 0.97 by then, so t99_xy is fitted, not extrapolated far.
# Run it from a frozen install (docs/study.md); it checkpoints every 10 minutes.
# gmix study configs/hsbr/tipgap_scale3_confirm.yaml --cores 2
study: hsbr_tipgap_s3_confirm
description: the calibrated tip gap (7 mm) at 40 %/40 rpm, size scale 3 (full PSD), 4.5 s of production
base: scale3/f40_n40.yaml                          # the generated config (composed law, the labels observer)
axes:
  geometry.agitator.tip_clearance: [0.007]         # m, blade tip to shell
set:
  time.end: 7.5                                    # s = t_L (3 s) + 4.5 s of production
  observers.einstein.einstein_dt: 1.5              # s: Einstein window for a 4.5 s run
  observers.einstein.alpha_range: [0.5, 3.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/tipgap_s3                 # the finished case's config, summary and attempts
threads: 2
throughput: {particle_steps_per_second: 8.0e6, source: "the peers' stirred bed on 2 threads, 8.5e6 particle-steps/s in the loop, 2026-12-22"}
figures: {x: geometry.agitator.tip_clearance, group: null}
reports: false
