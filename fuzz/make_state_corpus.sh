#!/usr/bin/env bash
# Rewrites the engine-state seeds of fuzz/corpus (engine-state-2d.bin, engine-state-3d.bin,
# checkpoint-2d.ckpt) from checkpoints of the fuzz target's own 8-grain plans, after a
# change of the checkpoint layout (tests/physics/test_checkpoint.cpp says when).
# Usage: fuzz/make_state_corpus.sh SEDONSET_BINARY
set -euo pipefail
bin=$(realpath "$1")
cd "$(dirname "$0")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for d in 2 3; do
  printf '[system]\ndim = %s\nn = 8\n[fluid]\ntheta = 0.1\nre_star = 10.0\n' "$d" > "$work/p$d.toml"
  "$bin" run "$work/p$d.toml" --out "$work/c$d" --stop-at 3 --quiet 2>/dev/null || [ $? = 130 ]
done
"$(../scripts/find-python.sh)" - "$work" <<'PY'
import struct, sys
work = sys.argv[1]
for d in (2, 3):
    b = open(f"{work}/c{d}/checkpoint.ckpt", "rb").read()
    (version,) = struct.unpack_from("<I", b, 20)  # the format version this binary writes
    p = b[20 + 4 + 4 + 8 + 8:]
    at, fields = 0, []
    while at < len(p):  # name length, name, element size, count, bytes (core/state_io.hpp)
        (ln,) = struct.unpack_from("<H", p, at)
        name = p[at + 2:at + 2 + ln].decode()
        size, count = struct.unpack_from("<IQ", p, at + 2 + ln)
        end = at + 2 + ln + 12 + size * count
        fields.append((name, at, end))
        at = end
    engine = [f for f in fields if f[0].startswith(("engine", "grains", "carried", "lists"))]
    seg = p[engine[0][1]:engine[-1][2]]
    selector = 5 if d == 2 else 7  # fuzz/fuzz_inputs.cpp: 5, 7 = an engine state in 2D, 3D
    open(f"corpus/engine-state-{d}d.bin", "wb").write(bytes([selector]) + seg)
    if d == 2:
        h = 0xCBF29CE484222325
        for c in seg:
            h = ((h ^ c) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
        header = b"SEDONSET CHECKPOINT\n" + struct.pack("<IIQQ", version, 0x01020304, len(seg), h)
        open("corpus/checkpoint-2d.ckpt", "wb").write(bytes([selector]) + header + seg)
PY
echo "fuzz/corpus: engine-state seeds rewritten"
