# Fig 8.15 with the chapter's own patches: the curved triangles of the geodesic Delaunay partition of the seeds,
# remeshed and marked in their spectral height triplets (watermark.patches: triangles; the default until
# session 20, README "Watermark today"). The same models, attacks and key as configs/fig8_15.yaml, whose
# default patches are one geodesic disk per seed. Needs the shared collection.
#   ./umbi run configs/fig8_15_triangles.yaml  →  results/fig8_15_triangles/fig8_15.csv, fig8_15_ber10.csv, cells.csv
name: fig8_15_triangles
seed: 815
output: results/fig8_15_triangles
pipeline: watermark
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
  watermark.ber_threshold: 0.1
  watermark.patches: triangles
