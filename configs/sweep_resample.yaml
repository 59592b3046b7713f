# The re-sampling columns of Fig 8.15 over the decision protocol's six keys: decimation 10 / 30 % (the chapter's
# 10-15 %, Cho et al.'s 30-60 %) and one Loop subdivision (the chapter's 1), on Bunny, Horse and Head (72 cells,
# 54 attacked, ~13 min on 2 cores: the subdivided meshes have 4x the vertices). Companion of sweep_keys.yaml,
# whose attacks are the mild ones; README, "Session 15", has the numbers. Add the variant with --set.
name: sweep_resample
seed: 815
output: results/sweep_resample
pipeline: watermark
datasets:
  - {name: Bunny, path: bunny00.off}
  - {name: Horse, path: horse.off}
  - {name: Head, path: max-planck-remesh10k.obj}
attacks:
  - {type: none}
  - {type: decimation, strength: [10, 30]}
  - {type: subdivision, iterations: [1], scheme: loop}
parameters:
  watermark.key: [k1, k2, k3, k4, k5, k6]
  watermark.ber_threshold: 0.1
