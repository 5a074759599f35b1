#!/bin/sh
# Runs the ```sh block of README.md's "Using it" section, as it stands, in a temporary folder:
# `build/bin/` is the build's bin folder and `models/` the source tree's, so README and test
# cannot drift apart. Usage: readme_commands.sh SOURCE_DIR BINARY_DIR
set -eu
src=$1
bin=$2/bin
work=$(mktemp -d "${TMPDIR:-/tmp}/hexweb_readme.XXXXXX")
block=$(awk '/^## Using it/{s=1} s&&/^```sh/{b=1;next} b&&/^```/{exit} b' "$src/README.md")
[ -n "$block" ] || { echo "readme_commands: no \`\`\`sh block in README.md's \"Using it\"" >&2; exit 1; }
mkdir -p "$work/build"
ln -s "$bin" "$work/build/bin"
ln -s "$src/models" "$work/models"
cd "$work"
n=0
echo "$block" | while IFS= read -r line; do
  [ -n "$line" ] || continue
  n=$((n + 1))
  echo "readme_commands: [$n] $line"
  start=$(date +%s.%N)
  if ! sh -c "$line" >"$work/cmd$n.out" 2>"$work/cmd$n.err"; then
    echo "readme_commands: FAILED: $line" >&2
    tail -20 "$work/cmd$n.err" >&2
    exit 1
  fi
  echo "readme_commands: [$n] ok in $(echo "$(date +%s.%N) - $start" | bc) s"
done
# What the block promises.
for f in out/fig06/web.json out/fig07/web.json out/fig07/web-untrimmed.json out/fig07-cad/web.step \
         out/sweep/summary.md out/vault/web.json out/vault-cad/web.step out/vault-cad/layout.svg \
         out/fig13b1/curves.json; do
  [ -s "$f" ] || { echo "readme_commands: $f missing" >&2; exit 1; }
done
grep -q "6 ok, 0 failed" out/sweep/summary.md || { echo "readme_commands: a variant failed" >&2; exit 1; }
cd /
rm -rf "$work"
echo "readme_commands: all README commands ran"
