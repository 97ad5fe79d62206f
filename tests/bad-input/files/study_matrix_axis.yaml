study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {rpm: [10]}
matrix: [{fill: [0.4]}]
