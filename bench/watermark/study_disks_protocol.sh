#!/bin/bash
# study_disks_protocol.sh BUILD_DIR LOG [k=v...]: study_disks on Bunny, Horse, Head (data root UMBI_DATA) ×
# keys ${KEYS:-1 2 3} × ten attacks, disks only (plain=0, or pass plain=1 drounds=0 for the default scheme's
# column); prints per attack the keys read (BER 0) and the mean BER per mesh. The README's session-18 table.
set -euo pipefail
build=$1 log=$2; shift 2
col=1
for a in "$@"; do [[ $a == plain=1 ]] && col=4; done
T="noise:0.02 noise:0.05 smoothing:3 smoothing:10 decimation:10 decimation:30 subdivision:1 cropping:1 cropping:5 quantization:10"
find_mesh() { IFS=: read -ra roots <<< "${UMBI_DATA:?set UMBI_DATA to the data roots}"; for r in "${roots[@]}"; do [[ -f $r/$1 ]] && { echo "$r/$1"; return; }; done; echo "no $1 under UMBI_DATA" >&2; exit 1; }
: > "$log"
for m in bunny00.off horse.off max-planck-remesh10k.obj; do
  path=$(find_mesh $m)
  for k in ${KEYS:-1 2 3}; do
    echo "### $m key $k" >> "$log"
    "$build/bench/watermark/study_disks" "$path" plain=0 key=$k "$@" $T >> "$log" 2>&1
  done
done
python3 - "$log" $col <<'PY'
import re, sys, collections
col = int(sys.argv[2]); cur = None; res = collections.OrderedDict(); meshes = []
for line in open(sys.argv[1]):
    w = line.split()
    if line.startswith('###'):
        cur = w[1].split('.')[0]
        if cur not in meshes: meshes.append(cur)
    elif len(w) >= col + 3 and re.fullmatch(r'[a-z]+:[0-9.]+', w[0]):
        res.setdefault(w[0], {}).setdefault(cur, []).append(float(w[col]))
print('%-16s' % 'attack' + ''.join('%16s' % m[:14] for m in meshes) + '   read')
tot = n = 0; ber = 0.0
for a, d in res.items():
    row = '%-16s' % a; t = 0
    for m in meshes:
        v = d.get(m, []); r = sum(1 for x in v if x == 0); t += r; ber += sum(v); n += len(v)
        row += '%16s' % ('%d/%d %.3f' % (r, len(v), sum(v) / max(1, len(v))))
    tot += t; print(row + '   %d' % t)
print('recovered %d of %d attacked cells, mean BER %.3f' % (tot, n, ber / max(1, n)))
PY
