#!/usr/bin/env bash
# Regenerates every number and figure of docs/performance.md: the criterion
# benches (their Markdown summaries), the work-precision diagrams and tables
# of three scenes, and the time and peak memory of a 1e6-element solve; then
# rewrites each `<!-- region NAME -->` block of docs/performance.md (the prose
# around them is kept). Release build, one core per solve. About 15 minutes.
#
#   bash scripts/performance.sh                  # everything
#   BENCHES="routes shoot" bash scripts/performance.sh   # only these benches
#   BENCHES= bash scripts/performance.sh         # no bench (their regions stay)
# A region whose step did not run keeps its last content.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
out="$CARGO_TARGET_DIR/performance"
regions="$out/regions"
benches="${BENCHES-solve scaling routes shoot}"
mkdir -p "$regions" docs/figures

{
  echo "| | |"
  echo "| --- | --- |"
  echo "| commit | \`$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- crates || echo ' + local changes')\` |"
  echo "| date (UTC) | $(date -u '+%Y-%m-%d %H:%M') |"
  echo "| CPU | $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores |"
  echo "| rustc | $(rustc --version) |"
  echo "| load average at the start | $(cut -d' ' -f1-3 /proc/loadavg) |"
} > "$regions/machine.md"

# 1. Benches, in one cargo invocation (one feature set, one build).
if [ -n "$benches" ]; then
  args=()
  for b in $benches; do args+=(--bench "$b"); done
  cargo bench --workspace "${args[@]}" 2>&1 | tee "$out/bench.log"
  # the Markdown regions the benches print
  awk -v dir="$regions" '
    /^<!-- region [^ ]+ -->$/ { name = $3; file = dir "/" name ".md"; printf "" > file; next }
    /^<!-- end [^ ]+ -->$/ { if (name != "") close(file); name = ""; next }
    name != "" { print >> file }
  ' "$out/bench.log"
fi

# 2. Work-precision diagrams and tables.
cargo build --release -p elastocap
bin="$CARGO_TARGET_DIR/release/elastocap"
for spec in "sessile:" "pendent:data/scenes/pendent.toml" "obtuse-150:data/scenes/hard/obtuse-150.toml"; do
  name=${spec%%:*}
  scene=${spec#*:}
  # shellcheck disable=SC2086
  "$bin" work-precision $scene \
    --plot "docs/figures/work-precision-$name.png" \
    --plot "docs/figures/work-precision-$name.svg" \
    --save-json "$out/work-precision-$name.json" > "$regions/work-precision-$name.md"
done

# 3. A 1e6-element cold solve of the built-in scene: its own time and the
#    process's peak resident memory.
/usr/bin/time -v "$bin" solve --elements 1000000 --json \
  > "$out/solve-1e6.json" 2> "$out/solve-1e6.time" || true
field() { sed -n "s/^  \"$1\": \"*\([^\",]*\)\"*,*$/\1/p" "$out/solve-1e6.json" | head -1; }
ms=$(field solve_ms)
its=$(field newton_iterations)
status=$(field status)
rss_kb=$(sed -n 's/.*Maximum resident set size (kbytes): *//p' "$out/solve-1e6.time")
user=$(sed -n 's/.*User time (seconds): *//p' "$out/solve-1e6.time")
sys=$(sed -n 's/.*System time (seconds): *//p' "$out/solve-1e6.time")
# judged on the process's CPU time (user + system: page faults are the
# solve's cost too); the wall clock (solve_ms) also counts other jobs
awk -v ms="${ms:-nan}" -v its="${its:--}" -v st="${status:-failed}" -v kb="${rss_kb:-0}" \
  -v user="${user:-0}" -v sys="${sys:-0}" 'BEGIN {
  s = ms / 1000; mb = kb / 1024; cpu = user + sys
  printf "| elements | status | CPU time (user + system) | solve_ms (wall) | Newton iterations | peak RSS |\n| --- | --- | --- | --- | --- | --- |\n" > "/dev/stderr"
  printf "| 1000000 | %s | %.2f s (%.2f + %.2f) | %.2f s | %s | %.0f MB |\n", st, cpu, user, sys, s, its, mb > "/dev/stderr"
  printf "| a 1e6-element solve: time | <= 6 s | %.2f s CPU (wall %.2f s, %s) | %s |\n", cpu, s, st, (cpu <= 6 && st == "converged") ? "met" : "**missed**"
  printf "| a 1e6-element solve: peak memory (RSS) | <= 600 MB | %.0f MB | %s |\n", mb, (mb <= 600) ? "met" : "**missed**"
}' > "$regions/targets-million.md" 2> "$regions/million.md"

# 4. The targets table from its parts.
{
  echo "| target (issue 10) | wanted | today | status |"
  echo "| --- | --- | --- | --- |"
  for part in solve routes scaling million; do
    [ -f "$regions/targets-$part.md" ] && cat "$regions/targets-$part.md"
  done
} > "$regions/targets.md"
echo "| load average at the end | $(cut -d' ' -f1-3 /proc/loadavg) |" >> "$regions/machine.md"

# 5. Rewrite the regions of docs/performance.md (a region with no new
#    content keeps its old one).
awk -v dir="$regions" '
  /^<!-- region [^ ]+ -->$/ {
    print
    file = dir "/" $3 ".md"
    skip = 0
    if ((getline line < file) > 0) {
      print line
      while ((getline line < file) > 0) print line
      close(file)
      skip = 1
    }
    next
  }
  /^<!-- end [^ ]+ -->$/ { skip = 0; print; next }
  !skip { print }
' docs/performance.md > "$out/performance.md"
mv "$out/performance.md" docs/performance.md
echo "docs/performance.md and docs/figures/work-precision-* regenerated ($out)"
