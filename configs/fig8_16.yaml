# Fig 8.16: distortion of the watermark against its "force" (the first watermarked eigenvector; the chapter
# shows 20, 50 and 90 on 200 components, the last one invisible) and the fineness of its cells (watermark.cells), without attack.
#   ./umbi run configs/fig8_16.yaml  →  results/fig8_16/cells.csv: mrms_diag, hausdorff_diag,
#   max_displacement_diag and the blind BER per (first, cells).
name: fig8_16
seed: 816
output: results/fig8_16
pipeline: watermark
datasets:
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
parameters:
  watermark.key: fig8.16
  watermark.patches: triangles   # the chapter's spectral triplets, whose force this figure sweeps
  watermark.first: [10, 20, 50, 90]
  watermark.cells: [8, 32]
