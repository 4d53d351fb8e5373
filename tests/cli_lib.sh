# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# Shared by the command-line tests: run $tool as a user would and check its exit
# status, its stderr (one line for errors, nothing on stdout) and what it leaves.
# Set tool and dir before sourcing.
pass=0 fail=0

ok() { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }

check() {  # check NAME WANT_STATUS STDERR_REGEX -- ARGS...
  local name=$1 want=$2 regex=$3; shift 4
  "$tool" "$@" >"$dir/out.txt" 2>"$dir/err.txt"
  local got=$? lines
  lines=$(wc -l <"$dir/err.txt")
  if [ "$got" != "$want" ]; then
    bad "$name: exit $got, wanted $want"; cat "$dir/err.txt"; return
  fi
  if [ -n "$regex" ] && ! grep -Eq -- "$regex" "$dir/err.txt"; then
    bad "$name: stderr does not match /$regex/:"; cat "$dir/err.txt"; return
  fi
  if [ "$want" != 0 ] && { [ "$lines" != 1 ] || [ -s "$dir/out.txt" ]; }; then
    bad "$name: wanted one line on stderr and nothing on stdout, got $lines line(s):"
    cat "$dir/err.txt" "$dir/out.txt"; return
  fi
  ok
}

stdout_has() {  # stdout_has NAME REGEX: the last check's stdout matches
  if grep -Eq -- "$2" "$dir/out.txt"; then ok; else bad "$1: stdout lacks /$2/:"; cat "$dir/out.txt"; fi
}

make_bomb() {  # make_bomb PATH W H: an all-black RGB PNG, about a thousandth of its pixels' size
  python3 - "$@" <<'PY'
import struct, sys, zlib
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
z = zlib.compressobj(9)
row = bytes(1 + 3 * w)
data = b"".join(z.compress(row) for _ in range(h)) + z.flush()
def chunk(kind, body):
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))
with open(path, "wb") as f:
    f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", data) + chunk(b"IEND", b""))
PY
}

finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" = 0 ]
}
