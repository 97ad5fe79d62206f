study: many
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {rpm: [10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29], seed: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}
set: {geometry.agitator.rpm: "{rpm}"}
