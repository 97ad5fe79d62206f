study: bad
base: nothere.yaml
axes: {rpm: [10]}
