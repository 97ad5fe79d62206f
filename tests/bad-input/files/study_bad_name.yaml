study: "bad name"
base: x.yaml
axes: {rpm: [10]}
