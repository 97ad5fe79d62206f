study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {fill: [0.3], rpm: [10, 20]}
set: {geometry.agitator.rpm: "{rpm}"}
figures: [{x: rpm}, {x: speed, name: vs_speed}]
