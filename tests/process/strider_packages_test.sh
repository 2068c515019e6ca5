#!/usr/bin/env bash
# README command 1 installs only `scripts/install-deps.sh strider`: checks that
# those packages (and what they depend on) bring every file the `strider`
# target is built from, so that the first command still works on a fresh
# Debian 12 machine when the code starts to use another library (CI installs
# every package, so its build alone would not notice).
#
#   bash tests/process/strider_packages_test.sh SOURCE_DIR BUILD_DIR
#
# BUILD_DIR: a Ninja build that has built `strider`. The files: every header
# its objects included (Ninja's deps log), every library and tool it was
# linked or generated with, and what a configure with -DSTRIDER_TESTS=OFF
# finds (in a temporary folder: the compiler, the CMake packages, pkg-config
# modules). Each file's owning package (dpkg) must be in the closure of the
# strider set under Depends and Pre-Depends among the installed packages.
# That configure must also not look for GoogleTest or Google Benchmark.
# Exit 77 (skipped) where dpkg is not the package manager.
set -euo pipefail
src=$(realpath "$1")
build=$(realpath "$2")
command -v dpkg-query >/dev/null || {
  echo "SKIPPED: no dpkg-query: not a Debian machine"
  exit 77
}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The strider set and its closure over the installed packages.
bash "$src/scripts/install-deps.sh" --list strider >"$work/set"
dpkg-query -W -f='${db:Status-Abbrev}\t${Package}\t${Pre-Depends}, ${Depends}\t${Provides}\n' |
  awk -F'\t' '$1 ~ /^ii/' >"$work/installed"
awk -F'\t' '
  function names(field, out,   n, i, parts, name) {
    n = split(field, parts, /[,|]/)
    for (i = 1; i <= n; i++) {
      name = parts[i]
      sub(/\(.*\)/, "", name); sub(/\[.*\]/, "", name); sub(/:[a-z0-9]+/, "", name)
      gsub(/[ \t]/, "", name)
      if (name != "") out[name] = 1
    }
  }
  FNR == NR { wanted[$1] = 1; queue[++tail] = $1; next }
  {
    installed[$2] = 1; deps[$2] = $3
    split("", provided); names($4, provided)
    for (v in provided) providers[v] = providers[v] " " $2
  }
  END {
    for (head = 1; head <= tail; head++) {
      p = queue[head]
      if (!(p in installed)) {
        # A virtual package: every installed provider of it.
        n = split(providers[p], prov, " ")
        for (i = 1; i <= n; i++) if (!(prov[i] in seen)) { seen[prov[i]] = 1; queue[++tail] = prov[i] }
        continue
      }
      if (p in done) continue
      done[p] = 1
      print p
      split("", next_names); names(deps[p], next_names)
      for (d in next_names) if (!(d in seen)) { seen[d] = 1; queue[++tail] = d }
    }
  }' "$work/set" "$work/installed" | sort -u >"$work/closure"
missing_set=$(comm -23 <(sort -u "$work/set") "$work/closure")
if [ -n "$missing_set" ]; then
  echo "FAIL: packages of the strider set are not installed here: $missing_set" \
    "(run scripts/install-deps.sh strider as root)"
  exit 1
fi

# The files the strider target is built from.
cd "$build"
objects=$(ninja -t inputs app/strider | grep '\.o$')
{
  ninja -t deps $objects | sed -n 's|^    \(/.*\)|\1|p'
  ninja -t inputs app/strider | grep '^/'
} | grep -v "^$src/" | grep -v "^$build/" | sort -u >"$work/files"
[ -s "$work/files" ] || {
  echo "FAIL: no headers or libraries found for app/strider in $build (is strider built?)"
  exit 1
}
# (-DSTRIDER_PYTHON=OFF: the Python module is optional and its packages are
# the build set's; with them installed the configure would find them.)
source "$src/scripts/offline-sources.sh"
cmake -S "$src" -B "$work/configure" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRIDER_TESTS=OFF \
  "${STRIDER_OFFLINE_CMAKE_ARGS[@]}" \
  -DSTRIDER_PYTHON=OFF >"$work/configure.log" 2>&1 || {
  cat "$work/configure.log"
  echo "FAIL: the configure with -DSTRIDER_TESTS=OFF failed (log above)"
  exit 1
}
if grep -E '^(GTest|benchmark)_DIR:' "$work/configure/CMakeCache.txt"; then
  echo "FAIL: a configure with -DSTRIDER_TESTS=OFF looks for GoogleTest or Google Benchmark" \
    "(above), which the strider set does not install: find them only if(STRIDER_TESTS)"
  exit 1
fi
# Absolute paths the configure found (compiler, tools, package folders, libraries).
sed -n 's|^[A-Za-z0-9_]*:\(FILEPATH\|PATH\|STRING\|INTERNAL\)=\(/usr/[^;]*\)$|\2|p' \
  "$work/configure/CMakeCache.txt" | while read -r f; do [ -e "$f" ] && echo "$f"; done \
  >>"$work/files"
for tool in cmake ninja pkg-config; do command -v "$tool" >>"$work/files"; done

# Each file's package: the path as used, else with symlinks resolved, else
# without its /usr prefix (files that dpkg knows by their pre-usrmerge path).
owner() {
  local f=$1 r
  for r in "$(realpath -s -m "$f")" "$(realpath -m "$f")"; do
    dpkg-query -S "$r" 2>/dev/null && return 0
    [[ "$r" == /usr/* ]] && dpkg-query -S "${r#/usr}" 2>/dev/null && return 0
  done
  echo "NONE: $f"
}
sort -u "$work/files" | xargs -r realpath -s -m | sort -u >"$work/paths"
# Most files in one dpkg-query; the rest one by one.
{ xargs -r dpkg-query -S <"$work/paths" 2>/dev/null || true; } >"$work/owned"
sed -n 's|^.*: \(/.*\)$|\1|p' "$work/owned" | sort -u >"$work/found"
comm -23 "$work/paths" "$work/found" | while read -r f; do owner "$f"; done >>"$work/owned"

# One awk for the verdicts (a process per file took minutes on a busy machine).
awk -v set_size="$(wc -l <"$work/set")" '
  FNR == NR { closure[$1] = 1; next }
  /^NONE: / {
    printf "FAIL: the strider target is built from %s, which no Debian package owns: strider ", substr($0, 7)
    print "takes its libraries from Debian packages only"
    bad = 1; next
  }
  {
    at = index($0, ": /"); path = substr($0, at + 2)
    n = split(substr($0, 1, at - 1), pkgs, /, /); ok = 0
    for (i = 1; i <= n; i++) {
      p = pkgs[i]; sub(/:.*/, "", p); used[p] = 1
      if (p in closure) ok = 1
    }
    files++
    if (!ok) {
      owner = substr($0, 1, at - 1)
      if (!(owner in missing)) { missing[owner] = path; order[++nm] = owner }
      count[owner]++
    }
  }
  END {
    for (k = 1; k <= nm; k++) {
      o = order[k]
      printf "FAIL: the strider target is built from %d file(s) of %s (%s, ...), which ", count[o], o, missing[o]
      print "\"install-deps.sh strider\" does not bring: add it to STRIDER_PACKAGES in scripts/install-deps.sh"
      bad = 1
    }
    if (bad) exit 1
    np = 0; for (p in used) np++
    printf "%d files of the strider build, from %d packages, all brought by the %d packages of ", files, np, set_size
    print "\"install-deps.sh strider\""
  }' "$work/closure" "$work/owned"
