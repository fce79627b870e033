#!/usr/bin/env bash
# The evaluation tool end to end on a sequence the test generates, with known ground truth.
set -euo pipefail
evaluate="$1"; make_sequence="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$make_sequence" "$dir/datasets/Generated" 90
cat > "$dir/experiments.txt" <<'X'
# group | label | tracker
test | swarm | swarmtrack
test | ragdoll | ragdolltrack
baseline | CamShift | camshift
X
"$evaluate" -d "$dir/datasets" -x "$dir/experiments.txt" --json "$dir/r.json" > "$dir/table" 2> "$dir/progress"
cat "$dir/table"
grep -q '\[3/3\] Generated: CamShift' "$dir/progress" || { echo "no progress lines"; exit 1; }
python3 - "$dir/r.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert [s["name"] for s in r["sequences"]] == ["Generated"]
by = {r["configs"][x["config"]]["label"]: x for x in r["results"]}
assert set(by) == {"swarm", "ragdoll", "CamShift"}, by.keys()
for label in ("swarm", "ragdoll"):
    x = by[label]
    assert x["frames"] == 89, x["frames"]          # frames 2..90 scored
    assert len(x["eps_s"]) == 89 and len(x["iou"]) == 89
    assert x["precision20"] > 0.95, (label, x["precision20"])
    assert x["ms_per_frame"] > 0
for x in r["results"]:
    assert 0.0 <= x["auc"] <= 1.0
print("ok")
PY
# --starts 2: the sequence again from its middle frame (image 46), scored on frames 47..90.
"$evaluate" -d "$dir/datasets" -t swarmtrack --starts 2 --json "$dir/s.json" > "$dir/table2" 2> /dev/null
python3 - "$dir/s.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert [s["name"] for s in r["sequences"]] == ["Generated", "Generated@46"], r["sequences"]
frames = sorted(x["frames"] for x in r["results"])
assert frames == [44, 89], frames
assert all(x["precision20"] > 0.95 for x in r["results"]), [x["precision20"] for x in r["results"]]
print("starts ok")
PY
