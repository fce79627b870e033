# Sourced by the pipeline scripts: use the uninstalled plugin when the tree is built, and
# print the pipeline instead of running it with --print.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -d "$here/build/gst" ] && export GST_PLUGIN_PATH="$here/build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
run_pipeline() {
  if [ "${PRINT_ONLY:-0}" = 1 ]; then echo "$*"; else exec gst-launch-1.0 -e "$@"; fi
}
if [ "${1:-}" = "--print" ]; then PRINT_ONLY=1; shift; fi
# TRACKER=ragdolltrack (or any element line) picks the tracker.
tracker="${TRACKER:-swarmtrack}"
