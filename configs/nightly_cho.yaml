# Nightly regression, part 3 of the suite configs/nightly*.yaml (see nightly.yaml): pipeline `watermark_cho`,
# the blind peer (Cho et al.'s vertex-norm histograms, calibrated by bisection to cho.mrms) → every attack
# type → blind detection, on the meshes of nightly_watermark.yaml. A few seconds on 2 cores.
name: nightly_cho
seed: 2027
output: results/nightly/cho
pipeline: watermark_cho
datasets:
  - {name: bunny, path: bunny-libigl.off}             # 3485 vertices
  - {name: head, path: max-planck-decimated.obj}      # 5272 vertices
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
  watermark.key: nightly
  cho.mrms: 0.05
