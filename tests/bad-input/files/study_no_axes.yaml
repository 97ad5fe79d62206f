study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {}
