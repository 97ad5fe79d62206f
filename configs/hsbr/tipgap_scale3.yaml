# The tip-gap calibration's confirmation (docs/hsbr.md, "The tip gap"): the paper's 40 %/40 rpm
# case at its own size scale 3 (full PSD, the generated config, about 112 000 particles) at the
# gap the scale-5 sensitivity (tipgap_scale5.yaml) interpolates for t99_xy = 6 s, with 8 s of
# production. Its fitted t99_xy = t0 + ln(100) tm_xy of the cross-section Lacey index is
# compared with the paper's ~6 s, the one number taken from the paper's results.
# About 5 hours of one core here: run it from a frozen install, it checkpoints every 10 minutes
# and continues where it stopped (docs/study.md).
# gmix study configs/hsbr/tipgap_scale3.yaml --cores 1
study: hsbr_tipgap_s3
description: the calibrated tip gap at 40 %/40 rpm, size scale 3 (full PSD), 8 s of production
base: tipgap/f40_n40_scale3.yaml
axes:
  geometry.agitator.tip_clearance: [0.010]         # m, blade tip to shell: scale 5 gives t99_xy 5.89 s at 10 mm; at scale 3 it gives 12.5 s (kept). The 6 and 5 mm cases that followed were stopped unfinished and lost; the confirmation is tipgap_scale3_confirm.yaml (7 mm)
set:
  time.end: 11.0                                   # s = t_L (3 s) + 8 s of production
  observers.einstein.einstein_dt: 2.0              # s: Einstein window for an 8 s run
  observers.einstein.alpha_range: [0.5, 4.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/tipgap_s3                 # the finished case's config, summary and attempts
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
figures: {x: geometry.agitator.tip_clearance, group: null}
reports: false
