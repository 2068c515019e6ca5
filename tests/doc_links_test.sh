#!/usr/bin/env bash
# Every relative link in README.md and docs/ (Markdown, code blocks left out)
# points at a file of the repository, and a #fragment at a heading of that
# page (GitHub's anchors: lower case, punctuation dropped, spaces as
# hyphens, a repeated heading's -1, -2, ...). Web links are not followed.
#
#   bash tests/doc_links_test.sh SOURCE_DIR
set -euo pipefail
cd "$1"
# The anchors of a Markdown page, one a line.
anchors() {
  awk '
    /^```/ { code = !code; next }
    code || !/^#+ / { next }
    {
      h = $0; sub(/^#+ +/, "", h); h = tolower(h)
      gsub(/[^a-z0-9 _-]/, "", h); gsub(/ /, "-", h)
      if (h in seen) { print h "-" seen[h]; seen[h]++ } else { print h; seen[h] = 1 }
    }' "$1"
}
status=0
checked=0
while IFS= read -r page; do
  dir=$(dirname "$page")
  # file:line:target for every ](target) outside code blocks.
  while IFS=$'\t' read -r line target; do
    checked=$((checked + 1))
    case "$target" in
      http://* | https://* | mailto:*) continue ;;
    esac
    file=${target%%#*}
    fragment=""
    [[ "$target" == *"#"* ]] && fragment=${target#*#}
    if [ -z "$file" ]; then
      resolved=$page
    else
      resolved=$dir/$file
    fi
    if [ ! -e "$resolved" ]; then
      echo "FAIL: $page:$line links to $target, but $resolved does not exist: fix the link or add the file"
      status=1
      continue
    fi
    if [ -n "$fragment" ] && [[ "$resolved" == *.md ]] &&
      ! anchors "$resolved" | grep -qxF -- "$fragment"; then
      echo "FAIL: $page:$line links to $target, but $resolved has no heading with the anchor" \
        "#$fragment: fix the link or the heading"
      status=1
    fi
  done < <(awk '
    /^```/ { code = !code; next }
    code { next }
    {
      s = $0
      while (match(s, /\]\([^) ]+\)/)) {
        printf "%d\t%s\n", FNR, substr(s, RSTART + 2, RLENGTH - 3)
        s = substr(s, RSTART + RLENGTH)
      }
    }' "$page")
done < <(
  echo README.md
  find docs -name '*.md' | sort
)
[ "$status" -eq 0 ] && echo "$checked links in README.md and docs/ resolve"
exit "$status"
