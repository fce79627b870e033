// swarmtrack-evaluate: runs tracker elements over OTB-style sequences (one-pass protocol) and
// scores them: centre error, IoU, success AUC, precision at 20 px, the thesis' epsilon(S), and
// the tracker's own cost per frame (time inside the element, so decoding is left out).
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace {

struct Sequence {
  std::string name, dir;
  std::vector<cv::Rect2d> truth;  // NaN box where the target is not visible
};

bool loadSequence(const std::string& root, const std::string& name, Sequence* seq) {
  seq->name = name;
  seq->dir = root + "/" + name;
  gchar* text = nullptr;
  if (!g_file_get_contents((seq->dir + "/groundtruth_rect.txt").c_str(), &text, nullptr, nullptr))
    return false;
  gchar** lines = g_strsplit(text, "\n", -1);
  for (gchar** l = lines; *l; ++l) {
    gchar* line = g_strstrip(*l);
    if (!*line) continue;
    for (gchar* c = line; *c; ++c)
      if (*c == '\t' || *c == ' ') *c = ',';
    double v[4] = {NAN, NAN, NAN, NAN};
    gchar** f = g_strsplit(line, ",", -1);
    int k = 0;
    for (gchar** p = f; *p && k < 4; ++p)
      if (**p) v[k++] = g_ascii_strtod(*p, nullptr);
    g_strfreev(f);
    // OTB boxes are 1-based.
    seq->truth.emplace_back(v[0] - 1, v[1] - 1, v[2], v[3]);
  }
  g_strfreev(lines);
  g_free(text);
  return !seq->truth.empty();
}

struct Probe {
  gint64 entered = 0;
  double busy_us = 0.0;
  int frames = 0;
  std::vector<cv::Rect2d> boxes;
  std::vector<bool> reported;
};

GstPadProbeReturn sinkProbe(GstPad*, GstPadProbeInfo*, gpointer data) {
  static_cast<Probe*>(data)->entered = g_get_monotonic_time();
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn srcProbe(GstPad*, GstPadProbeInfo* info, gpointer data) {
  Probe* p = static_cast<Probe*>(data);
  p->busy_us += double(g_get_monotonic_time() - p->entered);
  p->frames++;
  GstVideoRegionOfInterestMeta* roi =
      gst_buffer_get_video_region_of_interest_meta(GST_PAD_PROBE_INFO_BUFFER(info));
  // A frame without output keeps the last box (what a user of that tracker sees).
  cv::Rect2d box = p->boxes.empty() ? cv::Rect2d() : p->boxes.back();
  if (roi) box = cv::Rect2d(roi->x, roi->y, roi->w, roi->h);
  p->boxes.push_back(box);
  p->reported.push_back(roi != nullptr);
  return GST_PAD_PROBE_OK;
}

// The element line with its initial box filled in.
std::string withBox(const std::string& tracker, const cv::Rect2d& b) {
  gchar* s;
  if (tracker.rfind("cvtracker", 0) == 0)
    s = g_strdup_printf("%s object-initial-x=%d object-initial-y=%d object-initial-width=%d "
                        "object-initial-height=%d draw-rect=false", tracker.c_str(),
                        int(std::lround(b.x)), int(std::lround(b.y)), int(std::lround(b.width)),
                        int(std::lround(b.height)));
  else
    s = g_strdup_printf("%s roi=\"%.2f,%.2f,%.2f,%.2f\" draw=0", tracker.c_str(), b.x, b.y,
                        b.width, b.height);
  std::string out(s);
  g_free(s);
  return out;
}

bool runTracker(const Sequence& seq, const std::string& tracker, Probe* probe) {
  const std::string launch =
      "multifilesrc location=\"" + seq.dir + "/img/%04d.jpg\" index=1 "
      "caps=image/jpeg,framerate=30/1 ! jpegdec ! videoconvert ! queue ! " +
      withBox(tracker, seq.truth[0]) + " name=tracker ! fakesink sync=false";
  GError* err = nullptr;
  GstElement* pipeline = gst_parse_launch(launch.c_str(), &err);
  if (!pipeline || err) {
    g_printerr("cannot run \"%s\": %s\n", tracker.c_str(), err ? err->message : "?");
    return false;
  }
  GstElement* el = gst_bin_get_by_name(GST_BIN(pipeline), "tracker");
  GstPad* sink = gst_element_get_static_pad(el, "sink");
  GstPad* src = gst_element_get_static_pad(el, "src");
  gst_pad_add_probe(sink, GST_PAD_PROBE_TYPE_BUFFER, sinkProbe, probe, nullptr);
  gst_pad_add_probe(src, GST_PAD_PROBE_TYPE_BUFFER, srcProbe, probe, nullptr);
  gst_object_unref(sink);
  gst_object_unref(src);
  gst_object_unref(el);
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstBus* bus = gst_element_get_bus(pipeline);
  GstMessage* msg = gst_bus_timed_pop_filtered(
      bus, GST_CLOCK_TIME_NONE, GstMessageType(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  bool ok = GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS;
  if (!ok) {
    GError* e;
    gst_message_parse_error(msg, &e, nullptr);
    g_printerr("%s on %s: %s\n", tracker.c_str(), seq.name.c_str(), e->message);
    g_error_free(e);
  }
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(pipeline);
  return ok;
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double i = (a & b).area();
  const double u = a.area() + b.area() - i;
  return u > 0 ? i / u : 0.0;
}

struct Score {
  double centre_error = 0, iou = 0, auc = 0, precision20 = 0, median_eps = 0, ms = 0;
  double reported = 0;
  int frames = 0;
};

Score score(const Sequence& seq, const Probe& p) {
  Score s;
  std::vector<double> ious, errors, eps;
  for (size_t i = 1; i < seq.truth.size() && i < p.boxes.size(); ++i) {  // frames 2..N
    const cv::Rect2d& t = seq.truth[i];
    if (std::isnan(t.x) || t.width <= 0) continue;
    const cv::Rect2d& b = p.boxes[i];
    const cv::Point2d tc(t.x + t.width / 2, t.y + t.height / 2), bc(b.x + b.width / 2,
                                                                     b.y + b.height / 2);
    const double e = std::hypot(tc.x - bc.x, tc.y - bc.y);
    errors.push_back(e);
    eps.push_back(e / (std::hypot(t.width, t.height) / 2));  // thesis 6.1
    ious.push_back(iou(t, b));
    s.reported += p.reported[i];
  }
  s.frames = int(ious.size());
  if (!s.frames) return s;
  for (size_t i = 0; i < ious.size(); ++i) {
    s.centre_error += errors[i];
    s.iou += ious[i];
    s.precision20 += errors[i] <= 20.0;
  }
  for (int k = 0; k <= 20; ++k) {  // success curve at IoU thresholds 0, 0.05, ..., 1
    const double th = k * 0.05;
    int ok = 0;
    for (double v : ious) ok += v > th;
    s.auc += double(ok) / s.frames / 21.0;
  }
  std::nth_element(eps.begin(), eps.begin() + eps.size() / 2, eps.end());
  s.median_eps = eps[eps.size() / 2];
  s.centre_error /= s.frames;
  s.iou /= s.frames;
  s.precision20 /= s.frames;
  s.reported /= s.frames;
  s.ms = p.frames ? p.busy_us / p.frames / 1000.0 : 0.0;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  gchar* datasets = nullptr;
  gchar* sequences = nullptr;
  gchar** trackers = nullptr;
  gint repeat = 1;
  GOptionEntry entries[] = {
      {"datasets", 'd', 0, G_OPTION_ARG_STRING, &datasets, "Folder of OTB-style sequences",
       "DIR"},
      {"sequences", 's', 0, G_OPTION_ARG_STRING, &sequences,
       "Comma-separated sequence names (default: every folder with groundtruth_rect.txt)",
       "LIST"},
      {"tracker", 't', 0, G_OPTION_ARG_STRING_ARRAY, &trackers,
       "A tracker element line, repeatable (default: swarmtrack, cvtracker MOSSE and KCF)",
       "ELEMENT"},
      {"repeat", 'r', 0, G_OPTION_ARG_INT, &repeat, "Runs per tracker, for the cost spread",
       "N"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext* ctx = g_option_context_new("- score trackers on annotated sequences");
  g_option_context_add_main_entries(ctx, entries, nullptr);
  g_option_context_add_group(ctx, gst_init_get_option_group());
  GError* err = nullptr;
  if (!g_option_context_parse(ctx, &argc, &argv, &err) || !datasets) {
    g_printerr("%s\n", err ? err->message : "--datasets DIR is needed");
    return 2;
  }
  std::vector<std::string> names;
  if (sequences) {
    gchar** v = g_strsplit(sequences, ",", -1);
    for (gchar** p = v; *p; ++p) names.push_back(*p);
    g_strfreev(v);
  } else {
    GDir* dir = g_dir_open(datasets, 0, nullptr);
    if (!dir) {
      g_printerr("cannot open %s\n", datasets);
      return 2;
    }
    while (const gchar* n = g_dir_read_name(dir)) {
      gchar* gt = g_build_filename(datasets, n, "groundtruth_rect.txt", nullptr);
      if (g_file_test(gt, G_FILE_TEST_EXISTS)) names.push_back(n);
      g_free(gt);
    }
    g_dir_close(dir);
    std::sort(names.begin(), names.end());
  }
  std::vector<std::string> lines;
  if (trackers)
    for (gchar** t = trackers; *t; ++t) lines.push_back(*t);
  else
    lines = {"swarmtrack", "cvtracker algorithm=MOSSE", "cvtracker algorithm=KCF"};

  printf("%-14s %-40s %6s %8s %6s %6s %6s %6s %9s\n", "sequence", "tracker", "frames", "err_px",
         "eps_S", "IoU", "AUC", "P@20", "ms/frame");
  std::vector<std::vector<Score>> all(lines.size());
  for (const std::string& name : names) {
    Sequence seq;
    if (!loadSequence(datasets, name, &seq)) {
      g_printerr("skipping %s: no ground truth\n", name.c_str());
      continue;
    }
    for (size_t t = 0; t < lines.size(); ++t) {
      Score best;
      std::vector<double> costs;
      for (int r = 0; r < std::max(1, repeat); ++r) {
        Probe probe;
        if (!runTracker(seq, lines[t], &probe)) break;
        best = score(seq, probe);
        costs.push_back(best.ms);
      }
      if (costs.empty()) continue;
      std::sort(costs.begin(), costs.end());
      best.ms = costs[costs.size() / 2];  // median run
      all[t].push_back(best);
      printf("%-14s %-40s %6d %8.1f %6.2f %6.3f %6.3f %6.3f %9.3f\n", name.c_str(),
             lines[t].c_str(), best.frames, best.centre_error, best.median_eps, best.iou,
             best.auc, best.precision20, best.ms);
      fflush(stdout);
    }
  }
  printf("\nmeans over sequences\n");
  for (size_t t = 0; t < lines.size(); ++t) {
    Score m;
    for (const Score& s : all[t]) {
      m.centre_error += s.centre_error / all[t].size();
      m.median_eps += s.median_eps / all[t].size();
      m.iou += s.iou / all[t].size();
      m.auc += s.auc / all[t].size();
      m.precision20 += s.precision20 / all[t].size();
      m.ms += s.ms / all[t].size();
      m.frames += s.frames;
    }
    printf("%-14s %-40s %6d %8.1f %6.2f %6.3f %6.3f %6.3f %9.3f\n", "MEAN", lines[t].c_str(),
           m.frames, m.centre_error, m.median_eps, m.iou, m.auc, m.precision20, m.ms);
  }
  return 0;
}
