#!/bin/sh
# Gathers under STAGING (as a tree to copy onto /) every file outside PREFIX
# that the installed daemon maps when it serves, and nothing else: the
# libraries it links, what they load with dlopen (Mesa's EGL vendor, its
# llvmpipe driver and LLVM, OSMesa, an osgDB plugin for each mesh format),
# each under its real name and its soname, and the GLVND vendor file that
# leads libEGL to Mesa. The Dockerfile's runtime stage copies that tree, in
# place of the packages that hold these files and the many more they depend
# on (GDAL through OpenCV, for one). Files of the packages listed in BASE,
# those of the base image both stages start from (libc, libstdc++, ...),
# are left out.
#   usage: runtime-files.sh PREFIX STAGING MESHES BASE
# MESHES is a folder holding cube.obj, cube.stl, cube.ply and cube.dae.
set -eu

[ $# -eq 4 ] || { echo "usage: $0 PREFIX STAGING MESHES BASE" >&2; exit 2; }
prefix=$1 staging=$2 meshes=$3 base=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One visual of each mesh format the loader reads, so that each plugin loads.
visuals=""
for format in obj stl ply dae; do
    [ -r "$meshes/cube.$format" ] || { echo "$0: no $meshes/cube.$format" >&2; exit 2; }
    cp "$meshes/cube.$format" "$work/"
    visuals="$visuals<model name=\"$format\"><static>true</static><link name=\"l\"><visual name=\"v\"><geometry><mesh><uri>cube.$format</uri></mesh></geometry></visual></link></model>"
done
printf '<?xml version="1.0"?>\n<sdf version="1.9"><world name="w">%s</world></sdf>\n' "$visuals" >"$work/world.sdf"

# Each executable serving that world, with each way it renders on a CPU; its
# maps once it listens (the scene loaded, the context made, shaders compiled).
for run in "sonarsimd --gl egl-surfaceless" "sonarsimd-osmesa --gl osmesa"; do
    set -- $run
    # Without Mesa's shader cache, which would be mapped from $HOME.
    MESA_SHADER_CACHE_DISABLE=true "$prefix/bin/$1" --gl "$3" --scene "$work/world.sdf" \
        --listen tcp://127.0.0.1:0 >"$work/out" 2>&1 &
    pid=$!
    tries=0
    until grep -q "listening on" "$work/out"; do
        tries=$((tries + 1))
        if [ $tries -gt 600 ] || ! kill -0 $pid 2>/dev/null; then
            echo "$0: $run did not listen:" >&2
            cat "$work/out" >&2
            exit 1
        fi
        sleep 0.2
    done
    awk '$6 ~ /^\// { print $6 }' /proc/$pid/maps >>"$work/maps"
    kill $pid
    wait $pid || true
done
echo /usr/share/glvnd/egl_vendor.d/50_mesa.json >>"$work/maps"

# dpkg knows most libraries by their /lib path, which /usr/lib is on Debian 12.
owner() { dpkg-query -S "$1" 2>/dev/null | head -n1 | cut -d: -f1; }
for file in $(sort -u "$work/maps"); do
    case "$file" in "$prefix"/*) continue ;; esac
    [ -f "$file" ] || continue # memfd:, /dev/...: no file to copy
    package=$(owner "$file")
    [ -n "$package" ] || package=$(owner "${file#/usr}")
    [ -n "$package" ] || { echo "$0: $file belongs to no package" >&2; exit 1; }
    grep -qx "$package" "$base" && continue
    mkdir -p "$staging$(dirname "$file")"
    cp -p "$file" "$staging$file"
    soname=$(objdump -p "$file" 2>/dev/null | awk '$1 == "SONAME" { print $2 }')
    if [ -n "$soname" ] && [ "$soname" != "$(basename "$file")" ]; then
        ln -sf "$(basename "$file")" "$staging$(dirname "$file")/$soname"
    fi
    echo "$file" >>"$work/copied"
done

# The names the loader finds them by, where those are links elsewhere
# (liblapack.so.3, an alternative, is lapack/liblapack.so.3.11.0).
for file in "$prefix"/bin/sonarsimd* $(cat "$work/copied"); do
    ldd "$file" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// { print $3 }'
done | sort -u | while read -r name; do
    real=$(realpath "$name")
    [ -e "$staging$real" ] || continue # in the base image, or under PREFIX
    dir=$(realpath "$(dirname "$name")")
    [ -e "$staging$dir/$(basename "$name")" ] || ln -s "$real" "$staging$dir/$(basename "$name")"
done
