// swarmtrack-evaluate: runs trackers over OTB-style sequences (one-pass protocol) and scores
// them. Prints a table as it goes; --json writes everything, per frame, for the report.
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dataset.h"
#include "metrics.h"
#include "mot_evaluation.h"
#include "runner.h"

using namespace swarmtrack::eval;

namespace {

struct Config {
  std::string group, label, tracker;
};

// Lines "group | label | tracker"; '#' starts a comment.
bool readExperiments(const char* path, std::vector<Config>* out) {
  gchar* text = nullptr;
  if (!g_file_get_contents(path, &text, nullptr, nullptr)) return false;
  gchar** lines = g_strsplit(text, "\n", -1);
  for (gchar** l = lines; *l; ++l) {
    gchar* line = g_strstrip(*l);
    if (!*line || *line == '#') continue;
    gchar** f = g_strsplit(line, "|", 3);
    if (g_strv_length(f) == 3)
      out->push_back({g_strstrip(f[0]), g_strstrip(f[1]), g_strstrip(f[2])});
    else
      g_printerr("%s: ignored \"%s\" (want group | label | tracker)\n", path, line);
    g_strfreev(f);
  }
  g_strfreev(lines);
  g_free(text);
  return true;
}

// NaN (no value) is written as null.
void jsonArray(FILE* f, const char* name, const std::vector<double>& v) {
  fprintf(f, "\"%s\": [", name);
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) fprintf(f, "%snull", i ? "," : "");
    else fprintf(f, "%s%.4g", i ? "," : "", v[i]);
  }
  fprintf(f, "]");
}

std::string jsonNumber(double v) {
  if (std::isnan(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

// The trust row of a tracker: how its own lost flag and confidence hold against the truth.
void printTrust(const std::string& seq, const std::string& label, const TrustFrames& f) {
  const TrustScore t = summariseTrust(f);
  printf("%-16s %-34.34s %6d %6d %9.3f %9.3f %7.3f %9.3f %8.3f\n", seq.c_str(), label.c_str(),
         f.on, f.off, t.lost_precision, t.lost_recall, t.lost_f1, t.on_flagged,
         t.confidence_auc);
}

struct Result {
  size_t sequence, config;
  SequenceScore score;
  FrameScores frames;
  std::vector<double> costs;  // ms per frame of each repeat
};

void printRow(const std::string& seq, const std::string& label, const SequenceScore& s) {
  printf("%-16s %-34.34s %6d %7.1f %6.2f %6.2f %6.3f %6.3f %6.3f %5.2f %9.3f\n", seq.c_str(),
         label.c_str(), s.frames, s.mean_error, s.median_eps_s, s.median_eps_a, s.auc,
         s.precision20, s.mean_iou, s.lost_fraction, s.ms_per_frame);
  fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  gchar *datasets = nullptr, *sequences = nullptr, *experiments = nullptr, *json = nullptr;
  gchar** trackers = nullptr;
  gint repeat = 1, starts = 1;
  gboolean gray = FALSE;
  gchar* format = nullptr;
  gint scale = 1, frame_step = 1;
  gchar* mot = nullptr;
  gint det_every = 1;
  gdouble min_score = 10.0;
  gchar* mot_results = nullptr;
  GOptionEntry entries[] = {
      {"mot", 0, 0, G_OPTION_ARG_FILENAME, &mot,
       "Folder of MOTChallenge sequences: score detection-driven tracking (SORT, the IOU "
       "tracker and each --tracker with roi-from=det) instead", "DIR"},
      {"det-every", 0, 0, G_OPTION_ARG_INT, &det_every,
       "With --mot: detections only on frames 1, 1 + K, ... (1)", "K"},
      {"min-score", 0, 0, G_OPTION_ARG_DOUBLE, &min_score,
       "With --mot: detections scoring at least this (10)", "S"},
      {"mot-results", 0, 0, G_OPTION_ARG_FILENAME, &mot_results,
       "With --mot: write every tracker's boxes here in MOTChallenge's result format "
       "(DIR/<k>-<tracker>/<sequence>.txt)", "DIR"},
      {"datasets", 'd', 0, G_OPTION_ARG_STRING, &datasets, "Folder of OTB-style sequences", "DIR"},
      {"sequences", 's', 0, G_OPTION_ARG_STRING, &sequences,
       "Comma-separated sequence names, in this order (default: all)", "LIST"},
      {"tracker", 't', 0, G_OPTION_ARG_STRING_ARRAY, &trackers,
       "A tracker: an element line or \"camshift\" (repeatable)", "TRACKER"},
      {"experiments", 'x', 0, G_OPTION_ARG_FILENAME, &experiments,
       "File of \"group | label | tracker\" lines", "FILE"},
      {"repeat", 'r', 0, G_OPTION_ARG_INT, &repeat, "Runs per tracker and sequence (cost median)",
       "N"},
      {"starts", 0, 0, G_OPTION_ARG_INT, &starts,
       "Runs of each sequence from N evenly spaced frames (1: the one-pass protocol; more: "
       "temporal robustness, for comparisons less sensitive to one start)", "N"},
      {"gray", 0, 0, G_OPTION_ARG_NONE, &gray,
       "Convert every frame to GRAY8 and back before the tracker (every tracker alike)",
       nullptr},
      {"format", 0, 0, G_OPTION_ARG_STRING, &format,
       "The raw format every tracker is fed: I420 (cameras, decoders; the default) or RGB "
       "(many applications); a tracker that cannot take it gets it through videoconvert",
       "FORMAT"},
      {"scale", 0, 0, G_OPTION_ARG_INT, &scale,
       "Upscale every frame and its truth N times before the tracker (1-8; every tracker "
       "alike): does a tracker hold on high-resolution video?", "N"},
      {"frame-step", 0, 0, G_OPTION_ARG_INT, &frame_step,
       "Feed every K-th frame only, and score those (1-8; every tracker alike): the target "
       "moves K times as far between frames: does a tracker hold on fast motion?", "K"},
      {"json", 'j', 0, G_OPTION_ARG_FILENAME, &json, "Write every score, per frame, here", "FILE"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext* ctx = g_option_context_new("- score trackers on annotated sequences");
  g_option_context_add_main_entries(ctx, entries, nullptr);
  g_option_context_add_group(ctx, gst_init_get_option_group());
  GError* err = nullptr;
  if (!g_option_context_parse(ctx, &argc, &argv, &err) || (!datasets && !mot)) {
    g_printerr("%s\n", err ? err->message : "--datasets DIR (or --mot DIR) is needed");
    return 2;
  }
  g_option_context_free(ctx);
  if (mot) {
    if (format || gray) {  // the MOT sequences are always fed I420
      g_printerr("--format and --gray are for --datasets runs, not --mot\n");
      return 2;
    }
    if (det_every < 1) {
      g_printerr("--det-every %d: expected 1 or more\n", det_every);
      return 2;
    }
    std::vector<std::string> lines;
    for (gchar** t = trackers; t && *t; ++t) lines.push_back(*t);
    return runMotEvaluation(mot, lines, det_every, min_score, sequences ? sequences : "",
                            json ? json : "", mot_results ? mot_results : "");
  }
  Input input;
  input.gray = gray;
  if (format) input.format = format;
  if (gst_video_format_from_string(input.format.c_str()) == GST_VIDEO_FORMAT_UNKNOWN) {
    g_printerr("--format %s: expected a raw video format such as I420 or RGB\n",
               input.format.c_str());
    return 2;
  }
  if (scale < 1 || scale > 8) {
    g_printerr("--scale %d: expected 1 to 8\n", scale);
    return 2;
  }
  if (frame_step < 1 || frame_step > 8) {
    g_printerr("--frame-step %d: expected 1 to 8\n", frame_step);
    return 2;
  }

  std::vector<Config> configs;
  if (experiments && !readExperiments(experiments, &configs)) {
    g_printerr("cannot read %s\n", experiments);
    return 2;
  }
  if (trackers)
    for (gchar** t = trackers; *t; ++t) configs.push_back({"command line", *t, *t});
  if (configs.empty())
    configs = {{"default", "swarmtrack", "swarmtrack"},
               {"default", "ragdolltrack", "ragdolltrack"},
               {"cvtracker", "cvtracker algorithm=MOSSE", "cvtracker algorithm=MOSSE"},
               {"cvtracker", "cvtracker algorithm=KCF", "cvtracker algorithm=KCF"}};

  std::vector<std::string> names;
  if (sequences) {
    gchar** v = g_strsplit(sequences, ",", -1);
    for (gchar** p = v; *p; ++p) names.push_back(g_strstrip(*p));
    g_strfreev(v);
  } else {
    names = listSequences(datasets);
  }
  // --frame-step: each sequence's K-th frames, linked under a folder of its own (made after
  // every argument is checked, so no early return leaves it behind).
  std::string step_folder;
  if (frame_step > 1) {
    gchar* made = g_dir_make_tmp("swarmtrack-evaluate-XXXXXX", &err);
    if (!made) {
      g_printerr("--frame-step: %s\n", err->message);
      return 1;
    }
    step_folder = made;
    g_free(made);
  }
  std::vector<Sequence> stepped;
  std::vector<Sequence> seqs;
  for (const auto& n : names) {
    Sequence s;
    if (!loadSequence(datasets, n, &s)) {
      g_printerr("skipping %s: no usable ground truth\n", n.c_str());
      continue;
    }
    if (frame_step > 1) {
      Sequence every;
      const bool linked = everyKth(s, frame_step, step_folder, &every);
      stepped.push_back(every);
      if (!linked) {
        g_printerr("--frame-step: cannot link %s's frames under %s\n", n.c_str(),
                   step_folder.c_str());
        removeEveryKth(stepped, step_folder);
        return 1;
      }
      s = every;
    }
    s = scaledBy(s, scale);
    for (int k = 0; k < std::max(1, starts); ++k) {
      size_t at = s.truth.size() * size_t(k) / size_t(std::max(1, starts));
      while (at < s.truth.size() && !(s.truth[at].area() > 0)) ++at;  // NaN: not visible
      if (at + 2 < s.truth.size()) seqs.push_back(startingAt(s, at));
    }
  }
  if (seqs.empty()) {
    g_printerr("no sequences in %s\n", datasets);
    if (frame_step > 1) removeEveryKth(stepped, step_folder);
    return 2;
  }

  printf("%-16s %-34s %6s %7s %6s %6s %6s %6s %6s %5s %9s\n", "sequence", "tracker", "frames",
         "err_px", "eps_S", "eps_A", "AUC", "P@20", "IoU", "lost", "ms/frame");
  std::vector<Result> results;
  const size_t total = seqs.size() * configs.size();
  bool failed = false;
  for (size_t s = 0; s < seqs.size(); ++s)
    for (size_t c = 0; c < configs.size(); ++c) {
      g_printerr("[%zu/%zu] %s: %s\n", results.size() + 1, total, seqs[s].name.c_str(),
                 configs[c].label.c_str());
      Result r{s, c, {}, {}, {}};
      for (int k = 0; k < std::max(1, repeat); ++k) {
        const Run run = runTracker(seqs[s], configs[c].tracker, input);
        if (!run.ok) {
          g_printerr("  failed: %s\n", run.error.c_str());
          failed = true;
          break;
        }
        r.frames = scoreFrames(seqs[s].truth, run.reports);
        r.costs.push_back(run.ms_per_frame);
      }
      if (r.costs.empty()) continue;
      r.score = summarise(r.frames);
      r.score.ms_per_frame = median(r.costs);
      printRow(seqs[s].name, configs[c].label, r.score);
      results.push_back(std::move(r));
    }

  if (frame_step > 1) removeEveryKth(stepped, step_folder);

  printf("\nmeans over sequences\n");
  for (size_t c = 0; c < configs.size(); ++c) {
    SequenceScore m;
    int n = 0;
    for (const Result& r : results) {
      if (r.config != c) continue;
      ++n;
      m.frames += r.score.frames;
      m.mean_error += r.score.mean_error;
      m.median_eps_s += r.score.median_eps_s;
      m.median_eps_a += r.score.median_eps_a;
      m.auc += r.score.auc;
      m.precision20 += r.score.precision20;
      m.mean_iou += r.score.mean_iou;
      m.lost_fraction += r.score.lost_fraction;
      m.ms_per_frame += r.score.ms_per_frame;
    }
    if (!n) continue;
    m.mean_error /= n;
    m.median_eps_s /= n;
    m.median_eps_a /= n;
    m.auc /= n;
    m.precision20 /= n;
    m.mean_iou /= n;
    m.lost_fraction /= n;
    m.ms_per_frame /= n;
    printRow("MEAN", configs[c].label, m);
  }

  // Frames pooled over every sequence (on target: IoU >= 0.5; off: IoU < 0.1 or absent).
  printf("\ntrust in the tracker's own lost flag and confidence, frames pooled\n");
  printf("%-16s %-34s %6s %6s %9s %9s %7s %9s %8s\n", "sequences", "tracker", "on", "off",
         "lost_prec", "lost_rec", "lost_F1", "on_lost", "conf_AUC");
  for (size_t c = 0; c < configs.size(); ++c) {
    TrustFrames pooled;
    for (const Result& r : results)
      if (r.config == c) pooled.pool(r.frames.trust);
    if (pooled.on + pooled.off) printTrust("POOLED", configs[c].label, pooled);
  }

  if (json) {
    FILE* f = fopen(json, "w");
    if (!f) {
      g_printerr("cannot write %s\n", json);
      return 1;
    }
    fprintf(f, "{\n\"datasets\": %s,\n\"repeat\": %d,\n\"gray\": %s,\n\"format\": %s,\n\"scale\": %d,\n\"frame_step\": %d,\n\"sequences\": [",
            jsonString(datasets).c_str(), repeat, gray ? "true" : "false",
            jsonString(input.format).c_str(), scale, frame_step);
    for (size_t s = 0; s < seqs.size(); ++s)
      fprintf(f, "%s{\"name\": %s, \"frames\": %zu}", s ? ", " : "", jsonString(seqs[s].name).c_str(),
              seqs[s].truth.size());
    fprintf(f, "],\n\"configs\": [\n");
    for (size_t c = 0; c < configs.size(); ++c)
      fprintf(f, "%s  {\"group\": %s, \"label\": %s, \"tracker\": %s}", c ? ",\n" : "",
              jsonString(configs[c].group).c_str(), jsonString(configs[c].label).c_str(),
              jsonString(configs[c].tracker).c_str());
    fprintf(f, "\n],\n\"results\": [\n");
    for (size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      const SequenceScore& s = r.score;
      fprintf(f, "%s  {\"sequence\": %zu, \"config\": %zu, \"frames\": %d, \"auc\": %.4f, "
              "\"precision20\": %.4f, \"mean_iou\": %.4f, \"mean_error\": %.3f, "
              "\"median_eps_s\": %.4f, \"median_eps_a\": %.4f, \"lost_fraction\": %.4f, "
              "\"ms_per_frame\": %.4f, ", i ? ",\n" : "", r.sequence, r.config, s.frames, s.auc,
              s.precision20, s.mean_iou, s.mean_error, s.median_eps_s, s.median_eps_a,
              s.lost_fraction, s.ms_per_frame);
      const TrustScore t = summariseTrust(r.frames.trust);
      fprintf(f, "\"trust\": {\"on\": %d, \"off\": %d, \"on_flagged\": %d, \"off_flagged\": %d, "
              "\"lost_precision\": %.4f, \"lost_recall\": %.4f, \"lost_f1\": %.4f, "
              "\"on_flagged_share\": %.4f, \"confidence_auc\": %s}, ", r.frames.trust.on,
              r.frames.trust.off, r.frames.trust.on_flagged, r.frames.trust.off_flagged,
              t.lost_precision, t.lost_recall, t.lost_f1, t.on_flagged,
              jsonNumber(t.confidence_auc).c_str());
      jsonArray(f, "confidence_on", r.frames.trust.confidence_on);
      fprintf(f, ", ");
      jsonArray(f, "confidence_off", r.frames.trust.confidence_off);
      fprintf(f, ", ");
      jsonArray(f, "confidence", r.frames.confidence);
      fprintf(f, ", ");
      jsonArray(f, "costs", r.costs);
      fprintf(f, ", ");
      jsonArray(f, "iou", r.frames.iou);
      fprintf(f, ", ");
      jsonArray(f, "error", r.frames.error);
      fprintf(f, ", ");
      jsonArray(f, "eps_s", r.frames.eps_s);
      fprintf(f, ", ");
      jsonArray(f, "eps_a", r.frames.eps_a);
      fprintf(f, ", ");
      jsonArray(f, "size_ratio", r.frames.size_ratio);
      fprintf(f, "}");
    }
    fprintf(f, "\n]\n}\n");
    fclose(f);
  }
  return failed ? 1 : 0;
}
