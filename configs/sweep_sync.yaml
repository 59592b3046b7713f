# Synchronisation against re-sampling (README "Sampling independence of the synchronisation"): circle patches
# cut at their geodesic circle (partition.clip_circles) and the seeds' smoothed copy by implicit fairing
# (watermark.sync_fairing, % of the diagonal; 0 = the Taubin copy), against the attacks that re-sample the
# surface and the weakest noise and smoothing.
#   ./umbi run configs/sweep_sync.yaml  →  results/sweep_sync/cells.csv (84 cells, ~25 min on 2 cores)
name: sweep_sync
seed: 815
output: results/sweep_sync
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: noise, strength: [0.02, 0.05]}
  - {type: smoothing, iterations: [5], lambda: 0.1}
  - {type: decimation, strength: [5, 15]}
  - {type: subdivision, iterations: [1], scheme: loop}
parameters:
  watermark.key: fig8.15
  watermark.patches: triangles   # the partition's circle patches are the curved triangles'
  watermark.ber_threshold: 0.1
  watermark.sync_fairing: [0, 5]
  partition.clip_circles: [false, true]
