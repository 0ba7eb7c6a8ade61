#!/usr/bin/env bash
# Checks the layout of lib/ (given as $1, default lib): every folder has a
# README.md whose "May include:" line names the other folders its files may
# include, and every #include "x" of a file resolves to a file of its own
# folder or of one of those. Prints each violation and exits 1 if there is one.
set -uo pipefail
lib=${1:-lib}
bad=0
for dir in "$lib"/*/; do
  dir=${dir%/}; name=${dir##*/}
  if [ ! -f "$dir/README.md" ]; then
    echo "$dir: no README.md"; bad=1; continue
  fi
  allowed=$(sed -n 's/^May include://p' "$dir/README.md" | grep -oE '\b[a-z_]+/' | tr -d / | grep -vx lib | tr '\n' ' ')
  if ! grep -q '^May include:' "$dir/README.md"; then
    echo "$dir/README.md: no \"May include:\" line"; bad=1
  fi
  for f in "$dir"/*.cpp "$dir"/*.hpp; do
    [ -e "$f" ] || continue
    while read -r inc; do
      [ -n "$inc" ] || continue
      if [ -e "$dir/$inc" ]; then continue; fi
      found=""
      for other in "$lib"/*/; do
        other=${other%/}
        [ -e "$other/$inc" ] && found=${other##*/}
      done
      if [ -z "$found" ]; then
        echo "$f: includes \"$inc\", which is in no folder of $lib"; bad=1
      elif ! [[ " $allowed " == *" $found "* ]]; then
        echo "$f: includes $found/$inc, but $name/ may include only: ${allowed:-nothing}"; bad=1
      fi
    done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f")
  done
done
for f in "$lib"/*.cpp "$lib"/*.hpp; do
  [ -e "$f" ] && { echo "$f: a file outside the folders of $lib"; bad=1; }
done
exit $bad
