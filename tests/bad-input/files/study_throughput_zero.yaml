study: bad
base: ../../../configs/examples/study_tiny_scene.yaml
axes: {rpm: [10]}
throughput: {particle_steps_per_second: 0}
