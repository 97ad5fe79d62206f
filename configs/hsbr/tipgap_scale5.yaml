# The tip-gap sensitivity (docs/hsbr.md, "The tip gap"): the paper's 40 %/40 rpm case at size
# scale 5 (full PSD, the generated config) with 10 s of production, for blade tips 2, 4, 7, 10
# and 14 mm from the shell (blade thickness and shaft as in the configs). It brackets the gap at
# which the fitted t99_xy = t0 + ln(100) tm_xy of the cross-section Lacey index comes nearest the
# paper's ~6 s, the one number taken from the paper's results.
# gmix study configs/hsbr/tipgap_scale5.yaml --cores 2
study: hsbr_tipgap_s5
description: tip gap 2-14 mm at 40 %/40 rpm, size scale 5 (full PSD), 10 s of production
base: tipgap/f40_n40_scale5.yaml
axes:
  geometry.agitator.tip_clearance: [0.002, 0.004, 0.007, 0.010, 0.014]   # m, blade tip to shell
  geometry.agitator.blade_thickness: [0.003, 0.002, 0.004]                # m
matrix:
  - {geometry.agitator.blade_thickness: [0.003]}
set:
  time.end: 13.0                                   # s = t_L (3 s) + 10 s of production
  observers.einstein.einstein_dt: 2.0              # s: Einstein window for a 10 s run
  observers.einstein.alpha_range: [0.5, 4.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/tipgap                    # each finished case's config, summary and attempts
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
figures: {x: geometry.agitator.tip_clearance, group: null}
reports: false
