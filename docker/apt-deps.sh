#!/bin/sh
# Installs the Debian packages of the given lists that are not installed yet.
# `make` runs it with docker/debian-packages.txt; the Dockerfile's build
# stage runs it the same way, and its client stage with
# docker/debian-client-packages.txt. A list holds one package a line;
# '#' starts a comment.
set -eu

[ $# -gt 0 ] || { echo "usage: $0 PACKAGE-LIST..." >&2; exit 2; }
for list in "$@"; do
    [ -r "$list" ] || { echo "$0: cannot read package list $list" >&2; exit 2; }
done

missing=""
for p in $(sed -e 's/#.*//' "$@"); do
    dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed' || missing="$missing $p"
done
[ -n "$missing" ] || exit 0

sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo
echo "Installing Debian packages:$missing"
$sudo apt-get update -qq
# env, not a prefix assignment: sudo would drop the variable.
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
