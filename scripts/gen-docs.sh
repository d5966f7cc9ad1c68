#!/usr/bin/env bash
# Regenerates the generated part of docs/presets.md from `pgbench config --reference`.
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${1:-build/release/pgbench}
begin='<!-- BEGIN GENERATED: pgbench config --reference -->'
{
  sed "/^$begin\$/q" docs/presets.md
  "$exe" config --reference
  echo '<!-- END GENERATED -->'
} > docs/presets.md.new
mv docs/presets.md.new docs/presets.md
