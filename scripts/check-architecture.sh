#!/usr/bin/env bash
# Architecture checks over src/, by text alone (bash + grep/sed/awk; nothing is built). Rules:
#
#   layer      a file may #include "..." only headers of its own unit or of a unit of lower rank
#              in LAYERS below; peers (units sharing one rank) must not include each other.
#   no-print   outside src/cli/ and src/main.cpp the library never logs, prints or shells out.
#   state-dim  no hard-coded state dimension (4) or cart-pole state field names outside a
#              plant's own files (every file in src/plant/ except plant.hpp and plant.cpp).
#   plant-number  no cart-pole level (-120, -80) outside src/plant/ and the front end (src/cli/,
#              src/main.cpp): a plant declares its levels (Plant::levels) and everything else
#              reads them from it.
#   plant-step the rollout engine (src/rollout/rollout.cpp) is the only caller of a plant's
#              step (Plant::step_lanes, Plant::step_linear): everything else runs episodes
#              through rollout().
#
# Each violation is printed as `file:line: rule: detail`; the last line is either
# `check-architecture: N violations (...)` (exit 1) or `check-architecture: ok (L layers, F files
# checked)` (exit 0). Comments are crudely ignored by no-print and state-dim: text after `//`,
# `/* ... */` within a line, and lines starting with `/*` or with `*` plus a blank (comment bodies).
set -euo pipefail
cd "$(dirname "$0")/.."
export LC_ALL=C

usage() {
  cat <<'EOF'
usage: scripts/check-architecture.sh          check src/; one line per violation, exit 1 if any
       scripts/check-architecture.sh --list   print the layer order, lowest rank first, one rank
                                              a line (peers share a line)
EOF
}

# =============================================================================================
# The layer order: the single source of truth (docs quote `--list`). Lowest rank first; one
# element is one rank. Units in one element are peers: the same rank, and they must not include
# each other. A file's unit is the first path component under src/ (src/core/rng.hpp -> core).
# A file directly in src/ belongs to the unit named by its stem, or else by the longest unit name
# its stem starts with followed by `_` (src/main.cpp -> main, src/registry_names.hpp -> registry).
# The unit of #include "a/b.hpp" is `a`, of #include "b.hpp" the same rule as for a file in src/
# (unless b.hpp sits next to the includer, which makes it the includer's own unit).
LAYERS=(
  core
  runner
  stats
  config
  plant
  policy
  rollout
  "estimators updaters"
  methods
  registry
  experiment
  io
  sweep
  "report compare"
  cli
  main
)

# Generated headers, #include "pgbench/..." (build_info.hpp, git_commit.hpp, which CMake writes
# into the build tree), belong to this unit.
GENERATED_PREFIX=pgbench
GENERATED_UNIT=core

# ---------------------------------------------------------------------------------------------
# Rule no-print. Files where printing is allowed (the front end):
PRINT_ALLOWED_RE='^src/(cli/|main\.cpp$)'

# The one exemption, as "file|label|label..." (labels from NO_PRINT below). Reason:
#   src/io/output.cpp is the one writer of result *data* to stdout, when an output path is "-"
#   (data, not logs); it may use std::cout, and so include <iostream> for it. Nothing else.
NO_PRINT_EXEMPT=(
  "src/io/output.cpp|std::cout|<iostream>"
)

# "label|regex": POSIX extended regexes as awk (mawk too) takes them; no \b, and literal `(` `.`
# `*` are written [(] [.] [*]. A line is reported once per label it matches.
NO_PRINT=(
  'spdlog|spdlog'
  'fprintf|fprintf'
  'printf(|(^|[^[:alnum:]_])printf[[:space:]]*[(]'  # not snprintf( into a buffer
  'puts(|(^|[^[:alnum:]_])f?puts[[:space:]]*[(]'    # puts( and fputs(, not write_outputs(
  'std::cout|std::cout'
  'std::cerr|std::cerr'
  'std::clog|std::clog'
  '<iostream>|<iostream>'
  'system(|(^|[^[:alnum:]_.>])system[[:space:]]*[(]' # std::system( and system( calls, not x.system(
  'popen(|(^|[^[:alnum:]_])popen[[:space:]]*[(]'
)

# ---------------------------------------------------------------------------------------------
# Rule state-dim. A plant's own files, which may hard-code their state: every file in src/plant/
# except the plant interface, src/plant/plant.hpp and src/plant/plant.cpp.
plant_own() { [[ "$1" == src/plant/* && "$1" != src/plant/plant.hpp && "$1" != src/plant/plant.cpp ]]; }

# "label|regex", as for NO_PRINT. The cart-pole's state field names count where they index a
# batch of states (`.angle[i]`, `s.angle.data()`, `->pos[`): the old BatchState members.
W='([^[:alnum:]_]|$)'  # end of a word
STATE_DIM=(
  'Vec4|Vec4'
  'head<4>|head<4>'
  'std::array<double, 4>|std::array<double,[[:space:]]*4>'
  'Matrix4d|Matrix4d'
  'Vector4d|Vector4d'
  'Vector4cd|Vector4cd'
  'Matrix<double, 4|Matrix<double,[[:space:]]*4'
  'kStateDim|kStateDim'
  'parse_four|parse_four'
  'vec4(|vec4[[:space:]]*[(]'
  "batch member .angle|([.]|->)angle([[]|[.]data[(]|[.]size[(])"
  "batch member .omega|([.]|->)omega([[]|[.]data[(]|[.]size[(])"
  "batch member .pos|([.]|->)pos([[]|[.]data[(]|[.]size[(])"
  "batch member .vel|([.]|->)vel([[]|[.]data[(]|[.]size[(])"
  'CSV header angle,angular_velocity,position,velocity|angle,angular_velocity,position,velocity'
)

# Rule plant-number: the cart-pole's levels, as numbers (not within a longer number or word).
PLANT_NUMBER=(
  'level -120|(^|[^[:alnum:]_.])-120([.]0*)?([^[:alnum:]_.]|$)'
  'level -80|(^|[^[:alnum:]_.])-80([.]0*)?([^[:alnum:]_.]|$)'
)

# Rule plant-step: a call of a plant's step, through an object or a pointer; the one file allowed.
PLANT_STEP=(
  'step_lanes(|([.]|->)step_lanes[[:space:]]*[(]'
  'step_linear(|([.]|->)step_linear[[:space:]]*[(]'
)
PLANT_STEP_CALLER=src/rollout/rollout.cpp

# =============================================================================================
case "${1:-}" in
  "") ;;
  --list) printf '%s\n' "${LAYERS[@]}"; exit 0 ;;
  -h | --help) usage; exit 0 ;;
  *) echo "check-architecture: unknown argument: $1" >&2; usage >&2; exit 2 ;;
esac

declare -A RANK=()
for i in "${!LAYERS[@]}"; do
  for u in ${LAYERS[i]}; do
    if [[ -n "${RANK[$u]:-}" ]]; then echo "check-architecture: unit $u is twice in LAYERS" >&2; exit 2; fi
    RANK[$u]=$i
  done
done

# unit_of PATH (relative to src/): sets U to the unit PATH belongs to (maybe one not in LAYERS).
unit_of() {
  local p=$1 stem u best=""
  if [[ "$p" == */* ]]; then U=${p%%/*}; return 0; fi
  stem=${p%%.*}
  if [[ -n "${RANK[$stem]:-}" ]]; then U=$stem; return 0; fi
  for u in "${!RANK[@]}"; do
    if [[ "$stem" == "${u}_"* ]] && ((${#u} > ${#best})); then best=$u; fi
  done
  U=${best:-$stem}
}

FILES=()
while IFS= read -r f; do FILES+=("$f"); done < <(find src -type f \( -name '*.cpp' -o -name '*.hpp' \
  -o -name '*.h' -o -name '*.cc' -o -name '*.hh' -o -name '*.cxx' -o -name '*.hxx' -o -name '*.ipp' \
  -o -name '*.inl' -o -name '*.hpp.in' -o -name '*.h.in' -o -name '*.cpp.in' \) | sort)
if ((${#FILES[@]} == 0)); then echo "check-architecture: no source files under src/" >&2; exit 2; fi

# Each check prints "file<TAB>line<TAB>message"; sorted() orders by file, then line.
sorted() { sort -t$'\t' -k1,1 -k2,2n -s | cut -f3-; }

# --- rule layer -------------------------------------------------------------------------------
check_layer() {
  local f rel hit rest n inc from to
  for f in "${FILES[@]}"; do
    rel=${f#src/}
    unit_of "$rel"
    if [[ -z "${RANK[$U]:-}" ]]; then
      if [[ "$rel" == */* ]]; then
        printf '%s\t1\t%s:1: layer: folder src/%s/ (unit %s) is not in the layer order\n' "$f" "$f" "$U" "$U"
      else
        printf '%s\t1\t%s:1: layer: file in src/ of unit %s, which is not in the layer order\n' "$f" "$f" "$U"
      fi
    fi
  done
  while IFS= read -r hit; do
    f=${hit%%:*} rest=${hit#*:}
    n=${rest%%:*} inc=${rest#*:}
    inc=${inc#*\"} inc=${inc%%\"*}
    unit_of "${f#src/}"
    from=$U
    if [[ "$inc" == "$GENERATED_PREFIX"/* ]]; then
      to=$GENERATED_UNIT
    elif [[ "$inc" != */* && "${f%/*}" != src && -f "${f%/*}/$inc" ]]; then
      to=$from
    else
      unit_of "$inc"
      to=$U
    fi
    if [[ -z "${RANK[$to]:-}" ]]; then
      printf '%s\t%s\t%s:%s: layer: #include "%s": unit %s is not in the layer order\n' "$f" "$n" "$f" "$n" "$inc" "$to"
    elif [[ -z "${RANK[$from]:-}" || "$to" == "$from" ]]; then
      :
    elif ((RANK[$to] == RANK[$from])); then
      printf '%s\t%s\t%s:%s: layer: %s -> %s: #include "%s": %s and %s are peers, which must not include each other\n' \
        "$f" "$n" "$f" "$n" "$from" "$to" "$inc" "$from" "$to"
    elif ((RANK[$to] > RANK[$from])); then
      printf '%s\t%s\t%s:%s: layer: %s -> %s: #include "%s": %s (rank %d) is above %s (rank %d)\n' \
        "$f" "$n" "$f" "$n" "$from" "$to" "$inc" "$to" "$((RANK[$to] + 1))" "$from" "$((RANK[$from] + 1))"
    fi
  done < <(grep -HnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"[^"]*"' "${FILES[@]}" || true)
}

# --- rules no-print and state-dim: match RULE DETAIL FILE... (patterns in CA_PATTERNS) --------
match() {
  local rule=$1 detail=$2
  shift 2
  (($# > 0)) || return 0
  awk -v rule="$rule" -v detail="$detail" '
    BEGIN {
      np = split(ENVIRON["CA_PATTERNS"], p, "\n")
      for (i = 1; i <= np; i++) { t = index(p[i], "|"); label[i] = substr(p[i], 1, t - 1); re[i] = substr(p[i], t + 1) }
      ne = split(ENVIRON["CA_EXEMPT"], e, "\n")
      for (i = 1; i <= ne; i++) { t = index(e[i], "|"); if (t) exempt[substr(e[i], 1, t - 1)] = substr(e[i], t) "|" }
    }
    {
      s = $0
      sub(/\/\/.*$/, "", s)
      gsub(/\/\*.*\*\//, "", s)
      if (s ~ /^[ \t]*\/\*/ || s ~ /^[ \t]*\*([ \t\/]|$)/) next
      for (i = 1; i <= np; i++)
        if (s ~ re[i] && index(exempt[FILENAME], "|" label[i] "|") == 0)
          printf "%s\t%d\t%s:%d: %s: %s (%s)\n", FILENAME, FNR, FILENAME, FNR, rule, label[i], detail
    }' "$@"
}

check_no_print() {
  local f files=()
  for f in "${FILES[@]}"; do [[ -f "$f" ]] && ! [[ "$f" =~ $PRINT_ALLOWED_RE ]] && files+=("$f"); done
  CA_PATTERNS=$(printf '%s\n' "${NO_PRINT[@]}") CA_EXEMPT=$(printf '%s\n' "${NO_PRINT_EXEMPT[@]}") \
    match no-print "the library must not log, print or run commands; leave that to src/cli/" "${files[@]}"
}

check_state_dim() {
  local f files=()
  for f in "${FILES[@]}"; do [[ -f "$f" ]] && ! plant_own "$f" && files+=("$f"); done
  CA_PATTERNS=$(printf '%s\n' "${STATE_DIM[@]}") CA_EXEMPT="" \
    match state-dim "hard-coded cart-pole state outside the plant's own files" "${files[@]}"
}

check_plant_number() {
  local f files=()
  for f in "${FILES[@]}"; do
    [[ -f "$f" && "$f" != src/plant/* && "$f" != src/cli/* && "$f" != src/main.cpp ]] && files+=("$f")
  done
  CA_PATTERNS=$(printf '%s\n' "${PLANT_NUMBER[@]}") CA_EXEMPT="" \
    match plant-number "a plant's number outside src/plant/; ask the plant (Plant::levels)" "${files[@]}"
}

check_plant_step() {
  local f files=()
  for f in "${FILES[@]}"; do [[ -f "$f" && "$f" != "$PLANT_STEP_CALLER" ]] && files+=("$f"); done
  CA_PATTERNS=$(printf '%s\n' "${PLANT_STEP[@]}") CA_EXEMPT="" \
    match plant-step "only the rollout engine ($PLANT_STEP_CALLER) steps a plant; call rollout()" "${files[@]}"
}

# =============================================================================================
total=0 summary=""
for rule in layer no-print state-dim plant-number plant-step; do
  out=$("check_${rule//-/_}" | sorted)
  n=0
  if [[ -n "$out" ]]; then
    printf '%s\n' "$out"
    n=$(printf '%s\n' "$out" | wc -l)
  fi
  total=$((total + n)) summary+="${summary:+, }$rule: $n"
done
if ((total > 0)); then
  echo "check-architecture: $total violations ($summary)"
  exit 1
fi
echo "check-architecture: ok (${#LAYERS[@]} layers, ${#FILES[@]} files checked)"
