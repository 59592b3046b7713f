# The issue's must-hold "without attack the payload is recovered exactly on every closed mesh": the blind
# detector from scratch on the closed meshes of the default data and the shared collection (stanford-bunny
# is open; the shared hand.off is shadowed by the default data's hand.off of the same name, so it is not in
# this list), one embedding each, with the defaults (geodesic disks since session 20; add
# `--set watermark.patches=triangles` for the chapter's curved triangles).
#   ./umbi run configs/watermark_closed.yaml  →  results/watermark_closed/cells.csv (ber, recovered, mrms_diag)
name: watermark_closed
seed: 815
output: results/watermark_closed
pipeline: watermark
datasets:
  - {name: bull, path: bull.off}
  - {name: bunny00, path: bunny00.off}
  - {name: camel, path: camel.off}
  - {name: elephant, path: elephant.off}
  - {name: hand, path: hand.off}
  - {name: man, path: man.off}
  - {name: armadillo, path: armadillo.obj}
  - {name: bunny-libigl, path: bunny-libigl.off}
  - {name: fandisk, path: fandisk.obj}
  - {name: fertility, path: fertility.off}
  - {name: hand-small, path: hand-small.off}
  - {name: horse, path: horse.off}
  - {name: igea, path: igea.off}
  - {name: max-planck-decimated, path: max-planck-decimated.obj}
  - {name: max-planck-remesh10k, path: max-planck-remesh10k.obj}
  - {name: rocker-arm, path: rocker-arm.obj}
  - {name: spot, path: spot.obj}
attacks:
  - {type: none}
parameters:
  watermark.key: 0x5eed
