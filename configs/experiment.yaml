# The main job: the default data (Debian libcgal-demo's CC0 meshes, fetched by ./umbi, plus one analytic
# surface) under every attack at a few strengths. Run: ./umbi run configs/experiment.yaml
# Writes results/experiment/cells.csv (one row per cell).
name: experiment
seed: 2026
output: results/experiment
pipeline: distortion
datasets:
  - {name: bunny, path: bunny00.off}
  - {name: hand, path: hand.off}
  - {name: man, path: man.off}
  - {name: camel, path: camel.off}
  - {name: bull, path: bull.off}
  - {name: elephant, path: elephant.off}
  - {name: ellipsoid, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 10000, sampling: jittered}}
attacks:
  - {type: none}
  - {type: noise, strength: [0.05, 0.1, 0.25, 0.5]}
  - {type: smoothing, iterations: [10, 30, 100], lambda: 0.1}
  - {type: decimation, strength: [10, 30, 50]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: subdivision, iterations: [1], scheme: midpoint}
  - {type: rst}
  - {type: cropping, strength: [5, 20]}
  - {type: quantization, bits: [8, 10, 12]}
  - {type: reorder}
parameters:
  metrics.samples: 200000
