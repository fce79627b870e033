#!/usr/bin/python3
"""One identity per face: runs `facedetect ! TRACKER roi-from=face` on an OTB-style face sequence
(img/0001.jpg..., groundtruth_rect.txt) and says on how many of the frames where facedetect
found the face one track id is on it, and which confirmed tracks never were on the face.

Usage: face_identity.py SEQUENCE_DIR... [-t "ragdolltrack ..."]... [--json FILE]
Uninstalled, run it with GST_PLUGIN_PATH=build/gst GI_TYPELIB_PATH=build/gst
LD_LIBRARY_PATH=build/gst. A face counts as detected on a frame when a facedetect box overlaps
the annotated one (IoU >= 0.3: Haar boxes are squarer than the annotation); a track is on the
face when it is reported, not lost, and overlaps the annotation at IoU >= 0.3.
"""
import argparse
import collections
import json
import os
import re
import sys

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstVideo", "1.0")
gi.require_version("GstSwarmtrack", "1.0")
from gi.repository import Gst, GstSwarmtrack, GstVideo  # noqa: E402

ON = 0.3
FACE = re.compile(r"x\\*=\\*\(uint\\*\)(\d+).*?y\\*=\\*\(uint\\*\)(\d+).*?"
                  r"width\\*=\\*\(uint\\*\)(\d+).*?height\\*=\\*\(uint\\*\)(\d+)")


def iou(a, b):
    iw = max(0.0, min(a[0] + a[2], b[0] + b[2]) - max(a[0], b[0]))
    ih = max(0.0, min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1]))
    inter = iw * ih
    return inter / (a[2] * a[3] + b[2] * b[3] - inter) if inter > 0 else 0.0


def run(seq, tracker):
    truth = [tuple(float(v) for v in line.replace("\t", ",").split(",")[:4])
             for line in open(os.path.join(seq, "groundtruth_rect.txt")) if line.strip()]
    line = (f'multifilesrc location="{seq}/img/%04d.jpg" index=1 stop-index={len(truth)} '
            "caps=image/jpeg,framerate=25/1 ! jpegdec ! videoconvert ! "
            "facedetect display=false name=detector ! videoconvert ! video/x-raw,format=I420 ! "
            f"{tracker} roi-from=face name=tracker ! fakesink sync=false")
    pipeline = Gst.parse_launch(line)
    live = {}  # per buffer timestamp: [(id, box, lost)] of the reported tracks

    def tracks(pad, info):
        buf = info.get_buffer()
        live[buf.pts] = [(m.track_id, (m.x, m.y, m.width, m.height), bool(m.estimate.lost))
                         for m in GstSwarmtrack.buffer_get_swarmtrack_tracks(buf)]
        return Gst.PadProbeReturn.OK

    pipeline.get_by_name("tracker").get_static_pad("src").add_probe(Gst.PadProbeType.BUFFER,
                                                                    tracks)
    found = {}  # per timestamp: facedetect's boxes (its element messages)
    bus = pipeline.get_bus()
    pipeline.set_state(Gst.State.PLAYING)
    while True:
        msg = bus.timed_pop(Gst.CLOCK_TIME_NONE)
        if msg.type == Gst.MessageType.ERROR:
            sys.exit(f"{tracker}: {msg.parse_error()[0].message}")
        if msg.type == Gst.MessageType.EOS:
            break
        st = msg.get_structure()
        if msg.type == Gst.MessageType.ELEMENT and st and st.get_name() == "facedetect":
            ok, ts = st.get_uint64("timestamp")
            # The faces are a GstValueList, which PyGObject cannot read: parse its text.
            found[ts] = [tuple(float(v) for v in m) for m in FACE.findall(st.to_string())]
    pipeline.set_state(Gst.State.NULL)
    frames = [(found.get(ts, []), live[ts]) for ts in sorted(live)]

    detected, on_face = 0, collections.Counter()
    seen_on, frames_of = set(), collections.Counter()
    for (boxes, live), gt in zip(frames, truth):
        for tid, box, lost in live:
            frames_of[tid] += 1
            if not lost and iou(box, gt) >= ON:
                seen_on.add(tid)
        if not any(iou(b, gt) >= ON for b in boxes):
            continue
        detected += 1
        ids = {tid for tid, box, lost in live if not lost and iou(box, gt) >= ON}
        for tid in ids:
            on_face[tid] += 1
    best, share = (on_face.most_common(1)[0] if on_face else (None, 0))
    never = sorted(tid for tid in frames_of if tid not in seen_on)
    print(f"{os.path.basename(seq)}, {tracker}: face detected on {detected} of {len(truth)} "
          f"frames; track {best} on it in {share} ({share / max(1, detected):.0%}); ids on it "
          f"{len(on_face)}; confirmed tracks never on the face: {len(never)} (their frames: "
          f"{', '.join(str(frames_of[t]) for t in never) or '-'})")
    return {"sequence": os.path.basename(seq), "tracker": tracker, "frames": len(truth),
            "detected": detected, "best_id": best, "best_frames": share,
            "ids_on_face": len(on_face), "never_on_face": [frames_of[t] for t in never]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sequence", nargs="+")
    ap.add_argument("-t", "--tracker", action="append")
    ap.add_argument("--json", help="write every result here")
    a = ap.parse_args()
    Gst.init(None)
    if not Gst.ElementFactory.find("facedetect"):
        sys.exit("facedetect (gst-plugins-bad's OpenCV plugin) is not installed")
    rows = [run(seq.rstrip("/"), tracker) for seq in a.sequence
            for tracker in a.tracker or ["ragdolltrack", "swarmtrack"]]
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"on_iou": ON, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
