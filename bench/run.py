#!/usr/bin/python3
"""The performance benchmark: writes docs/PERFORMANCE.md and its plots.

Usage: bench/run.py [--datasets DIR] [--repeat N] [--quick]. Every configuration runs in its own
process (bench/swarmtrack-bench or tools/swarmtrack-evaluate), `--repeat` times, interleaved with
the anchors (identity, cvtracker MOSSE/KCF/CSRT) so that the machine's load hits them alike;
costs are reported as ratios to the anchors, with the spread over repeats and peak memory.
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")
ENV = dict(os.environ, GST_PLUGIN_PATH=os.path.join(BUILD, "gst"))
ANCHORS = ["identity", "cvtracker algorithm=MOSSE", "cvtracker algorithm=KCF", "cvtracker algorithm=CSRT"]
OURS = ["swarmtrack", "ragdolltrack"]


def run(cmd):
    """Runs cmd, returns (stdout, peak RSS in MiB of that process)."""
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=ENV, text=True)
    out = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    if status != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed")
    return out, usage.ru_maxrss / 1024.0


def bench(tracker, width=640, height=480, target=64, frames=120, threads=0, targets=1, away=-1,
          detect_every=0):
    out, rss = run([os.path.join(BUILD, "bench", "swarmtrack-bench"), "-t", tracker, "-w", str(width),
                    "-h", str(height), "-s", str(target), "-n", str(frames), "-j", str(threads),
                    "-k", str(targets), "-a", str(away), "-d", str(detect_every)])
    r = json.loads(out.strip().splitlines()[-1])
    r["rss_mib"] = rss
    return r


def summarised(runs):
    ms = sorted(r["median_ms"] for r in runs)
    return {"ms": statistics.median(ms), "min": ms[0], "max": ms[-1],
            "rss": max(r["rss_mib"] for r in runs)}


def interleaved(jobs, n):
    """Runs every job of {key: fn} once per round, n rounds, so that a burst of load on this
    shared machine hits one round of every configuration instead of all repeats of one."""
    runs = {k: [] for k in jobs}
    for _ in range(n):
        for k, fn in jobs.items():
            runs[k].append(fn())
    return {k: summarised(v) for k, v in runs.items()}


def spread(x):
    return f'{x["ms"]:.3f} ({x["min"]:.3f}–{x["max"]:.3f})'


def extremes(w, repeat):
    """Settings at their extremes (issue 39): a whole-frame box on 4000x3000 frames, tracked
    at its working scale, against a 200x200 one; and the dearest settings in range, beside the
    cost the elements expect of them when they warn (gst/gstragdolltrack.cpp, gstswarmtrack.cpp)."""
    w("## Settings at their extremes\n")
    w("A box larger than 200×200 pixels is tracked on the frame scaled down to that area "
      "(include/swarmtrack/working_scale.h), converted straight to that scale. 4000×3000 I420 frames:\n")
    jobs = {}
    for t in ["identity"] + OURS:
        for side in (200, 2900):
            if t == "identity" and side == 2900:
                continue
            jobs[(t, side)] = lambda t=t, side=side: bench(t, 4000, 3000, target=side, frames=30)
    big = interleaved(jobs, repeat)
    w("| element | 200×200 box ms/frame | 2900×2900 box ms/frame | ratio | peak MiB (2900) | over identity |")
    w("|---|---|---|---|---|---|")
    for t in OURS:
        small, whole = big[(t, 200)], big[(t, 2900)]
        w(f"| {t} | {spread(small)} | {spread(whole)} | {whole['ms'] / small['ms']:.2f} | "
          f"{whole['rss']:.0f} | {whole['rss'] - big[('identity', 200)]['rss']:.0f} |")
    w("")
    w("Settings in range that cost more than a frame lasts at 30 fps warn with the cost "
      "expected by each element's model (320×240, 64×64 target):\n")
    lines = ["ragdolltrack", "ragdolltrack search-factor=9", "ragdolltrack template-size=31 search-factor=5",
             "ragdolltrack template-size=63", "ragdolltrack template-size=63 search-factor=9",
             "swarmtrack", "swarmtrack particles=2000", "swarmtrack particles=20000",
             "swarmtrack particles=20000 window=101"]
    dear = interleaved({l: (lambda l=l: bench(l, 320, 240, target=64, frames=25)) for l in lines}, repeat)
    w("| element line | ms/frame | peak MiB |")
    w("|---|---|---|")
    for l in lines:
        w(f"| {l} | {spread(dear[l])} | {dear[l]['rss']:.0f} |")
    w("")


def crowd(w, repeat):
    """Many tracks on full-HD frames (issue 37): 20 targets (the moving object and background
    patches on a grid) against one, on 1920x1080 I420 frames, beside MOSSE on one."""
    w("## 20 tracks on 1920×1080 frames\n")
    w("96×96 boxes: the moving object and 19 background patches on a grid, I420, given as `roi` or "
      "by a detector (their boxes). The elements step their tracks in parallel on both cores:\n")
    jobs = {(t, k, d): (lambda t=t, k=k, d=d: bench(t, 1920, 1080, target=96, frames=110,
                                                    targets=k, detect_every=d))
            for t in OURS for k, d in ((1, 0), (20, 0), (20, 1), (20, 5))}
    jobs[("cvtracker algorithm=MOSSE", 1, 0)] = lambda: bench("cvtracker algorithm=MOSSE", 1920,
                                                             1080, target=96, frames=110)
    runs = interleaved(jobs, repeat)
    mosse = runs[("cvtracker algorithm=MOSSE", 1, 0)]
    w("| element | targets from | 1 track ms/frame | 20 tracks ms/frame | per track (20) | "
      "frames/s (20) | 20 tracks / MOSSE on 1 |")
    w("|---|---|---|---|---|---|---|")
    for t in OURS:
        one = runs[(t, 1, 0)]
        for d, how in ((0, "roi"), (1, "a detector on every frame"), (5, "a detector every 5th frame")):
            many = runs[(t, 20, d)]
            w(f"| {t} | {how} | {spread(one) if d == 0 else ''} | {spread(many)} | "
              f"{many['ms'] / 20:.3f} | {1000 / many['ms']:.0f} | {many['ms'] / mosse['ms']:.1f} |")
    w(f"\nMOSSE (cvtracker, one track): {spread(mosse)} ms/frame. With a detector (`roi-from=det`, "
      "`detection-interval`, the 20 boxes as upstream ROI meta on its frames: "
      "`swarmtrack-bench --detect-every K`) every matched detection restarts its track "
      "(`correction=always`), which costs more than following it; the frames between "
      "detector runs cost what tracking does.\n")


def replace_section(path, head, part, before="## Parallel matching"):
    """Puts `part` (lines) in place of the section headed `head` of the markdown at `path`."""
    text = open(path).read()
    if head in text:
        start = text.index(head)
        end = text.find("\n## ", start + len(head))
        text = text[:start] + text[end + 1:] if end >= 0 else text[:start]
    at = text.find(before)
    new = "\n".join(part) + "\n"
    text = text[:at] + new + text[at:] if at >= 0 else text + new
    open(path, "w").write(text)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--datasets", default=os.path.join(ROOT, "..", "shared", "datasets"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--quick", action="store_true", help="fewer points, for a smoke run")
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--extremes-only", action="store_true",
                    help="only the extremes' section, replaced in the PERFORMANCE.md there is")
    ap.add_argument("--crowd-only", action="store_true",
                    help="only the section of 20 tracks on 1920x1080, replaced likewise")
    a = ap.parse_args()
    if a.extremes_only or a.crowd_only:
        part = []
        if a.extremes_only:
            extremes(part.append, a.repeat)
            replace_section(os.path.join(a.out, "PERFORMANCE.md"), "## Settings at their extremes", part)
        if a.crowd_only:
            part = []
            crowd(part.append, a.repeat)
            replace_section(os.path.join(a.out, "PERFORMANCE.md"), "## 20 tracks on 1920", part)
        print(f"wrote the section(s) into {os.path.join(a.out, 'PERFORMANCE.md')}")
        return
    plots = os.path.join(a.out, "performance")
    os.makedirs(plots, exist_ok=True)
    md = []
    w = md.append
    w("# Performance\n")
    w(f"Made by `scripts/bench` (`bench/run.py --repeat {a.repeat}`) on this machine "
      f"({platform.machine()}, {os.cpu_count()} cores, shared). Cost is the time spent inside the "
      "element per frame (pad probes around it), so decoding and producing frames are left out. "
      "Each number is the median over frames of one run; runs are repeated and interleaved with the "
      "anchors, and the table gives the median of the runs with their range. Ratios to the anchors "
      "measured in the same run are what carries over to other machines. Peak memory is the whole "
      "process's (GStreamer, OpenCV and the pipeline included).\n")

    # 1. The dataset sequences, default settings.
    if os.path.isdir(a.datasets):
        cmd = [os.path.join(BUILD, "tools", "swarmtrack-evaluate"), "-d", a.datasets, "--repeat", str(a.repeat),
               "--json", "/tmp/swarmtrack-bench-datasets.json"]
        for t in OURS + ANCHORS:
            cmd += ["-t", t]
        if a.quick:
            cmd += ["-s", "Crossing,Girl"]
        run(cmd)
        r = json.load(open("/tmp/swarmtrack-bench-datasets.json"))
        labels = [c["label"] for c in r["configs"]]
        per = {l: [x["ms_per_frame"] for x in r["results"] if labels[x["config"]] == l] for l in labels}
        mean = {l: statistics.mean(v) for l, v in per.items() if v}
        w("## Dataset sequences (default settings)\n")
        w(f"Mean over {len(r['sequences'])} sequences of the per-sequence cost (median of {a.repeat} runs).\n")
        w("| tracker | ms/frame | / MOSSE | / KCF | / CSRT |")
        w("|---|---|---|---|---|")
        for l in labels:
            w(f"| {l} | {mean[l]:.3f} | {mean[l] / mean[ANCHORS[1]]:.2f} | {mean[l] / mean[ANCHORS[2]]:.2f} | "
              f"{mean[l] / mean[ANCHORS[3]]:.3f} |")
        w("")
        w("| sequence | " + " | ".join(labels) + " |")
        w("|---|" + "---|" * len(labels))
        for s, seq in enumerate(r["sequences"]):
            row = []
            for l in labels:
                v = [x["ms_per_frame"] for x in r["results"] if x["sequence"] == s and labels[x["config"]] == l]
                row.append(f"{v[0]:.3f}" if v else "–")
            w(f"| {seq['name']} | " + " | ".join(row) + " |")
        w("")
        dataset_ratio = {"swarm_mosse": mean["swarmtrack"] / mean[ANCHORS[1]],
                         "ragdoll_kcf": mean["ragdolltrack"] / mean[ANCHORS[2]]}
    else:
        w(f"## Dataset sequences\n\nNot measured: {a.datasets} is not there.\n")
        dataset_ratio = None

    # 2. Frame size, same target.
    sizes = [(320, 240), (640, 480), (1280, 720), (1920, 1080), (3840, 2160)]
    if a.quick:
        sizes = [(640, 480), (3840, 2160)]
    res = interleaved({(t, wd): (lambda t=t, wd=wd, ht=ht: bench(t, wd, ht, frames=80 if wd > 2000 else 120))
                       for wd, ht in sizes for t in OURS + ANCHORS}, a.repeat)
    w("## Frame size (64×64 target, I420 frames)\n")
    w("| tracker | " + " | ".join(f"{wd}×{ht}" for wd, ht in sizes) + " | 4K / 640×480 | peak MiB at 4K |")
    w("|---|" + "---|" * (len(sizes) + 2))
    for t in OURS + ANCHORS:
        ratio = res[(t, 3840)]["ms"] / res[(t, 640)]["ms"] if res[(t, 640)]["ms"] > 0 else float("nan")
        w(f"| {t} | " + " | ".join(spread(res[(t, wd)]) for wd, _ in sizes) +
          f" | {ratio:.2f} | {res[(t, 3840)]['rss']:.0f} |")
    w("")
    plt.figure(figsize=(7, 4.5))
    for t in OURS + ANCHORS[1:]:
        plt.plot([wd * ht / 1e6 for wd, ht in sizes], [res[(t, wd)]["ms"] for wd, _ in sizes], "o-", label=t)
    plt.xscale("log"), plt.yscale("log"), plt.xlabel("megapixels per frame"), plt.ylabel("ms per frame")
    plt.title("Cost against frame size, same 64×64 target"), plt.grid(alpha=0.3), plt.legend(fontsize=8)
    plt.tight_layout(), plt.savefig(os.path.join(plots, "resolution.png"), dpi=90), plt.close()
    w("![cost against frame size](performance/resolution.png)\n")

    # 3. Particle counts (640x480, 240x240 target so the ragdoll grids reach 400).
    swarm_n = [50, 150, 500, 1500, 5000] if not a.quick else [50, 500]
    rag_n = [10, 25, 50, 100, 200, 400] if not a.quick else [10, 100]
    sw = interleaved({n: (lambda n=n: bench(f"swarmtrack particles={n}", target=240)) for n in swarm_n},
                     a.repeat)
    rg = interleaved({n: (lambda n=n: bench(f"ragdolltrack layout=delaunay-grid particle-size=0.05 "
                                            f"max-particles={n}", target=240)) for n in rag_n}, a.repeat)
    w("## Particle count (640×480, 240×240 target)\n")
    w("| swarmtrack particles | " + " | ".join(map(str, swarm_n)) + " |")
    w("|---|" + "---|" * len(swarm_n))
    w("| ms/frame | " + " | ".join(spread(sw[n]) for n in swarm_n) + " |")
    w("| µs per particle | " + " | ".join(f"{1000 * sw[n]['ms'] / n:.2f}" for n in swarm_n) + " |")
    w("")
    w("| ragdolltrack particles (delaunay grid) | " + " | ".join(map(str, rag_n)) + " |")
    w("|---|" + "---|" * len(rag_n))
    w("| ms/frame | " + " | ".join(spread(rg[n]) for n in rag_n) + " |")
    w("| µs per particle | " + " | ".join(f"{1000 * rg[n]['ms'] / n:.2f}" for n in rag_n) + " |")
    w("")
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(swarm_n, [sw[n]["ms"] for n in swarm_n], "o-"), ax[0].set_title("swarmtrack")
    ax[1].plot(rag_n, [rg[n]["ms"] for n in rag_n], "o-"), ax[1].set_title("ragdolltrack (delaunay grid)")
    for x in ax:
        x.set_xscale("log"), x.set_yscale("log"), x.set_xlabel("particles"), x.set_ylabel("ms per frame"), x.grid(alpha=0.3)
    plt.tight_layout(), plt.savefig(os.path.join(plots, "particles.png"), dpi=90), plt.close()
    w("![cost against particles](performance/particles.png)\n")

    # 3b. Targets: one element tracking several (cvtracker follows one box per element).
    target_n = [1, 4, 16] if a.quick else [1, 2, 4, 8, 16]
    jobs = {(t, n): (lambda t=t, n=n: bench(t, targets=n)) for t in OURS for n in target_n}
    jobs["mosse"] = lambda: bench("cvtracker algorithm=MOSSE")
    tg = interleaved(jobs, a.repeat)
    mosse1 = tg["mosse"]
    w("## Targets per element (640×480, 64×64 boxes: the moving object and background patches)\n")
    w("| tracker | " + " | ".join(f"{n} target{'s' if n > 1 else ''}" for n in target_n) + " |")
    w("|---|" + "---|" * len(target_n))
    for t in OURS:
        w(f"| {t} ms/frame | " + " | ".join(spread(tg[(t, n)]) for n in target_n) + " |")
        w(f"| {t} ms per target | " + " | ".join(f"{tg[(t, n)]['ms'] / n:.3f}" for n in target_n) + " |")
    w(f"| cvtracker MOSSE, one element per target | " +
      " | ".join(f"{mosse1['ms'] * n:.3f}" for n in target_n) + " |")
    w("")
    fig, ax = plt.subplots(figsize=(5, 3.5))
    for t in OURS:
        ax.plot(target_n, [tg[(t, n)]["ms"] for n in target_n], "o-", label=t)
    ax.plot(target_n, [mosse1["ms"] * n for n in target_n], "--", label="MOSSE × targets")
    ax.set_xscale("log"), ax.set_yscale("log"), ax.set_xlabel("targets"), ax.set_ylabel("ms per frame")
    ax.grid(alpha=0.3), ax.legend()
    plt.tight_layout(), plt.savefig(os.path.join(plots, "targets.png"), dpi=90), plt.close()
    w("![cost against targets](performance/targets.png)\n")

    # 3c. Memory: many targets on large frames (each track's maps are sized to its swarm's
    # region and to the features it uses, not to the frame).
    every = ("swarmtrack scent=colour+gradient+lbp+laplacian "
             "intensity=gradient+motion+salient+pheromone")
    mem = {t: bench(t, width=3840, height=2160, frames=40, targets=16 if t != "identity" else 1)
           for t in ("identity", "swarmtrack", every, "ragdolltrack")}
    w("## Memory: 16 targets on 3840×2160 frames (peak resident MiB of the whole process)\n")
    w("| element | peak MiB | over identity (one 4K passthrough) |")
    w("|---|---|---|")
    for t, r in mem.items():
        w(f"| {t} | {r['rss_mib']:.0f} | {r['rss_mib'] - mem['identity']['rss_mib']:.0f} |")
    w("")

    # 3d. A lost track: the object leaves for good at frame 10; frames from 30 on are timed,
    # while the track is lost and (by default) searches the frame for it.
    lost_sizes = [(640, 480), (3840, 2160)]
    jobs = {}
    for t in OURS:
        for wd, ht in lost_sizes:
            n = 80 if wd > 2000 else 120
            jobs[(t, wd, "tracked")] = lambda t=t, wd=wd, ht=ht, n=n: bench(t, wd, ht, frames=n)
            jobs[(t, wd, "lost")] = lambda t=t, wd=wd, ht=ht, n=n: bench(t, wd, ht, frames=n, away=10)
            jobs[(t, wd, "off")] = lambda t=t, wd=wd, ht=ht, n=n: bench(
                t + " reacquire=false", wd, ht, frames=n, away=10)
    lost = interleaved(jobs, a.repeat)
    w("## A lost track (64×64 target that leaves for good; re-acquisition searching)\n")
    w("| tracker | frame | tracked | lost, searching | lost, reacquire=false | searching / tracked |")
    w("|---|---|---|---|---|---|")
    for t in OURS:
        for wd, ht in lost_sizes:
            tr, lo, off = (lost[(t, wd, k)] for k in ("tracked", "lost", "off"))
            w(f"| {t} | {wd}×{ht} | {spread(tr)} | {spread(lo)} | {spread(off)} | "
              f"{lo['ms'] / tr['ms']:.2f} |")
    w("")

    # 3e. Settings at their extremes; many tracks on full-HD frames.
    extremes(w, a.repeat)
    crowd(w, a.repeat)

    # 4. Threads.
    line = "ragdolltrack layout=delaunay-grid particle-size=0.05 max-particles=200"
    threads = interleaved({j: (lambda j=j: bench(line, target=240, threads=j)) for j in (1, 2)}, a.repeat)
    one, two = threads[1], threads[2]
    w("## Parallel matching (ragdolltrack, 200 particles)\n")
    w(f"1 thread {spread(one)} ms/frame, 2 threads {spread(two)} ms/frame: "
      f"**{one['ms'] / two['ms']:.2f}×** faster on two cores.\n")

    # 5. Targets.
    w("## Targets of the performance issue\n")
    w("| target | measured | met |")
    w("|---|---|---|")
    if dataset_ratio:
        w(f"| swarmtrack ≤ MOSSE on the dataset sequences | {dataset_ratio['swarm_mosse']:.2f} × MOSSE | "
          f"{'yes' if dataset_ratio['swarm_mosse'] <= 1 else 'no'} |")
        w(f"| ragdolltrack ≤ ½ KCF on the dataset sequences | {dataset_ratio['ragdoll_kcf']:.2f} × KCF | "
          f"{'yes' if dataset_ratio['ragdoll_kcf'] <= 0.5 else 'no'} |")
    for t in OURS:
        ratio = res[(t, 3840)]["ms"] / res[(t, 640)]["ms"]
        w(f"| {t}: 3840×2160 ≤ 1.5 × 640×480 | {ratio:.2f} | {'yes' if ratio <= 1.5 else 'no'} |")
    for name, d in (("swarmtrack", sw), ("ragdolltrack", rg)):
        ns = sorted(d)
        per = [d[n]["ms"] / n for n in ns]
        w(f"| {name}: no faster than linear in particles | cost per particle {per[0] * 1000:.2f} µs at {ns[0]}, "
          f"{per[-1] * 1000:.2f} µs at {ns[-1]} | {'yes' if per[-1] <= per[0] * 1.2 else 'no'} |")
    for t in OURS:
        per = [tg[(t, n)]["ms"] / n for n in target_n]
        w(f"| {t}: no faster than linear in targets | {per[0]:.3f} ms per target at 1, {per[-1]:.3f} at "
          f"{target_n[-1]} | {'yes' if per[-1] <= per[0] * 1.2 else 'no'} |")
    w(f"| ragdolltrack, 200 particles: ≥ 1.6× faster on two cores | {one['ms'] / two['ms']:.2f}× | "
      f"{'yes' if one['ms'] / two['ms'] >= 1.6 else 'no'} |")
    for what, binary, filt in (
            ("no heap allocation per frame in the cores (malloc counted: tests/test_allocations.cpp)",
             "test_allocations", "*"),
            ("no buffer copy in the elements with draw empty (tests/test_element.cpp)",
             "test_element", "*NoCopyWhenNothingIsDrawn*")):
        path = os.path.join(BUILD, "tests", binary)
        if os.path.exists(path):
            p = subprocess.run([path, f"--gtest_filter={filt}"], capture_output=True, text=True, env=ENV)
            passed = [l.split("]", 1)[1].split("(")[0].strip() for l in p.stdout.splitlines()
                      if l.startswith("[       OK ]")]
            w(f"| {what} | {'passed: ' + ', '.join(passed) if p.returncode == 0 else 'failed'} | "
              f"{'yes' if p.returncode == 0 else 'no'} |")
    w("")
    micro = os.path.join(BUILD, "bench", "swarmtrack-micro")
    if os.path.exists(micro):
        out, _ = run([micro, "--benchmark_format=json", "--benchmark_min_time=0.2"])
        b = json.loads(out)
        w("## Microbenchmarks of the core's hot paths (Google Benchmark)\n")
        w("| benchmark | what | time | CPU |")
        w("|---|---|---|---|")
        for x in b["benchmarks"]:
            w(f"| {x['name']} | {x.get('label', '')} | {x['real_time']:.1f} {x['time_unit']} | "
              f"{x['cpu_time']:.1f} {x['time_unit']} |")
        w("")
    open(os.path.join(a.out, "PERFORMANCE.md"), "w").write("\n".join(md) + "\n")
    print(f"wrote {os.path.join(a.out, 'PERFORMANCE.md')}")


if __name__ == "__main__":
    main()
