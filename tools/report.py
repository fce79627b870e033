#!/usr/bin/python3
"""Writes docs/RESULTS.md and its plots from the JSON of swarmtrack-evaluate.

Usage: tools/report.py RESULTS.json [OUT_DIR=docs [ROBUSTNESS.json [GRAY.json [STARTS10.json
[TRUST.json [MOT.json [MOT5.json [RGB.json [RGB_GRAY.json [RGB_STARTS10.json]]]]]]]]]]: all
but the last three fed I420, those three RGB. Every number in the report
comes from the JSON files (the second one from `--starts 3`), so `scripts/report` (evaluation +
this) reproduces all of it.
"""
import json
import os
import platform
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

THESIS_LIKE = ["Coke", "hand", "Crossing", "Skiing", "Girl"]  # stand-ins for the thesis' five


def load(path):
    r = json.load(open(path))
    seqs = [s["name"] for s in r["sequences"]]
    order = [s for s in THESIS_LIKE if s in seqs] + [s for s in seqs if s not in THESIS_LIKE]
    cell = {(r["sequences"][x["sequence"]]["name"], x["config"]): x for x in r["results"]}
    return r, order, cell


def mean(values):
    values = list(values)
    return sum(values) / len(values) if values else float("nan")


def summary(r, order, cell):
    rows = []
    for c, cfg in enumerate(r["configs"]):
        xs = [cell[(s, c)] for s in order if (s, c) in cell]
        if not xs:
            continue
        rows.append({
            "config": c, "group": cfg["group"], "label": cfg["label"], "tracker": cfg["tracker"],
            "auc": mean(x["auc"] for x in xs), "p20": mean(x["precision20"] for x in xs),
            "iou": mean(x["mean_iou"] for x in xs), "eps_s": mean(x["median_eps_s"] for x in xs),
            "eps_a": mean(x["median_eps_a"] for x in xs), "lost": mean(x["lost_fraction"] for x in xs),
            "ms": mean(x["ms_per_frame"] for x in xs), "n": len(xs)})
    return rows


def by_label(rows, label):
    return next((x for x in rows if x["label"] == label), None)


def success_curve(ious):
    return [sum(v > t / 20 for v in ious) / len(ious) for t in range(21)] if ious else [0] * 21


def precision_curve(errors):
    return [sum(e <= p for e in errors) / len(errors) for p in range(51)] if errors else [0] * 51


def plot_curves(r, order, cell, rows, path_success, path_precision):
    best = {}
    for x in rows:  # the best of each group, by mean AUC
        if x["group"] not in best or x["auc"] > best[x["group"]]["auc"]:
            best[x["group"]] = x
    shown = sorted(best.values(), key=lambda x: -x["auc"])
    for kind, path in (("success", path_success), ("precision", path_precision)):
        plt.figure(figsize=(7, 5))
        for x in shown:
            curves = []
            for s in order:
                if (s, x["config"]) not in cell:
                    continue
                v = cell[(s, x["config"])]
                curves.append(success_curve(v["iou"]) if kind == "success" else precision_curve(v["error"]))
            m = [mean(col) for col in zip(*curves)]
            xs = [t / 20 for t in range(21)] if kind == "success" else list(range(51))
            score = x["auc"] if kind == "success" else x["p20"]
            plt.plot(xs, m, label=f'{x["label"]} [{score:.3f}] ({x["group"]})')
        if kind == "success":
            plt.xlabel("IoU threshold"), plt.ylabel("success rate"), plt.title("Success plot (mean over sequences), AUC in brackets")
        else:
            plt.xlabel("centre error threshold (px)"), plt.ylabel("precision"), plt.title("Precision plot (mean over sequences), P@20 in brackets")
            plt.axvline(20, color="grey", lw=0.5)
        plt.grid(alpha=0.3), plt.legend(fontsize=7), plt.tight_layout()
        plt.savefig(path, dpi=90), plt.close()


def boxplot(cell, seq, configs, field, title, path):
    data, labels = [], []
    for c, label in configs:
        if (seq, c) in cell:
            data.append([min(v, 10.0) for v in cell[(seq, c)][field]])  # cut at 10 to stay readable
            labels.append(label)
    if not data:
        return False
    plt.figure(figsize=(max(5, 0.8 * len(data)), 4))
    plt.boxplot(data, labels=labels, showfliers=True, flierprops={"markersize": 2})
    plt.axhline(1.0, color="grey", lw=0.5)
    plt.ylabel(("ε(S)" if field == "eps_s" else "ε(A)") + " (cut at 10)")
    plt.title(title, fontsize=9)
    plt.xticks(rotation=30, ha="right", fontsize=7)
    plt.tight_layout()
    plt.savefig(path, dpi=80)
    plt.close()
    return True


def seed_margin(rows):
    """The range of the default swarm's mean AUC over seeds: below it, a difference is noise."""
    aucs = [x["auc"] for x in rows if x["label"] == "swarmtrack (default)" or x["group"] == "seeds"]
    return (max(aucs) - min(aucs), len(aucs)) if len(aucs) > 1 else (0.0, len(aucs))


def verdicts(rows, margin):
    """The thesis' conclusions, each checked against the mean AUC measured here: a claim holds
    or fails only by more than `margin` (the seed-to-seed range), otherwise it is undecided."""
    g = lambda label: by_label(rows, label)
    out = []

    def claim(text, labels, holds):
        if all(g(x) for x in labels):
            vals = ", ".join(f'{x} {g(x)["auc"]:.3f}' for x in labels)
            aucs = [g(x)["auc"] for x in labels]
            if max(aucs) - min(aucs) <= margin:
                verdict = "within noise"
            else:
                verdict = "holds" if holds() else "does not hold"
            out.append((text, vals, verdict))

    claim("6.1.1: gradient intensities pull the swarm off the object (S2 below S1)",
          ["S1 colour", "S2 colour, gradient"], lambda: g("S2 colour, gradient")["auc"] < g("S1 colour")["auc"])
    claim("6.1.1: inverted gradients keep it on (S3 at least S1)",
          ["S1 colour", "S3 colour, inverted gradient"], lambda: g("S3 colour, inverted gradient")["auc"] >= g("S1 colour")["auc"])
    claim("6.1.1: KLT points as intensity hurt (S4 below S1)",
          ["S1 colour", "S4 colour, KLT points"], lambda: g("S4 colour, KLT points")["auc"] < g("S1 colour")["auc"])
    claim("6.1.1: flocking matters (S6, no flocking, below S5)",
          ["S5 colour, inv. gradient+motion+KLT", "S6 as S5, no flocking"],
          lambda: g("S6 as S5, no flocking")["auc"] < g("S5 colour, inv. gradient+motion+KLT")["auc"])
    for w in ["W2 colour+LBP", "W3 colour+gradient", "W4 colour+Laplacian", "W5 colour+LBP+gradient"]:
        claim(f"6.1.2: richer scents track better ({w.split()[0]} above W1)", ["W1 colour", w],
              lambda w=w: g(w)["auc"] > g("W1 colour")["auc"])
    claim("6.6: noise-wave weights beat static ones (W1 above S1)", ["S1 colour", "W1 colour"],
          lambda: g("W1 colour")["auc"] > g("S1 colour")["auc"])
    for layout in ["SGRID", "RGRID"]:
        claim(f"6.4: grids with full updating fold ({layout} full below {layout} canonic)",
              [f"{layout} full", f"{layout} canonic"], lambda l=layout: g(f"{l} full")["auc"] < g(f"{l} canonic")["auc"])
    for layout in ["SGRID", "RGRID", "KLT", "SALIENT"]:
        claim(f"6.6: updating is needed ({layout} none below {layout} canonic)",
              [f"{layout} none", f"{layout} canonic"], lambda l=layout: g(f"{l} none")["auc"] < g(f"{l} canonic")["auc"])
    claim("6.6: scale salient layouts strengthen tracking (SALIENT canonic best layout)",
          ["SGRID canonic", "RGRID canonic", "KLT canonic", "SALIENT canonic"],
          lambda: g("SALIENT canonic")["auc"] >= max(g(f"{l} canonic")["auc"] for l in ["SGRID", "RGRID", "KLT"]))
    claim("6.5: the ragdoll beats its own particle alone (SALIENT canonic above OpenTracking)",
          ["SALIENT canonic", "OpenTracking"], lambda: g("SALIENT canonic")["auc"] > g("OpenTracking")["auc"])
    claim("6.5: the swarm beats CamShift, the other colour tracker (W1 above CamShift)",
          ["W1 colour", "CamShift"], lambda: g("W1 colour")["auc"] > g("CamShift")["auc"])
    return out


def targets(w, rows, margin):
    """Issue 8's targets for the defaults, from the one-pass means."""
    g = lambda label: by_label(rows, label)
    swarm, rag = g("swarmtrack (default)"), g("ragdolltrack (default)")
    need = [swarm, rag, g("MOSSE"), g("KCF"), g("CamShift"), g("Boosting"), g("MIL"), g("CSRT")]
    if not all(need):
        return
    _, _, mosse, kcf, camshift, boosting, mil, csrt = need
    w("## The defaults against the trackers people use (issue 8)\n")
    w(f"One-pass means over the sequences, this run; a swarm's runs differ by up to {margin:.3f} "
      "between seeds (group `seeds`).\n")
    w("| target | measured | met |")
    w("|---|---|---|")
    yes = lambda b: "yes" if b else "**no**"
    for other in (mosse, kcf, camshift):
        w(f'| swarmtrack above {other["label"]} | {swarm["auc"]:.3f} vs {other["auc"]:.3f} | '
          f'{yes(swarm["auc"] > other["auc"])} |')
    w(f'| swarmtrack at MOSSE\'s cost or less | {swarm["ms"]:.3f} vs {mosse["ms"]:.3f} ms/frame '
      f'({swarm["ms"] / mosse["ms"]:.2f}x) | {yes(swarm["ms"] <= mosse["ms"])} |')
    for other in (boosting, mil):
        close = abs(rag["auc"] - other["auc"]) <= margin
        w(f'| ragdolltrack above {other["label"]} | {rag["auc"]:.3f} vs {other["auc"]:.3f} | '
          f'{yes(rag["auc"] > other["auc"])}{" (within the seed margin)" if close else ""} |')
    w(f'| ragdolltrack closing on CSRT | {rag["auc"]:.3f} vs {csrt["auc"]:.3f} | – |')
    w(f'| ragdolltrack at a tenth of CSRT\'s cost or less | {rag["ms"]:.3f} vs {csrt["ms"]:.3f} '
      f'ms/frame ({rag["ms"] / csrt["ms"]:.3f}x) | {yes(rag["ms"] <= csrt["ms"] / 10)} |')
    w("")


def robustness(w, path, margin):
    """Temporal robustness: means and per-sequence AUC over three starts per sequence."""
    r = json.load(open(path))
    per = {}
    for x in r["results"]:
        name = r["sequences"][x["sequence"]]["name"].split("@")[0]
        per.setdefault((x["config"], name), []).append(x)
    seqs = [s for s in THESIS_LIKE if any(k[1] == s for k in per)]
    seqs += sorted({k[1] for k in per} - set(seqs))
    w("## Temporal robustness: three starts per sequence\n")
    w("One start decides a whole sequence: a tracker that loses the object early scores near 0 "
      "there, one that survives that moment may score 0.6, and which happens can turn on one "
      "grey level. So the defaults were chosen on runs from frames 1, N/3 and 2N/3 of every "
      "sequence (`swarmtrack-evaluate --starts 3`, OTB's TRE): 36 runs per tracker. AUC below is "
      "the mean over a sequence's three runs.\n")
    w("| group | configuration | AUC | P@20 | mean IoU | ms/frame |")
    w("|---|---|---|---|---|---|")
    for c, cfg in enumerate(r["configs"]):
        xs = [x for (k, s), v in per.items() if k == c for x in v]
        if xs:
            w(f'| {cfg["group"]} | {cfg["label"]} | {mean(x["auc"] for x in xs):.3f} | '
              f'{mean(x["precision20"] for x in xs):.3f} | {mean(x["mean_iou"] for x in xs):.3f} | '
              f'{mean(x["ms_per_frame"] for x in xs):.2f} |')
    w("\n| configuration | " + " | ".join(seqs) + " |")
    w("|---|" + "---|" * len(seqs))
    auc = lambda c, s: mean(x["auc"] for x in per.get((c, s), [])) if (c, s) in per else None
    for c, cfg in enumerate(r["configs"]):
        w(f'| {cfg["label"]} | ' + " | ".join(f"{auc(c, s):.3f}" if auc(c, s) is not None else "–"
                                         for s in seqs) + " |")
    labels = [cfg["label"] for cfg in r["configs"]]
    for default, thesis in (("swarmtrack (default)", "W1 colour (thesis swarm)"),
                            ("ragdolltrack (default)", "SALIENT canonic (thesis ragdoll)")):
        if default in labels and thesis in labels:
            d, t = labels.index(default), labels.index(thesis)
            worse = [f"{s} ({auc(d, s):.3f} vs {auc(t, s):.3f})" for s in THESIS_LIKE
                     if auc(d, s) is not None and auc(d, s) < auc(t, s) - margin]
            w(f"\n- {default} against {thesis} on the five thesis-like sequences: " +
              ("worse by more than the seed margin on " + ", ".join(worse) if worse
               else f"nowhere worse by more than the seed margin ({margin:.3f})"))
    # Issue 8's ragdoll targets again, where one start's luck counts less.
    mean_auc = lambda c: mean(x["auc"] for (k, s), v in per.items() if k == c for x in v)
    if "ragdolltrack (default)" in labels:
        d = labels.index("ragdolltrack (default)")
        for other in ("Boosting", "MIL", "CSRT"):
            if other in labels:
                a, b = mean_auc(d), mean_auc(labels.index(other))
                verdict = ("above" if a > b + margin else "below" if a < b - margin
                           else "within the seed margin of")
                w(f"- ragdolltrack (default) {verdict} {other} over three starts: "
                  f"{a:.3f} vs {b:.3f}")
    w("")


# Issue 16's validation sequences: never used to choose a setting
# (docs/design/protocol.md#validation-set).
VALIDATION = {"David", "Jogging1", "MountainBike", "Skiing"}


# The rows of issue 16's table, by label (the chapter 6 run has every configuration).
def split_means(path):
    """{label: (AUC, AUC on the tuning sequences, AUC on the validation ones, mean IoU, ms)}
    over every run of a swarmtrack-evaluate JSON (several starts pooled)."""
    r = json.load(open(path))
    runs = {}
    for x in r["results"]:
        name = r["sequences"][x["sequence"]]["name"].split("@")[0]
        runs.setdefault(r["configs"][x["config"]]["label"], []).append((name, x))
    out = {}
    for label, xs in runs.items():
        tune = [x["auc"] for n, x in xs if n not in VALIDATION]
        val = [x["auc"] for n, x in xs if n in VALIDATION]
        out[label] = (mean(x["auc"] for _, x in xs), mean(tune) if tune else float("nan"),
                      mean(val) if val else float("nan"), mean(x["mean_iou"] for _, x in xs),
                      mean(x["ms_per_frame"] for _, x in xs))
    return out


def comparison(w, runs, labels, anchors):
    """One row per run and tracker of `labels` (in that order): AUC overall, on the tuning and
    the validation sequences, mean IoU, cost, and the cost as a ratio to each of `anchors`
    measured in the same run."""
    w("| run | tracker | AUC | tuning | validation | mean IoU | ms/frame | " +
      " | ".join(f"/ {a}" for a in anchors) + " |")
    w("|---|---|---|---|---|---|---|" + "---|" * len(anchors))
    for name, path in runs:
        if not path or not os.path.exists(path):
            continue
        m = split_means(path)
        costs = [next((v[4] for k, v in m.items() if k.endswith(a)), None) for a in anchors]
        for label in labels:
            if label not in m:
                continue
            auc, tune, val, iou, ms = m[label]
            ratios = " | ".join(f"{ms / c:.3f}" if c else "–" for c in costs)
            w(f"| {name} | {label} | {auc:.3f} | {tune:.3f} | {val:.3f} | {iou:.3f} | {ms:.3f} | {ratios} |")
    w("")


ISSUE16_ROWS = ["ragdolltrack (default)", "ragdolltrack, the filter without colours",
                "ragdoll, SSD root (the issue 8 default)", "ragdolltrack visual=ssd", "KCF", "CSRT"]


def issue16(w, runs):
    """The correlation root against CSRT and KCF: one-pass, gray, several starts."""
    w("## The ragdoll's visual process against CSRT (issue 16)\n")
    w("Means over the 12 sequences, and over the 8 tuning and the 4 validation sequences "
      f"({', '.join(sorted(VALIDATION))}: never used to choose a setting). Costs are ratios "
      "within one run. `visual=ssd` is the thesis' SSD root (issue 8's default); 'the filter "
      "without colours' (`colour-weight=0`) the correlation root placing its peak by its "
      "filter alone, without Staple's colour answer.\n")
    comparison(w, runs, ISSUE16_ROWS, ["CSRT", "KCF"])


ISSUE20_ROWS = ["swarmtrack (default)", "swarmtrack without the look hold",
                "swarmtrack, thesis' swarm (the issue 8 default)", "MOSSE",
                "KCF", "MedianFlow", "Boosting"]


def issue20(w, runs):
    """The swarm (15 particles, windows from the box, held on its first look) against itself
    without the hold, the thesis' swarm and the anchors."""
    w("## The swarm against the trackers people use (issue 20)\n")
    w("Means over the 12 sequences, and over the tuning and the validation sequences "
      f"({', '.join(sorted(VALIDATION))}). Costs are ratios within one run.\n")
    comparison(w, runs, ISSUE20_ROWS, ["MOSSE"])


def roc_auc(pos, neg):
    """P(a positive scores above a negative), ties counted half (Mann-Whitney)."""
    if not pos or not neg:
        return float("nan")
    values = sorted([(v, True) for v in pos] + [(v, False) for v in neg], key=lambda t: t[0])
    rank_sum, i = 0.0, 0
    while i < len(values):
        j = i
        while j < len(values) and values[j][0] == values[i][0]:
            j += 1
        rank_sum += (i + 1 + j) / 2 * sum(1 for k in range(i, j) if values[k][1])
        i = j
    return (rank_sum - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg))


def trust_scores(t, on_conf, off_conf):
    """Lost precision, recall, F1, on-target share flagged, confidence AUC (NaN: undefined)."""
    nan = float("nan")
    flagged = t["on_flagged"] + t["off_flagged"]
    p = t["off_flagged"] / flagged if flagged else nan
    rec = t["off_flagged"] / t["off"] if t["off"] else nan
    f1 = 2 * p * rec / (p + rec) if flagged and t["off"] and p + rec else (0.0 if t["off"] else nan)
    on_lost = t["on_flagged"] / t["on"] if t["on"] else nan
    return p, rec, f1, on_lost, roc_auc(on_conf, off_conf)


def num(v, form="{:.2f}"):
    return "–" if v != v else form.format(v)


def trust(w, path, plots):
    """Issue 17: each element's own lost flag and confidence against the truth."""
    r = json.load(open(path))
    w("## Can an application trust `lost` and `confidence`? (issue 17)\n")
    w("Each element at its defaults, one-pass. A frame is *on target* at IoU ≥ 0.5 and *off "
      "target* at IoU < 0.1 or where the target is absent; frames in between count for "
      "neither. `lost` precision: the share of frames flagged lost that are off target; recall: "
      "the share of off-target frames flagged lost; *on, lost*: the share of on-target frames "
      "flagged lost (false alarms). Confidence AUC: the probability that an on-target frame's "
      "confidence is above an off-target frame's (ROC AUC). Issue 17's targets: F1 ≥ 0.8, "
      "on, lost ≤ 5%, AUC ≥ 0.95, with frames pooled over the sequences. The "
      "`reacquire=false` rows are the elements without re-acquisition (a lost track's search "
      "of the whole frame for its first look); swarmtrack's confidence blends its first look's "
      "evidence at the box in both (README, \"What confidence and lost mean\").\n")
    w("| tracker | sequence | on | off | lost precision | lost recall | lost F1 | on, lost | confidence AUC |")
    w("|---|---|---|---|---|---|---|---|---|")
    fig, ax = plt.subplots(figsize=(6, 4))
    for c, cfg in enumerate(r["configs"]):
        xs = [(r["sequences"][x["sequence"]]["name"], x) for x in r["results"] if x["config"] == c]
        pooled = {"on": 0, "off": 0, "on_flagged": 0, "off_flagged": 0}
        on_all, off_all, pairs = [], [], []
        for name, x in xs:
            t = x["trust"]
            for k in pooled:
                pooled[k] += t[k]
            on_all += x["confidence_on"]
            off_all += x["confidence_off"]
            pairs += [(cf, iou) for cf, iou in zip(x["confidence"], x["iou"]) if cf is not None]
            p, rec, f1, on_lost, auc = trust_scores(t, x["confidence_on"], x["confidence_off"])
            w(f"| {cfg['label']} | {name} | {t['on']} | {t['off']} | {num(p)} | {num(rec)} | "
              f"{num(f1)} | {num(on_lost, '{:.1%}')} | {num(auc, '{:.3f}')} |")
        p, rec, f1, on_lost, auc = trust_scores(pooled, on_all, off_all)
        w(f"| **{cfg['label']}** | **pooled** | {pooled['on']} | {pooled['off']} | {num(p)} | "
          f"{num(rec)} | **{num(f1)}** | **{num(on_lost, '{:.1%}')}** | **{num(auc, '{:.3f}')}** |")
        bins = [[] for _ in range(10)]
        for cf, iou in pairs:
            bins[min(9, max(0, int(cf * 10)))].append(iou)
        centres = [(b + 0.5) / 10 for b in range(10) if bins[b]]
        ax.plot(centres, [mean(v) for v in bins if v], marker="o", label=cfg["label"])
    w("")
    ax.plot([0, 1], [0, 1], color="grey", linestyle=":", label="confidence = IoU")
    ax.set_xlabel("reported confidence (bins of 0.1)")
    ax.set_ylabel("mean IoU with the truth")
    ax.set_xlim(0, 1), ax.set_ylim(0, 1), ax.legend(), ax.grid(alpha=0.3)
    ax.set_title("Reliability: overlap against confidence")
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "reliability.png"), dpi=90)
    plt.close(fig)
    w("![reliability](results/reliability.png)\n")
    w("A confidence that means overlap follows the dotted line.\n")


def by_config(path):
    """{label: {run name (sequence, with @start): result}} of a swarmtrack-evaluate JSON, or {}
    when the file is missing."""
    if not path or not os.path.exists(path):
        return {}
    r = json.load(open(path))
    out = {}
    for x in r["results"]:
        label = r["configs"][x["config"]]["label"]
        out.setdefault(label, {})[r["sequences"][x["sequence"]]["name"]] = x
    return out


FORMAT_ROWS = ["swarmtrack (default)", "ragdolltrack (default)", "CSRT", "KCF", "MOSSE"]
FORMAT_ELEMENTS = ["swarmtrack (default)", "ragdolltrack (default)"]


def input_paths(w, runs, trust_paths):
    """Issue 38: every tracker fed I420 (the element converts) and RGB (videoconvert does):
    mean AUC per run, the elements' per-sequence differences, and trust on the validation
    sequences alone. `runs` is [(name, I420 JSON, RGB JSON)]; `trust_paths` (I420, RGB)."""
    loaded = [(name, by_config(a), by_config(b)) for name, a, b in runs]
    if not any(b for _, _, b in loaded):
        return
    w("## Both input paths: I420 and RGB (issue 38)\n")
    w("Every tracker fed I420, as cameras and decoders give it (the elements convert), and "
      "RGB, as many applications give it (`videoconvert` converts: `swarmtrack-evaluate "
      "--format RGB`). `cvtracker` takes RGB only: it gets the same frames through "
      "`videoconvert` in both runs, so its scores agree and only costs differ (but on gray, "
      "which the I420 run feeds as gray converted to I420 first). Mean success "
      "AUC over the runs (12 one-pass, or 120 over 10 starts); the cost ratio is to MOSSE in "
      "the same run. CSRT is not run over 10 starts fed RGB (deterministic, same frames).\n")
    w("| tracker | " + " | ".join(f"{n}, I420 | {n}, RGB" for n, _, _ in loaded) +
      " | cost / MOSSE, I420 | cost / MOSSE, RGB |")
    w("|---|" + "---|---|" * len(loaded) + "---|---|")

    def auc(runs_of, label):
        xs = runs_of.get(label, {})
        return mean(x["auc"] for x in xs.values()) if xs else float("nan")

    def cost(runs_of, label):
        mine, mosse = runs_of.get(label, {}), runs_of.get("MOSSE", {})
        if not mine or not mosse:
            return float("nan")
        return mean(x["ms_per_frame"] for x in mine.values()) / \
            mean(x["ms_per_frame"] for x in mosse.values())

    for label in FORMAT_ROWS:
        cells = []
        for _, a, b in loaded:
            cells += [num(auc(a, label), "{:.3f}"), num(auc(b, label), "{:.3f}")]
        _, a, b = loaded[0]
        w(f"| {label} | " + " | ".join(cells) +
          f" | {num(cost(a, label))} | {num(cost(b, label))} |")
    w("")

    w("Per sequence, one-pass (the issue's target for the swarm: means within 0.03, no "
      "sequence apart by more than 0.15), and over all runs of each table above:\n")
    name, a, b = loaded[0]
    w("| sequence | " + " | ".join(f"{e.split()[0]} I420 | RGB | difference" for e in FORMAT_ELEMENTS) + " |")
    w("|---|" + "---|---|---|" * len(FORMAT_ELEMENTS))
    for seq in a.get(FORMAT_ELEMENTS[0], {}):
        cells = []
        for e in FORMAT_ELEMENTS:
            x, y = a.get(e, {}).get(seq), b.get(e, {}).get(seq)
            if x and y:
                cells += [f"{x['auc']:.3f}", f"{y['auc']:.3f}", f"{x['auc'] - y['auc']:+.3f}"]
            else:
                cells += ["–", "–", "–"]
        w(f"| {seq} | " + " | ".join(cells) + " |")
    w("")
    w("| run | element | I420 − RGB, mean | mean of each run's absolute difference | largest | runs apart by more than 0.15 |")
    w("|---|---|---|---|---|---|")
    for name, a, b in loaded:
        for e in FORMAT_ELEMENTS:
            xs, ys = a.get(e, {}), b.get(e, {})
            both = [(xs[k]["auc"], ys[k]["auc"]) for k in xs if k in ys]
            if not both:
                continue
            d = [x - y for x, y in both]
            w(f"| {name} | {e} | {mean(d):+.3f} | {mean(abs(v) for v in d):.3f} | "
              f"{max(abs(v) for v in d):.3f} | {sum(abs(v) > 0.15 for v in d)} of {len(d)} |")
    w("")

    w("Trust on the validation sequences alone "
      f"({', '.join(sorted(VALIDATION))}; frames pooled; issue 38's targets: lost F1 ≥ 0.8, "
      "on, lost ≤ 5%, confidence AUC ≥ 0.95):\n")
    w("| element | input | on | off | lost F1 | on, lost | confidence AUC |")
    w("|---|---|---|---|---|---|---|")
    for fmt, path in zip(("I420", "RGB"), trust_paths):
        runs_of = by_config(path)
        for e in FORMAT_ELEMENTS:
            xs = [x for k, x in runs_of.get(e, {}).items() if k.split("@")[0] in VALIDATION]
            if not xs:
                continue
            pooled = {k: sum(x["trust"][k] for x in xs) for k in ("on", "off", "on_flagged", "off_flagged")}
            on = [v for x in xs for v in x["confidence_on"]]
            off = [v for x in xs for v in x["confidence_off"]]
            _, _, f1, on_lost, c_auc = trust_scores(pooled, on, off)
            w(f"| {e} | {fmt} | {pooled['on']} | {pooled['off']} | {num(f1)} | "
              f"{num(on_lost, '{:.1%}')} | {num(c_auc, '{:.3f}')} |")
    w("")


def detection_driven(w, paths, plots):
    """Issue 37: the elements after a detector against SORT and the IOU tracker (--mot runs)."""
    runs = [(label, json.load(open(p))) for label, p in paths if p and os.path.exists(p)]
    if not runs:
        return
    w("## Detection-driven tracking: after a detector, against SORT (issue 37)\n")
    w("`swarmtrack-evaluate --mot` on the MOTChallenge sequences: the public detections (score "
      f"≥ {runs[0][1]['min_score']:g}) go into each element as upstream ROI meta (`roi-from=det`), "
      "the tracks not lost are scored at IoU ≥ 0.5. The defaults were chosen on TUD-Stadtmitte "
      "and KITTI-17; PETS09-S2L1 is the validation sequence, on its own line. MOTA is pooled "
      "over the sequences, IDF1 is their mean.\n")
    pooled = {}
    for label, r in runs:
        every = r["det_every"]
        w(f"### {label}\n")
        w("| tracker | MOTA | mean IDF1 | false positives | misses | ID switches | "
          "PETS09-S2L1 MOTA / IDF1 |")
        w("|---|---|---|---|---|---|---|")
        pets = {x["tracker"]: x for x in r["rows"] if x["sequence"] == "PETS09-S2L1"}
        for x in (x for x in r["rows"] if x["sequence"] == "pooled"):
            p = pets.get(x["tracker"])
            alone = f"{p['mota']:.3f} / {p['idf1']:.3f}" if p else "-"
            w(f"| {x['tracker']} | {x['mota']:.3f} | {x['idf1']:.3f} | {x['fp']} | "
              f"{x['misses']} | {x['switches']} | {alone} |")
            pooled[(every, x["tracker"])] = x
        w("")
    sort1 = pooled.get((1, "SORT"))
    if sort1:
        w("Against the issue's targets (SORT with detections on every frame: MOTA "
          f"{sort1['mota']:.3f}, mean IDF1 {sort1['idf1']:.3f}):\n")
        w("| element | every frame: MOTA ≥ SORT's | IDF1 ≥ SORT's + 0.10 | every 5th: IDF1 ≥ "
          "SORT's on every frame | MOTA within 0.05 of it |")
        w("|---|---|---|---|---|")
        for element in ("ragdolltrack", "swarmtrack"):
            one = next((x for (e, t), x in pooled.items() if e == 1 and t.startswith(element)),
                       None)
            five = next((x for (e, t), x in pooled.items() if e == 5 and t.startswith(element)),
                        None)
            def mark(ok):
                return "met" if ok else "**not met**"
            cells = [f"{one['mota']:.3f}: {mark(one['mota'] >= sort1['mota'])}" if one else "-",
                     f"{one['idf1']:.3f}: {mark(one['idf1'] >= sort1['idf1'] + 0.10)}"
                     if one else "-",
                     f"{five['idf1']:.3f}: {mark(five['idf1'] >= sort1['idf1'])}" if five else "-",
                     f"{five['mota']:.3f}: {mark(five['mota'] >= sort1['mota'] - 0.05)}"
                     if five else "-"]
            w(f"| {element} | " + " | ".join(cells) + " |")
        w("")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    def name(tracker):  # the element (or baseline) without its settings
        return tracker.split(" ")[0] if tracker.split(" ")[0].endswith("track") else tracker

    trackers = [name(x["tracker"]) for x in runs[0][1]["rows"] if x["sequence"] == "pooled"]
    width = 0.8 / len(runs)
    for k, (label, r) in enumerate(runs):
        rows = {name(x["tracker"]): x for x in r["rows"] if x["sequence"] == "pooled"}
        for ax, field in zip(axes, ("mota", "idf1")):
            ax.bar([i + k * width for i in range(len(trackers))],
                   [rows[t][field] if t in rows else 0 for t in trackers], width, label=label)
    for ax, title in zip(axes, ("pooled MOTA", "mean IDF1")):
        ax.set_xticks([i + width * (len(runs) - 1) / 2 for i in range(len(trackers))])
        ax.set_xticklabels(trackers, rotation=20, fontsize=8)
        ax.set_title(title)
        ax.axhline(0, color="black", linewidth=0.5)
        ax.set_ylim(0, 1)
        ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(plots, "mot.png"), dpi=80)
    plt.close(fig)
    w("![MOTA and IDF1, every frame and every 5th](results/mot.png)\n")


def faces(w, path):
    """Issue 37: one id per face after facedetect (tools/evaluate/face_identity.py --json)."""
    if not path or not os.path.exists(path):
        return
    r = json.load(open(path))
    w("## One identity per face, after `facedetect` (issue 37)\n")
    w("`facedetect ! <element> roi-from=face`, each element at its defaults "
      "(`tools/evaluate/face_identity.py`). A frame counts where facedetect finds the annotated "
      f"face (IoU ≥ {r['on_iou']:g}); a track is on it when it is reported, not lost, and "
      f"overlaps the annotation at IoU ≥ {r['on_iou']:g}. The issue's target: one id on the face "
      "on at least 90% of those frames. The tracks never on the face are false detections "
      "that were confirmed; their frames are how long each was reported, lost or not.\n")
    w("| sequence | element | frames with the face detected | one id on it | ids on it | "
      "tracks never on the face (their frames) |")
    w("|---|---|---|---|---|---|")
    for x in r["rows"]:
        share = x["best_frames"] / max(1, x["detected"])
        never = ", ".join(str(n) for n in x["never_on_face"]) or "-"
        w(f"| {x['sequence']} | {x['tracker']} | {x['detected']} of {x['frames']} | "
          f"{x['best_frames']} ({share:.0%}) | {x['ids_on_face']} | "
          f"{len(x['never_on_face'])} ({never}) |")
    w("")


def main():
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else "docs"
    plots = os.path.join(out, "results")
    os.makedirs(plots, exist_ok=True)
    r, order, cell = load(path)
    rows = summary(r, order, cell)
    mosse = by_label(rows, "MOSSE")
    md = []
    w = md.append
    w("# Results: chapter 6 reproduced on the development sequences\n")
    w("Regenerate everything here with `scripts/report` (it runs `swarmtrack-evaluate -x "
      "tools/experiments/chapter6.txt` over `../shared/datasets` and then `tools/report.py`). "
      "One-pass protocol: initialised on frame 1 with its ground-truth box, scored on frames "
      "2..N, frames with NaN ground truth skipped, a frame without output keeps the last box. "
      f"Cost is the time spent inside the tracker element per frame (decoding left out), median of "
      f"{r['repeat']} run(s), measured in the same run as every other tracker on this machine "
      f"({platform.machine()}, {os.cpu_count()} cores); the ratio to MOSSE is what carries over "
      "to other machines.\n")
    w("ε(S) (eq. 6.1) is the centre error over the radius of the circle enclosing the target; "
      "ε(A) (eq. 6.2) adds the size error, with a ragdoll's size the distance from its centre to "
      "its furthest particle and a box tracker's size its box's enclosing radius. Below 1: on "
      "the object.\n")
    w("## All configurations, means over the sequences\n")
    w("| group | configuration | AUC | P@20 | mean IoU | median ε(S) | median ε(A) | lost | ms/frame | cost / MOSSE |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for x in rows:
        ratio = f'{x["ms"] / mosse["ms"]:.1f}' if mosse and mosse["ms"] > 0 else "–"
        w(f'| {x["group"]} | {x["label"]} | {x["auc"]:.3f} | {x["p20"]:.3f} | {x["iou"]:.3f} | '
          f'{x["eps_s"]:.2f} | {x["eps_a"]:.2f} | {x["lost"]:.2f} | {x["ms"]:.2f} | {ratio} |')
    w("\nThe element lines behind each label are in `tools/experiments/chapter6.txt`.\n")

    elements = [x for x in rows if x["tracker"].startswith(("swarmtrack", "ragdolltrack"))
                and x["label"] != "OpenTracking"]
    cv = [x for x in rows if x["group"] == "cvtracker"]
    if elements and cv:
        w("## Best of each\n")
        for name in ("swarmtrack", "ragdolltrack"):
            mine = [x for x in elements if x["tracker"].startswith(name)]
            if mine:
                b = max(mine, key=lambda x: x["auc"])
                w(f'- best `{name}` by mean AUC: {b["label"]} (`{b["tracker"]}`): AUC {b["auc"]:.3f}, '
                  f'{b["ms"]:.2f} ms/frame')
        b = max(cv, key=lambda x: x["auc"])
        f = min(cv, key=lambda x: x["ms"])
        w(f'- best `cvtracker` by mean AUC: {b["label"]}: AUC {b["auc"]:.3f}, {b["ms"]:.2f} ms/frame')
        w(f'- cheapest `cvtracker`: {f["label"]}: AUC {f["auc"]:.3f}, {f["ms"]:.2f} ms/frame\n')

    plot_curves(r, order, cell, rows, os.path.join(plots, "success.png"), os.path.join(plots, "precision.png"))
    w("## Success and precision (the best configuration of each group)\n")
    w("![success](results/success.png)\n")
    w("![precision](results/precision.png)\n")

    w("## Per sequence: success AUC\n")
    w("The five stand-ins for the thesis' own sequences come first (Coke for the box, hand, "
      "Crossing for the pedestrian, Skiing, Girl).\n")
    w("| configuration | " + " | ".join(order) + " |")
    w("|---|" + "---|" * len(order))
    for x in rows:
        vals = [f'{cell[(s, x["config"])]["auc"]:.3f}' if (s, x["config"]) in cell else "–" for s in order]
        w(f'| {x["label"]} | ' + " | ".join(vals) + " |")
    w("")

    w("## Boxplots of ε per configuration and sequence (as figures 6.3–6.32)\n")
    groups = [("swarm 6.1.1", "eps_s", "swarmtrack, first test (6.1.1)"),
              ("swarm 6.1.2", "eps_s", "swarmtrack, second test (6.1.2)"),
              ("ragdoll 6.2", "eps_a", "ragdolltrack (6.2)")]
    best_swarm = max((x for x in rows if x["group"].startswith("swarm")), key=lambda x: x["auc"], default=None)
    best_rag = max((x for x in rows if x["group"].startswith("ragdoll")), key=lambda x: x["auc"], default=None)
    for seq in order:
        w(f"### {seq}\n")
        for group, field, title in groups:
            configs = [(x["config"], x["label"]) for x in rows if x["group"] == group]
            name = f"box_{seq}_{group.replace(' ', '_').replace('.', '')}.png"
            if boxplot(cell, seq, configs, field, f"{seq}: {title}", os.path.join(plots, name)):
                w(f"![{seq} {group}](results/{name})")
        cmp = [(x["config"], x["label"]) for x in [best_swarm, best_rag, by_label(rows, "OpenTracking"), by_label(rows, "CamShift")] if x]
        name = f"box_{seq}_comparison.png"
        if boxplot(cell, seq, cmp, "eps_s", f"{seq}: best swarm and ragdoll against OpenTracking and CamShift (6.5)", os.path.join(plots, name)):
            w(f"![{seq} comparison](results/{name})")
        w("")

    margin, seeds = seed_margin(rows)
    targets(w, rows, margin)
    if len(sys.argv) > 3:
        robustness(w, sys.argv[3], margin)
    issue16(w, [("one-pass", path if "ragdolltrack (default)" in [x["label"] for x in rows] else None),
                ("gray, one-pass", sys.argv[4] if len(sys.argv) > 4 else None),
                ("10 starts", sys.argv[5] if len(sys.argv) > 5 else None)])
    issue20(w, [("one-pass", path),
                ("gray, one-pass", sys.argv[4] if len(sys.argv) > 4 else None),
                ("10 starts", sys.argv[5] if len(sys.argv) > 5 else None)])
    if len(sys.argv) > 6 and os.path.exists(sys.argv[6]):
        trust(w, sys.argv[6], plots)
    arg = lambda i: sys.argv[i] if len(sys.argv) > i else None  # noqa: E731
    input_paths(w, [("one-pass", path, arg(9)), ("gray", arg(4), arg(10)),
                    ("10 starts", arg(5), arg(11))], (arg(6), arg(9)))
    detection_driven(w, [("Detections on every frame", sys.argv[7] if len(sys.argv) > 7 else None),
                         ("Detections every 5th frame (interval inferred)",
                          sys.argv[8] if len(sys.argv) > 8 else None)], plots)
    faces(w, arg(12))
    # The ledger of kept changes: measured when each was made, with more starts than a report
    # run has time for, so it is kept by hand beside the experiment lists.
    changes = os.path.join(os.path.dirname(os.path.abspath(__file__)), "experiments", "changes.md")
    if os.path.exists(changes):
        w(open(changes).read())
    w("## Do the thesis' conclusions hold here?\n")
    w("Each claim checked on the mean AUC over all the sequences measured here. A swarm is "
      f"chaotic: the default swarm's mean AUC spans {margin:.3f} over {seeds} seeds (group `seeds`), "
      "so differences up to that are called *within noise*.\n")
    w("| thesis | measured (mean AUC) | here |")
    w("|---|---|---|")
    for text, vals, verdict in verdicts(rows, margin):
        w(f"| {text} | {vals} | **{verdict}** |")
    w("")
    open(os.path.join(out, "RESULTS.md"), "w").write("\n".join(md) + "\n")
    print(f"wrote {os.path.join(out, 'RESULTS.md')} and {len(os.listdir(plots))} plots in {plots}")


if __name__ == "__main__":
    main()
