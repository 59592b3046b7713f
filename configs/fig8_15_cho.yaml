# The classic blind peer under the very attacks of configs/fig8_15.yaml (same settings): the vertex-norm histogram watermark of
# Cho, Prost and Jung (IEEE TSP 2007, method I, area centroid), 64 bits, calibrated to MRMS 0.05 % of the
# diagonal.   ./umbi run configs/fig8_15_cho.yaml  →  results/fig8_15_cho/fig8_15.csv beside ours
name: fig8_15_cho
seed: 815
output: results/fig8_15_cho
pipeline: watermark_cho
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.01, 0.02, 0.03, 0.04, 0.05, 0.1, 0.15, 0.25]}
  - {type: smoothing, iterations: [1, 2, 3, 5, 10, 20, 50, 100], lambda: 0.1}
  - {type: decimation, strength: [2, 3, 5, 10, 15, 20, 30, 50]}
  - {type: subdivision, iterations: [1], scheme: loop}
  - {type: rst}
  - {type: cropping, strength: [1, 5, 10, 20]}
  - {type: quantization, bits: [12, 10, 9, 8]}
  - {type: reorder}
parameters:
  watermark.key: fig8.15
  cho.mrms: 0.05
