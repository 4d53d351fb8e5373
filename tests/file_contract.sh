# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# Shared by corpus_cli_test.sh and truncation_cli_test.sh: the error
# contract of one tool run on one hostile file. Source it with MKMIP,
# RESAMPLE, MIPMEM, TEXSTRIP and dir exported; it exports `one`.
#
# one TOOL FILE N EXPECT: TOOL (mkmip, resample, mipmem, texstrip, or
# touched: mipmem --touched) on FILE in its own directory $dir/runs/N.
# EXPECT "fail": it must exit 1; "any": exit 0 (stderr, if anything, the
# tool's own warnings) or 1. Exit 1 must be exactly one line "tool: FILE:
# ..." on stderr, nothing on stdout, an existing output left as it was; no
# run may leave a temporary file, exit otherwise (2 is a usage error: a file
# never is), crash, or run past RUN_TIMEOUT seconds (30). Prints nothing
# when the contract holds, else one FAIL line.
one() {
  local tool=$1 file=$2 d="$dir/runs/$3" expect=$4 exe out args status lines
  mkdir -p "$d"
  case $tool in
    mkmip) exe=$MKMIP out=$d/out.tx; args=("$file" -o "$out" --threads 1) ;;
    resample) exe=$RESAMPLE out=$d/out.png; args=("$file" -o "$out" --size 16x16 --threads 1) ;;
    texstrip) exe=$TEXSTRIP out=$d/out.png
      args=("$file" -o "$out" --size 32x8 --methods point,trilinear --reference-spp 1 -q --threads 1) ;;
    mipmem) exe=$MIPMEM out=; args=("$file") ;;
    touched) exe=$MIPMEM out=; args=(--touched "$file"); tool=mipmem ;;
  esac
  [ -n "$out" ] && echo keep >"$out"
  timeout "${RUN_TIMEOUT:-30}" "$exe" "${args[@]}" >"$d/stdout" 2>"$d/stderr"
  status=$?
  lines=$(wc -l <"$d/stderr")
  case $status in
    0)
      if [ "$expect" != any ]; then
        echo "FAIL $tool $file: exit 0 on a file it must refuse"
      elif grep -qv "^$tool: " "$d/stderr"; then
        echo "FAIL $tool $file: exit 0 with another voice on stderr: $(grep -v "^$tool: " "$d/stderr" | head -c 200)"
      fi ;;
    1)
      if [ "$lines" != 1 ] || ! grep -q "^$tool: $file: ." "$d/stderr"; then
        echo "FAIL $tool $file: exit 1 with $lines line(s): $(head -c 300 "$d/stderr" | tr '\n' '|')"
      elif [ -s "$d/stdout" ]; then
        echo "FAIL $tool $file: exit 1 with output on stdout"
      elif [ -n "$out" ] && [ "$(cat "$out")" != keep ]; then
        echo "FAIL $tool $file: a failed run replaced the existing output"
      fi ;;
    124) echo "FAIL $tool $file: still running after ${RUN_TIMEOUT:-30} s" ;;
    *) echo "FAIL $tool $file: exit $status: $(head -c 300 "$d/stderr" | tr '\n' '|')" ;;
  esac
  ls -a "$d" | grep -q '\.mipkit-.*\.tmp$' && echo "FAIL $tool $file: a temporary file left"
  rm -rf "$d"
}
export -f one
