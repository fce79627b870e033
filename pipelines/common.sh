# Sourced by the pipeline scripts: use the uninstalled plugin when the tree is built, and
# print the pipeline instead of running it with --print (anywhere among the arguments).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -d "$here/build/gst" ] && export GST_PLUGIN_PATH="$here/build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
run_pipeline() {
  if [ "${PRINT_ONLY:-0}" = 1 ]; then echo "$*"; else exec gst-launch-1.0 -e "$@"; fi
}
args=()
for arg in "$@"; do
  if [ "$arg" = "--print" ]; then PRINT_ONLY=1; else args+=("$arg"); fi
done
set -- ${args[@]+"${args[@]}"}
# TRACKER=ragdolltrack (or any element line) picks the tracker.
tracker="${TRACKER:-swarmtrack}"
