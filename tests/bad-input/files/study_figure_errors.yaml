study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {rpm: [10, 20]}
figures: {x: rpm, errors: seed}
