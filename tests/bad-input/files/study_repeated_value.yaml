study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {rpm: [40, 40]}
set: {geometry.agitator.rpm: "{rpm}"}
