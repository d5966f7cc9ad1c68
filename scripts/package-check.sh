#!/usr/bin/env bash
# The install and the Debian package, checked (scripts/test.sh runs it; docs/install.md):
#   scripts/package-check.sh [BUILD_DIR]     (default build/ci, already built)
# 1. `cmake --install` into a scratch prefix puts the binary, the man pages, the bash, zsh and
#    fish completions and the docs in place, and the installed binary runs. Of a build without
#    the generated files (the pgbench target alone), it installs the rest and names what it left.
# 2. `cpack -G DEB` makes pgbench_VERSION_ARCH.deb. Its Depends line names exactly the run-time
#    libraries (no -dev package, nothing of the tests), its file list is what the install has,
#    under /opt/pgbench; unpacked with `dpkg -x` into a scratch folder, its binary runs a short
#    experiment, its man page renders and its completion completes.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/ci}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail() {
  echo "package-check: $*" >&2
  exit 1
}
files=(bin/pgbench share/man/man1/pgbench.1.gz share/man/man1/pgbench-train.1.gz share/man/man1/pgbench-sweep.1.gz
  share/bash-completion/completions/pgbench share/zsh/site-functions/_pgbench
  share/fish/vendor_completions.d/pgbench.fish share/doc/pgbench/README.md share/doc/pgbench/docs/methods.md
  share/doc/pgbench/presets/quick.json)

# 1. cmake --install
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
for f in "${files[@]}"; do [[ -e $scratch/prefix/$f ]] || fail "cmake --install did not install $f"; done
"$scratch/prefix/bin/pgbench" --version | grep -q "not PostgreSQL's pgbench" || fail "the installed binary does not run"
# without a generated file: the rest is installed, and the file named
gen=$build/share/fish/vendor_completions.d/pgbench.fish
mv "$gen" "$scratch/kept.fish"
skipped=$(cmake --install "$build" --prefix "$scratch/partial" 2>&1 >/dev/null) || {
  mv "$scratch/kept.fish" "$gen"
  fail "cmake --install fails when a generated file was not built"
}
mv "$scratch/kept.fish" "$gen"
[[ -x $scratch/partial/bin/pgbench && $skipped == *"not installed, since they were not built"*pgbench.fish* ]] ||
  fail "cmake --install of a partial build did not install the rest and name what it skipped: $skipped"

# 2. the Debian package
(cd "$build" && cpack -G DEB -B "$scratch/deb" >/dev/null) || fail "cpack -G DEB failed"
deb=$(ls "$scratch"/deb/pgbench_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
echo "package-check: $(basename "$deb"), Depends: $depends"
names=$(tr ',' '\n' <<<"$depends" | sed 's/^ *//; s/ .*//' | sort | tr '\n' ' ')
[[ $names == "libc6 libfmt9 libgcc-s1 libspdlog1.10-fmt9 libstdc++6 zlib1g " ]] ||
  fail "Depends names $names; expected the run-time libraries libc6 libfmt9 libgcc-s1 libspdlog1.10-fmt9 libstdc++6 zlib1g"
listing=$(dpkg-deb -c "$deb" | awk '{print $NF}')
for f in "${files[@]}"; do grep -qx "./opt/pgbench/$f" <<<"$listing" || fail "the package lacks /opt/pgbench/$f"; done
outside=$(grep -v '^\./opt/' <<<"$listing" | grep -v '^\./$' || true)
[[ -z $outside ]] || fail "the package installs outside /opt/pgbench: $outside"
dpkg -x "$deb" "$scratch/root"
exe=$scratch/root/opt/pgbench/bin/pgbench
"$exe" --version
(cd "$scratch" && "$exe" -q train --preset "$scratch/root/opt/pgbench/share/doc/pgbench/presets/quick.json" \
  --episodes 100 --seeds 2 -o run.json) || fail "the unpacked binary does not train"
grep -q '"final"' "$scratch/run.json" || fail "the unpacked binary wrote no result"
if command -v man >/dev/null; then
  man -l "$scratch/root/opt/pgbench/share/man/man1/pgbench-train.1.gz" 2>/dev/null | grep -q -- "--episodes" ||
    fail "pgbench-train(1) does not render"
fi
got=$(bash -c "source '$scratch/root/opt/pgbench/share/bash-completion/completions/pgbench'
  COMP_WORDS=(pgbench tra); COMP_CWORD=1; _pgbench; echo \"\${COMPREPLY[*]}\"")
[[ $got == train ]] || fail "the packaged completion completes 'pgbench tra' as '$got'"
if command -v fish >/dev/null; then
  got=$(fish -N -c "source '$scratch/root/opt/pgbench/share/fish/vendor_completions.d/pgbench.fish'; complete -C 'pgbench tra'" | cut -f1)
  [[ $got == train ]] || fail "the packaged fish completion completes 'pgbench tra' as '$got'"
fi
echo "package-check: ok (cmake --install, and the .deb's Depends, files, binary, man page and completion)"
