#!/usr/bin/env bash
# `meson install` gives a working install: staged into a scratch folder, the plugin loads from
# there and runs a pipeline, and the plugin and swarmtrack-render find the metadata library
# by their run path (no LD_LIBRARY_PATH, no ldconfig). Usage: test_install.sh BUILD_DIR
# [PYTHON] (one with PyGObject, to load the installed typelib; none: not checked)
set -euo pipefail
build="$1"
python="${2:-}"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
unset LD_LIBRARY_PATH  # meson test points it at the build tree; an install must not need it
meson install -C "$build" --no-rebuild --quiet --destdir "$dir/stage" > "$dir/log" 2>&1 ||
  { cat "$dir/log"; echo "meson install failed"; exit 1; }
plugin=$(find "$dir/stage" -name libgstswarmtrack.so -path '*/gstreamer-1.0/*')
render=$(find "$dir/stage" -name swarmtrack-render -type f)
[ -n "$plugin" ] || { echo "no plugin installed into a gstreamer-1.0 folder"; exit 1; }
[ -n "$render" ] || { echo "swarmtrack-render not installed"; exit 1; }
for binary in "$plugin" "$render"; do
  lib=$(ldd "$binary" | awk '/libgstswarmtrackmeta/ { print $3 }')
  case "$lib" in
    "$dir/stage"/*) ;;
    *) echo "$binary loads the metadata library from '$lib', not from its install"; exit 1 ;;
  esac
done
export GST_REGISTRY="$dir/registry.bin" GST_PLUGIN_PATH="$(dirname "$plugin")"
gst-inspect-1.0 swarmtrack > "$dir/inspect" 2>&1 || { cat "$dir/inspect"; echo "gst-inspect"; exit 1; }
grep -q "$(dirname "$plugin")" "$dir/inspect" || { echo "not loaded from the install"; exit 1; }
gst-inspect-1.0 ragdolltrack > /dev/null
gst-launch-1.0 -q videotestsrc num-buffers=5 pattern=ball ! video/x-raw,width=160,height=120 ! \
  swarmtrack roi=60,40,30,30 ! fakesink || { echo "a pipeline through the installed plugin"; exit 1; }
"$render" --help > /dev/null || { echo "the installed swarmtrack-render"; exit 1; }
typelib=$(find "$dir/stage" -name 'GstSwarmtrack-1.0.typelib')
if [ -n "$typelib" ] && [ -n "$python" ]; then
  # In a scratch folder the loader needs telling where the library is; under /usr it finds it.
  GI_TYPELIB_PATH="$(dirname "$typelib")" LD_LIBRARY_PATH="$(dirname "$(dirname "$plugin")")" \
    "$python" -c "import gi; gi.require_version('GstSwarmtrack', '1.0'); from gi.repository import GstSwarmtrack" ||
    { echo "the installed typelib"; exit 1; }
fi
echo ok
