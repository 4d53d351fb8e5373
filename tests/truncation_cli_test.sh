#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# No tool takes a file that is not whole. One small file of every format the
# tools read (PNG plain and with gAMA, strip and tiled TIFF, scanline and tiled OpenEXR, JPEG,
# Targa raw, RLE, grey and colour-mapped, BMP, PSD raw and RLE, Radiance HDR
# flat and RLE, GIF and PPM through OpenImageIO, DDS, KTX2 with and without
# zstd) is cut at 16 points through its length, (2k+1)/32 of it, and each cut
# goes through every tool (mkmip and resample convert it, mipmem reads its
# header, texstrip renders it): each run exits 1 with exactly one line
# "tool: FILE: ..." on stderr, nothing on stdout, an existing output left as
# it was and no temporary file behind, within 30 s. Then each file with
# bytes changed at random (MUTATIONS per file, seeded): each run ends within
# 30 s, and either succeeds (stderr, if anything, the tool's own warnings) or
# fails in that one line. Last, the zstd bomb
# (a 130 KB KTX2 declaring one 65536^2 BC7 level of zeros): mipmem gives its
# sizes in under 100 MB of memory; texstrip refuses it in one line under
# the default cap and under --max-memory 1G.
# Usage: truncation_cli_test.sh SCRATCH_DIR MKMIP RESAMPLE MIPMEM TEXSTRIP
# TRUNCATION_STRIDE=N runs every Nth cut of each file only, a different one
# for each file (the sanitizer build); MUTATIONS=N, the mutations per file
# (default 4).
set -u
dir=$1
export MKMIP=$2 RESAMPLE=$3 MIPMEM=$4 TEXSTRIP=$5
stride=${TRUNCATION_STRIDE:-1}
mutations=${MUTATIONS:-4}
rm -rf "$dir" && mkdir -p "$dir/files" "$dir/cuts"
f=$dir/files

# The files. oiiotool writes most; Python the layouts OpenImageIO does not
# write (a colour-mapped Targa, Photoshop raw and PackBits).
oiiotool --pattern checker:width=5:height=5 48x40 3 --addc 0.1 -o "$f/base.tif" || exit 1
oiiotool "$f/base.tif" --ch R,G,B,A=0.7 -o "$f/base_rgba.tif"
oiiotool "$f/base.tif" -o "$f/a.png"
oiiotool "$f/base.tif" --compression zip -o "$f/strip.tif"
oiiotool "$f/base.tif" -d half -o "$f/scan.exr"
oiiotool "$f/base.tif" -o "$f/a.jpg"
oiiotool "$f/base.tif" --compression none -o "$f/raw.tga"
oiiotool "$f/base_rgba.tif" --compression rle -o "$f/rle.tga"
oiiotool "$f/base.tif" --ch R -o "$f/grey.tga"
oiiotool "$f/base.tif" -o "$f/a.bmp"
oiiotool "$f/base.tif" -d float -o "$f/rle.hdr"
oiiotool "$f/base.tif" --resize 5x40 -d float -o "$f/flat.hdr"
oiiotool "$f/base.tif" -o "$f/a.gif"
oiiotool "$f/base.tif" -o "$f/a.ppm"
"$MKMIP" "$f/a.png" -o "$f/tiled.tx" --tile 16 16 -q
"$MKMIP" "$f/a.png" -o "$f/tiled.exr" --tile 16 16 -q
"$MKMIP" "$f/a.png" -o "$f/a.dds" --block-format bc1 -q
"$MKMIP" "$f/a.png" -o "$f/a.ktx2" --block-format bc7 -q
"$MKMIP" "$f/a.png" -o "$f/zstd.ktx2" --block-format bc7 --compression zstd -q
python3 - "$f" <<'PY' || exit 1
import struct, sys
d = sys.argv[1]
w, h = 37, 21
px = [(x * 7 + y * 3) % 256 for y in range(h) for x in range(w)]
# Targa type 1: 8-bit indices into a 24-bit map of 256 entries, bottom-up.
head = struct.pack('<BBBHHBHHHHBB', 0, 1, 1, 0, 256, 24, 0, 0, w, h, 8, 0)
cmap = bytes(v for i in range(256) for v in (i, 255 - i, (i * 5) % 256))
open(f'{d}/cmap.tga', 'wb').write(head + cmap + bytes(px))
def psd(rle):
    out = b'8BPS' + struct.pack('>H6xHIIHH', 1, 3, h, w, 8, 3) + struct.pack('>III', 0, 0, 0)
    planes = [[(v + 80 * c) % 256 for v in px] for c in range(3)]
    if not rle:
        return out + struct.pack('>H', 0) + b''.join(bytes(p) for p in planes)
    rows = []
    for p in planes:
        for y in range(h):
            row, packed, i = p[y * w:(y + 1) * w], bytearray(), 0
            while i < w:
                n = min(128, w - i)
                packed += bytes([n - 1]) + bytes(row[i:i + n]); i += n
            rows.append(bytes(packed))
    return out + struct.pack('>H', 1) + b''.join(struct.pack('>H', len(r)) for r in rows) + b''.join(rows)
open(f'{d}/raw.psd', 'wb').write(psd(False))
open(f'{d}/rle.psd', 'wb').write(psd(True))
# A PNG with a gAMA chunk: decoded by mipkit, then read by OpenImageIO.
import zlib
b = open(f'{d}/a.png', 'rb').read()
gama = b'gAMA' + struct.pack('>I', 45455)
open(f'{d}/gamma.png', 'wb').write(b[:33] + struct.pack('>I', 4) + gama + struct.pack('>I', zlib.crc32(gama)) + b[33:])
# OpenImageIO's Targas end in a TGA 2.0 extension area and footer, after the
# pixels: metadata no reader needs, dropped so that every cut is in pixels.
for name in ('raw.tga', 'rle.tga', 'grey.tga'):
    b = open(f'{d}/{name}', 'rb').read()
    if b.endswith(b'TRUEVISION-XFILE.\0'):
        ext, dev = struct.unpack_from('<II', b, len(b) - 26)
        open(f'{d}/{name}', 'wb').write(b[:min(o for o in (ext, dev, len(b) - 26) if o)])
PY
rm -f "$f/base.tif" "$f/base_rgba.tif"
files=$(ls "$f")
[ "$(echo "$files" | wc -l)" = 21 ] || { echo "expected 21 sample files, made: $files"; exit 1; }

export dir
. "$(dirname "$0")/file_contract.sh"

list=$dir/runs.txt
: >"$list"
n=0 i=0
for name in $files; do
  size=$(stat -c %s "$f/$name")
  i=$((i + 1))
  for k in $(seq 0 15); do
    [ $(((k + i) % stride)) = 0 ] || continue
    at=$((size * (2 * k + 1) / 32))
    cut=$dir/cuts/${name%.*}_cut$k.${name##*.}
    head -c "$at" "$f/$name" >"$cut"
    for t in mkmip resample mipmem texstrip; do n=$((n+1)); printf '%s\t%s\t%s\t%s\n' "$t" "$cut" "$n" fail >>"$list"; done
  done
done
python3 - "$f" "$dir/cuts" "$mutations" <<'PY' || exit 1
import os, random, sys
src, out, count = sys.argv[1], sys.argv[2], int(sys.argv[3])
r = random.Random(41)
for name in sorted(os.listdir(src)):
    data = open(os.path.join(src, name), 'rb').read()
    stem, ext = os.path.splitext(name)
    for i in range(count):
        b = bytearray(data)
        for _ in range(r.choice((1, 2, 4, 16))):
            b[r.randrange(len(b))] = r.randrange(256)
        open(os.path.join(out, f'{stem}_mut{i}{ext}'), 'wb').write(b)
PY
for m in $(find "$dir/cuts" -name '*_mut*'); do
  for t in mkmip resample mipmem texstrip; do n=$((n+1)); printf '%s\t%s\t%s\t%s\n' "$t" "$m" "$n" any >>"$list"; done
done
fails=$(tr '\t' '\n' <"$list" | xargs -d '\n' -n 4 -P "$(nproc)" bash -c 'one "$0" "$1" "$2" "$3"')

# The zstd bomb, made from the small KTX2's header.
bomb=$dir/bomb.ktx2
python3 - "$f/zstd.ktx2" "$bomb" <<'PY' || exit 1
import struct, sys
src = open(sys.argv[1], 'rb').read()
side = 65536
raw = (side // 4) ** 2 * 16                       # BC7: 16 bytes a 4x4 block
# A zstd frame (RFC 8878) of RLE blocks of zeros, 4 bytes a 128 KiB block:
# magic, descriptor (8-byte content size, window byte), window 128 KiB.
frame = bytearray(b'\x28\xb5\x2f\xfd\xc0\x38') + struct.pack('<Q', raw)
left = raw
while left:
    n = min(left, 131072); left -= n
    frame += struct.pack('<I', (n << 3) | (1 << 1) | (left == 0))[:3] + b'\x00'
hdr = bytearray(src[:80])
struct.pack_into('<IIIII', hdr, 20, side, side, 0, 0, 1)
struct.pack_into('<I', hdr, 40, 1)
dfd, dfd_len, kvd, kvd_len = struct.unpack_from('<IIII', src, 48)
body = src[dfd:kvd + kvd_len]
shift = 80 + 24 - dfd
struct.pack_into('<IIII', hdr, 48, dfd + shift, dfd_len, kvd + shift, kvd_len)
struct.pack_into('<QQ', hdr, 64, 0, 0)
data = (80 + 24 + len(body) + 7) // 8 * 8
out = bytes(hdr) + struct.pack('<QQQ', data, len(frame), raw) + body
open(sys.argv[2], 'wb').write(out + b'\x00' * (data - len(out)) + bytes(frame))
PY
# Peak memory of a child, in KiB (Python's getrusage: no GNU time needed).
peak_kib() {
  python3 -c 'import resource, subprocess, sys
r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, r.stderr.decode().strip().replace("\n", "|"))' "$@"
}
read -r status kib _ <<<"$(peak_kib timeout 30 "$MIPMEM" "$bomb")"
[ "$status" = 0 ] && [ "$kib" -lt 102400 ] || fails+=$'\n'"FAIL mipmem on the zstd bomb: exit $status, $kib KiB"
for cap in "" "--max-memory 1G"; do
  # shellcheck disable=SC2086
  read -r status kib message <<<"$(peak_kib timeout 30 "$TEXSTRIP" "$bomb" -o "$dir/bomb.png" -q $cap)"
  case "$message" in
    "texstrip: $bomb: 65536x65536 with 4 channels is 64 GiB at float, more than the memory cap"*) ;;
    *) fails+=$'\n'"FAIL texstrip on the zstd bomb ${cap:-(default cap)}: $message" ;;
  esac
  [ "$status" = 1 ] && [ "$kib" -lt 1048576 ] || fails+=$'\n'"FAIL texstrip on the zstd bomb: exit $status, $kib KiB"
done
[ -e "$dir/bomb.png" ] && fails+=$'\n'"FAIL texstrip wrote an output for the zstd bomb"

fails=$(echo "$fails" | sed '/^$/d')
if [ -n "$fails" ]; then
  echo "$fails" | head -60
  echo "$(echo "$fails" | wc -l) of $n runs broke the contract"
  exit 1
fi
echo "$n runs kept the contract; the zstd bomb was bounded"
