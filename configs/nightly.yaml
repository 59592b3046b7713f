# Nightly regression, part 1 of the suite configs/nightly*.yaml: every stage of `features` (load, attack,
# distance, multi-scale curvature, umbilics, selection, export) under every attack type. The suite runs in
# one command and regresses in one (the folders results/nightly/{features,watermark,cho} are compared by name):
#   ./umbi run configs/nightly*.yaml
#   ./umbi regress --baseline bench/baselines/nightly --current results/nightly --absolute-column ber=0.02
# Refresh the committed baseline after an intended change of results (bench/baselines/README.md).
name: nightly
seed: 2027
output: results/nightly/features
pipeline: features
datasets:
  - {name: ellipsoid, synthetic: {shape: ellipsoid, axes: [3, 2, 1], vertices: 12000, sampling: jittered}}
  - {name: bunny, path: bunny-libigl.off}   # shared collection (3485 vertices); --data-root ../shared/data/meshes
attacks:
  - {type: none}
  - {type: noise, strength: [0.05, 0.1, 0.25]}
  - {type: smoothing, iterations: [10, 30, 100], lambda: 0.1}
  - {type: decimation, strength: [5, 10, 30]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: rst}
  - {type: cropping, strength: [1, 5, 20]}
  - {type: quantization, bits: [12, 10, 8]}
  - {type: reorder}
parameters:
  features.threshold: 0.75
  metrics.samples: 50000
