# The blade thickness at the calibrated tip gap (docs/hsbr.md, "The tip gap"): the paper's
# 40 %/40 rpm case at size scale 5 (full PSD, the generated config), 10 s of production, tip gap
# 7 mm (calibrated at size scale 3), blades 2 and 4 mm thick with fully rounded edges (edge
# radius half the thickness), to set beside the 3 mm blade of tipgap_scale5.yaml at 7 mm.
# The paper does not give the thickness.
# gmix study configs/hsbr/tipgap_scale5_blade.yaml --cores 2
study: hsbr_tipgap_s5_blade
description: blade thickness 2 and 4 mm at the 7 mm tip gap, 40 %/40 rpm, size scale 5, 10 s of production
base: tipgap/f40_n40_scale5.yaml
axes:
  geometry.agitator.blade_thickness: [0.002, 0.004]     # m
  geometry.agitator.blade_edge_radius: [0.001, 0.002]   # m: half the thickness (fully rounded)
matrix:
  - {geometry.agitator.blade_thickness: [0.002], geometry.agitator.blade_edge_radius: [0.001]}
  - {geometry.agitator.blade_thickness: [0.004], geometry.agitator.blade_edge_radius: [0.002]}
set:
  geometry.agitator.tip_clearance: 0.007           # m: the calibrated gap (scale 3)
  time.end: 13.0                                   # s = t_L (3 s) + 10 s of production
  observers.einstein.einstein_dt: 2.0              # s: Einstein window for a 10 s run
  observers.einstein.alpha_range: [0.5, 4.0]
  checkpoint.wall_minutes: 10
keep: ../../docs/results/tipgap_blade              # each finished case's config, summary and attempts
threads: 1
throughput: {particle_steps_per_second: 3.5e6, source: "the accuracy study, one case per core: 3.44e9 particle-steps in 978 s of CPU, 2026-12-17"}
figures: {x: geometry.agitator.blade_thickness, group: null}
reports: false
