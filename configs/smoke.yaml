# A seconds-long check that everything is wired: ./umbi run configs/smoke.yaml
name: smoke
seed: 7
output: results/smoke
pipeline: distortion
datasets:
  - {name: ellipsoid, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 10000, sampling: jittered}}
  - {name: torus, synthetic: {shape: torus, radii: [1, 0.4], vertices: 5000}}
  - {name: bunny, path: bunny00.off}
attacks:
  - {type: none}
  - {type: noise, strength: [0.05, 0.1, 0.25]}
  - {type: smoothing, iterations: [10, 30], lambda: 0.1}
parameters: {}
