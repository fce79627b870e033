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
# --scale 2 (frames and truth upscaled before the tracker) with each format, and gray: the
# size and the format go into one caps filter, which gst-launch needs.
for args in "--scale 2" "--scale 2 --format RGB --gray"; do
  # shellcheck disable=SC2086
  "$evaluate" -d "$dir/datasets" -t swarmtrack $args --json "$dir/scaled.json" > "$dir/scaled" 2>&1 ||
    { cat "$dir/scaled"; exit 1; }
  python3 - "$dir/scaled.json" "$args" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["scale"] == 2, r["scale"]
x = r["results"][0]
assert x["frames"] == 89 and x["precision20"] > 0.9, (sys.argv[2], x["frames"], x["precision20"])
print("scaled ok:", sys.argv[2])
PY
done
# --frame-step 3: every third image (1, 4, ..., 88), linked under a temporary folder that is
# removed afterwards; 30 frames, 29 of them scored.
mkdir "$dir/tmp"
TMPDIR="$dir/tmp" "$evaluate" -d "$dir/datasets" -t swarmtrack --frame-step 3 --json "$dir/step.json" \
  > "$dir/step" 2>&1 || { cat "$dir/step"; exit 1; }
[ -z "$(ls -A "$dir/tmp")" ] || { echo "--frame-step left $(ls "$dir/tmp") behind"; exit 1; }
python3 - "$dir/step.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["frame_step"] == 3, r["frame_step"]
assert r["sequences"] == [{"name": "Generated", "frames": 30}], r["sequences"]
x = r["results"][0]
assert x["frames"] == 29 and x["precision20"] > 0.9, (x["frames"], x["precision20"])
print("frame step ok")
PY
"$evaluate" -d "$dir/datasets" -t swarmtrack --frame-step 9 > /dev/null 2> "$dir/err" && exit 1
grep -q -- "--frame-step 9: expected 1 to 8" "$dir/err" || { cat "$dir/err"; exit 1; }
# --mot: SORT, the IOU tracker and an element on a generated MOTChallenge-style sequence (one
# object detected on every frame, a false detection on the background every 10th frame).
"$make_sequence" --mot "$dir/mot/GeneratedMot" 60
"$evaluate" --mot "$dir/mot" -t swarmtrack --mot-results "$dir/results" > "$dir/mot.txt" 2>&1 ||
  { cat "$dir/mot.txt"; exit 1; }
cat "$dir/mot.txt"
python3 - "$dir/mot.txt" <<'PY'
import sys
rows = {}
for line in open(sys.argv[1]):
    f = line.split()
    if f and f[0] == "GeneratedMot":
        label = " ".join(f[1:-6])
        rows[label] = dict(mota=float(f[-6]), idf1=float(f[-5]), fp=int(f[-4]), misses=int(f[-3]))
assert set(rows) == {"SORT", "IOU tracker", "swarmtrack roi-from=det"}, rows.keys()
assert rows["SORT"]["mota"] > 0.9 and rows["SORT"]["fp"] == 0, rows["SORT"]  # never confirms a one-off
assert rows["swarmtrack roi-from=det"]["idf1"] > 0.6, rows
print("mot ok")
PY
# --mot-results: each tracker's boxes in MOTChallenge's result format with its confidence, the
# object's track on nearly every one of the 60 frames (frames and pixels from 1).
python3 - "$dir/results" <<'PY'
import os, re, sys
root = sys.argv[1]
assert sorted(os.listdir(root)) == ["0-SORT", "1-IOU_tracker", "2-swarmtrack_roi-from_det"], os.listdir(root)
rows = [l.strip().split(",") for l in open(os.path.join(root, "2-swarmtrack_roi-from_det", "GeneratedMot.txt"))]
# conf: the element's confidence, 0..1 to four places (the baselines have none and write 1).
assert all(len(r) == 10 and re.fullmatch(r"[01]\.\d{4}", r[6]) and 0 <= float(r[6]) <= 1
           and r[7:] == ["-1", "-1", "-1"] for r in rows), rows[:3]
frames = {int(r[0]) for r in rows}
assert min(frames) >= 1 and max(frames) <= 60 and len(frames) >= 50, sorted(frames)
print("mot results ok")
PY
