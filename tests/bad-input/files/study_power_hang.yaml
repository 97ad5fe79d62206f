study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {n: [40]}
set: {particles.0.count: "{n}**10**10"}
