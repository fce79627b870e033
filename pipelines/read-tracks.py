#!/usr/bin/python3
"""Reads the tracking metadata of every buffer from Python (PyGObject): every track on it, with
GstSwarmtrack.buffer_get_swarmtrack_tracks() (GstSwarmtrack-1.0 typelib, built with the project). Prints one line per
buffer and, with --plot FILE.png, draws the track and the last particles.

Usage: read-tracks.py [--input VIDEO] [--roi x,y,w,h] [--tracker ragdolltrack|swarmtrack ...]
                      [--frames N] [--plot FILE.png]
Without --input it tracks videotestsrc's moving ball (--frames of it, 120 unless given); with
it, the whole file, or its first --frames. --roi is in the input's pixels; the lines printed
are read after a videoscale to 640x480, so their boxes are in those (the metas are rescaled
with the picture). Uninstalled, run it with
GST_PLUGIN_PATH=build/gst GI_TYPELIB_PATH=build/gst LD_LIBRARY_PATH=build/gst.
"""
import argparse
import sys

import gi

gi.require_version("Gst", "1.0")
gi.require_version("GstSwarmtrack", "1.0")
from gi.repository import Gst, GstSwarmtrack  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--input", help="a video file (default: videotestsrc pattern=ball)")
    ap.add_argument("--roi", default="130,90,60,60", help="target on the first frame")
    ap.add_argument("--tracker", default="ragdolltrack")
    ap.add_argument("--frames", type=int, help="frames to track (default: 120 of the ball, "
                    "all of an input)")
    ap.add_argument("--plot", help="PNG of the centre's path and the last particles")
    a = ap.parse_args()

    Gst.init(None)
    if a.input:
        src = f'filesrc location="{a.input}" ! decodebin ! videoconvert'
        if a.frames:
            src += f" ! identity eos-after={a.frames}"
    else:
        src = (f"videotestsrc pattern=ball num-buffers={a.frames or 120} ! "
               "video/x-raw,width=320,height=240,framerate=30/1")
    pipeline = Gst.parse_launch(f"{src} ! {a.tracker} name=tracker roi={a.roi} draw=0 ! "
                                "videoconvert ! videoscale ! video/x-raw,width=640,height=480 ! "
                                "fakesink name=sink")
    path, last = [], []

    def on_buffer(pad, info):
        buf = info.get_buffer()
        # Every track on the buffer, whatever its id (ids grow: each target set, each
        # detection that starts a track takes the next one). Each is the track's particle
        # meta: its id (the id of its ROI meta), its box, its estimate (confidence, lost...)
        # and its particles.
        for meta in GstSwarmtrack.buffer_get_swarmtrack_tracks(buf):
            e = meta.estimate
            particles = [meta.get_particle(i) for i in range(meta.n_particles)]
            print(f"pts={buf.pts} track={meta.track_id} "
                  f"box={meta.x:.0f},{meta.y:.0f},{meta.width:.0f},{meta.height:.0f} "
                  f"centre={e.centre_x:.1f},{e.centre_y:.1f} confidence={e.confidence:.3f} "
                  f"lost={bool(e.lost)} particles={len(particles)}", flush=True)
            path.append((e.centre_x, e.centre_y))
            last[:] = [(p.x, p.y, p.weight) for p in particles]
        return Gst.PadProbeReturn.OK

    # Downstream of videoconvert and videoscale: the metas arrive rescaled to 640x480.
    pipeline.get_by_name("sink").get_static_pad("sink").add_probe(Gst.PadProbeType.BUFFER,
                                                                  on_buffer)
    pipeline.set_state(Gst.State.PLAYING)
    bus = pipeline.get_bus()
    while True:  # the element's warnings (a refused roi, a setting too slow) are for the user
        msg = bus.timed_pop_filtered(Gst.CLOCK_TIME_NONE, Gst.MessageType.EOS |
                                     Gst.MessageType.ERROR | Gst.MessageType.WARNING)
        if msg.type != Gst.MessageType.WARNING:
            break
        print(f"warning: {msg.parse_warning()[0].message}", file=sys.stderr)
    pipeline.set_state(Gst.State.NULL)
    if msg.type == Gst.MessageType.ERROR:
        print(msg.parse_error()[0].message, file=sys.stderr)
        return 1
    if a.plot and path:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        ax.plot([p[0] for p in path], [p[1] for p in path], "-", color="orange", label="centre")
        ax.scatter([p[0] for p in last], [p[1] for p in last], c=[p[2] for p in last], s=8,
                   cmap="RdYlGn", vmin=0, vmax=1, label="last particles (weight)")
        ax.set_xlim(0, 640), ax.set_ylim(480, 0), ax.set_aspect("equal"), ax.legend()
        fig.savefig(a.plot, dpi=80)
    return 0 if path else 1


if __name__ == "__main__":
    sys.exit(main())
