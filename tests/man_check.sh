#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# Man pages: lint each with groff, and fail when a long option of a tool's --help
# or a filter of libmip's table is missing from its page.
# Usage: man_check.sh MAN_DIR TOOL...
set -u
man=$1; shift
fail=0 pass=0
for tool in "$@"; do
  name=$(basename "$tool")
  page=$man/$name.1
  if [ ! -f "$page" ]; then echo "FAIL $name: no $page"; fail=$((fail+1)); continue; fi
  # dev.sh installs groff-base: without it the lint would pass unseen.
  if ! command -v groff >/dev/null; then
    echo "FAIL $page: groff is not installed, so the page cannot be linted"; fail=$((fail+1))
  else
    warnings=$(groff -t -man -ww -z "$page" 2>&1)
    if [ -n "$warnings" ]; then echo "FAIL $page: groff warnings:"; echo "$warnings"; fail=$((fail+1)); else pass=$((pass+1)); fi
  fi
  # The page as text, with troff's \- turned back into -.
  text=$(sed 's/\\-/-/g' "$page")
  for opt in $("$tool" --help | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u); do
    if grep -qF -- "$opt" <<<"$text"; then pass=$((pass+1)); else echo "FAIL $page lacks $opt"; fail=$((fail+1)); fi
  done
  # Every filter listed after "--filter" in --help must be a row of the page's
  # table with the same radius.
  while read -r f r; do
    [ -z "$f" ] && continue
    if grep -qE -- "^$f	$r	" <<<"$text"; then pass=$((pass+1)); else echo "FAIL $page: no table row '$f, radius $r'"; fail=$((fail+1)); fi
  done < <("$tool" --help | sed -n '/--filter/,/--wrap/p' | sed -nE 's/^ +([a-z0-9-]+) \(radius ([0-9.]+)\):.*/\1 \2/p')
done
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
