#!/usr/bin/env bash
# doc/ar3.md against the program's own help: every command `ar3 --help` lists
# has a section "## `ar3 COMMAND`", every long option `ar3 COMMAND --help`
# prints is named in that section (or, for the shared metric options, in
# "## Conventions"), and every long option the section names is one the
# command has (or, in a cross-reference, one the other command the section
# names as `ar3 OTHER` has). So the reference cannot drift from the program.
# Usage: ar3_doc_test.sh AR3 SOURCE_DIR WORK_DIR
set -euo pipefail
ar3=$1
src=$2
work=$3
[[ -x "$ar3" ]] || { echo "ar3_doc_test: no ar3 program ('$ar3'): build the ar3 target" >&2; exit 1; }
doc="$src/doc/ar3.md"
[[ -f "$doc" ]] || { echo "ar3_doc_test: $doc is missing" >&2; exit 1; }
mkdir -p "$work"

# The body of section "## TITLE" of doc/ar3.md (up to the next "## ").
section() {
  awk -v title="$1" '
    /^## / { inside = ($0 == "## " title); next }
    /^```/ { fence = !fence }
    inside { print }' "$doc"
}
# The long options (--name) in a text, one per line, sorted.
long_options() { grep -oE -- '--[a-z][a-z0-9-]*[a-z0-9]' | grep -vxE -- '--help' | sort -u || true; }

commands=$("$ar3" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { on = 0 }')
[[ -n "$commands" ]] || { echo "ar3_doc_test: 'ar3 --help' lists no command" >&2; exit 1; }
conventions=$(section "Conventions" | long_options)
failures=0
checked=0
for c in $commands; do
  body=$(section "\`ar3 $c\`")
  if [[ -z "$body" ]]; then
    echo "FAIL: doc/ar3.md has no section '## \`ar3 $c\`'"
    failures=$((failures + 1))
    continue
  fi
  "$ar3" "$c" --help > "$work/$c.help"
  help_options=$(long_options < "$work/$c.help")
  doc_options=$(long_options <<< "$body")
  for o in $help_options; do
    checked=$((checked + 1))
    if ! grep -qxF -- "$o" <<< "$doc_options" && ! grep -qxF -- "$o" <<< "$conventions"; then
      echo "FAIL: ar3 $c has option $o, which its section of doc/ar3.md does not name"
      failures=$((failures + 1))
    fi
  done
  # Commands the section refers to ("ar3 adapt MESH --metric ..."): their options too.
  others=""
  for other in $(grep -oE 'ar3 [a-z]+' <<< "$body" | awk '{ print $2 }' | sort -u); do
    [[ "$other" != "$c" ]] && grep -qxF "$other" <<< "$commands" && others+=$'\n'$("$ar3" "$other" --help | long_options)
  done
  for o in $doc_options; do
    checked=$((checked + 1))
    if ! grep -qxF -- "$o" <<< "$help_options" && ! grep -qxF -- "$o" <<< "$others"; then
      echo "FAIL: doc/ar3.md's section on ar3 $c names $o, which neither 'ar3 $c --help' nor a command it refers to lists"
      failures=$((failures + 1))
    fi
  done
done
n=$(wc -w <<< "$commands")
echo "ar3_doc_test: $n commands, $checked option checks, $failures failures"
[[ $failures -eq 0 ]]
