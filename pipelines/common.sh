# Sourced by the pipeline scripts: use the uninstalled plugin when the tree is built, print
# the pipeline instead of running it with --print (anywhere among the arguments), and the
# script's own header with --help (or when arguments are missing: need N).
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -d "$here/build/gst" ] && export GST_PLUGIN_PATH="$here/build/gst${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}"
run_pipeline() {
  if [ "${PRINT_ONLY:-0}" = 1 ]; then echo "$*"; else exec gst-launch-1.0 -e "$@"; fi
}
usage() { sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; }  # the header comment
args=()
for arg in "$@"; do
  case "$arg" in
    --print) PRINT_ONLY=1 ;;
    -h|--help) usage; exit 0 ;;
    *) args+=("$arg") ;;
  esac
done
set -- ${args[@]+"${args[@]}"}
need() { if [ "${#args[@]}" -lt "$1" ]; then usage >&2; exit 2; fi; }
# TRACKER=ragdolltrack (or any element line) picks the tracker.
tracker="${TRACKER:-swarmtrack}"
# The tracker's element line with a script's properties ($@): those TRACKER sets come last,
# so they win (TRACKER="ragdolltrack draw=box" draws only the box).
tracker_with() {
  local name="${tracker%% *}" own=""
  [ "$name" != "$tracker" ] && own="${tracker#* }"
  echo "$name $* $own"
}
