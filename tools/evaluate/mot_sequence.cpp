#include "mot_sequence.h"

#include "runner.h"

#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace swarmtrack::eval {

namespace {

// Rows of comma-separated numbers.
std::vector<std::vector<double>> readRows(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(g_ascii_strtod(cell.c_str(), nullptr));
    if (row.size() >= 7) rows.push_back(row);
  }
  return rows;
}

}  // namespace

bool loadMotSequence(const std::string& dir, MotSequence* s, std::string* why) {
  GKeyFile* ini = g_key_file_new();
  const std::string info = dir + "/seqinfo.ini";
  if (!g_key_file_load_from_file(ini, info.c_str(), G_KEY_FILE_NONE, nullptr)) {
    g_key_file_free(ini);
    *why = "no " + info;
    return false;
  }
  gchar* name = g_key_file_get_string(ini, "Sequence", "name", nullptr);
  s->name = name ? name : dir;
  g_free(name);
  s->dir = dir;
  s->frames = g_key_file_get_integer(ini, "Sequence", "seqLength", nullptr);
  s->fps = std::max(1, g_key_file_get_integer(ini, "Sequence", "frameRate", nullptr));
  s->size = {g_key_file_get_integer(ini, "Sequence", "imWidth", nullptr),
             g_key_file_get_integer(ini, "Sequence", "imHeight", nullptr)};
  g_key_file_free(ini);
  s->truth.clear();
  for (const auto& r : readRows(dir + "/gt/gt.txt"))
    s->truth.push_back({int(r[0]), int(r[1]), {r[2] - 1, r[3] - 1, r[4], r[5]}, r[6] == 0});
  s->detections.clear();
  for (const auto& r : readRows(dir + "/det/det.txt"))
    s->detections[int(r[0])].push_back({{r[2] - 1, r[3] - 1, r[4], r[5]}, r[6]});
  if (s->frames <= 0 || s->truth.empty()) {
    *why = dir + ": no frames or no ground truth";
    return false;
  }
  return true;
}

std::vector<std::string> motSequenceDirs(const std::string& root) {
  std::vector<std::string> out;
  GDir* d = g_dir_open(root.c_str(), 0, nullptr);
  if (!d) return out;
  while (const gchar* n = g_dir_read_name(d)) {
    const std::string dir = root + "/" + n;
    if (g_file_test((dir + "/seqinfo.ini").c_str(), G_FILE_TEST_EXISTS)) out.push_back(dir);
  }
  g_dir_close(d);
  std::sort(out.begin(), out.end());
  return out;
}

MotInput motInput(const MotSequence& s, double min_score, int every) {
  MotInput in;
  in.frames = s.frames;
  in.every = std::max(1, every);
  for (const auto& [f, dets] : s.detections) {
    if (!in.round(f)) continue;
    for (const Detection2d& d : dets)
      if (d.score >= min_score) in.detections[f].push_back(d);
  }
  return in;
}

namespace {

struct ElementRun {
  const MotInput* in = nullptr;
  std::string roi_type;
  int frame_in = 0, frame_out = 0;
  gint64 entered = 0;
  double spent_us = 0.0;
  std::vector<MotBox> tracks;
};

// Upstream of the element: this frame's detections as ROI meta, as a detector leaves them.
GstPadProbeReturn addDetections(GstPad*, GstPadProbeInfo* info, gpointer data) {
  auto* run = static_cast<ElementRun*>(data);
  const int f = ++run->frame_in;
  GstBuffer* buf = gst_buffer_make_writable(GST_PAD_PROBE_INFO_BUFFER(info));
  GST_PAD_PROBE_INFO_DATA(info) = buf;
  if (auto it = run->in->detections.find(f); it != run->in->detections.end()) {
    int id = 0;
    for (const Detection2d& d : it->second) {
      const double x = std::max(0.0, d.box.x), y = std::max(0.0, d.box.y);
      auto* m = gst_buffer_add_video_region_of_interest_meta(
          buf, "det", guint(std::lround(x)), guint(std::lround(y)),
          guint(std::max(1L, std::lround(d.box.br().x - x))),
          guint(std::max(1L, std::lround(d.box.br().y - y))));
      m->id = ++id;
    }
  }
  run->entered = g_get_monotonic_time();
  return GST_PAD_PROBE_OK;
}

// Downstream: the element's tracks on this frame, those not lost.
GstPadProbeReturn collectTracks(GstPad*, GstPadProbeInfo* info, gpointer data) {
  auto* run = static_cast<ElementRun*>(data);
  run->spent_us += double(g_get_monotonic_time() - run->entered);
  const int f = ++run->frame_out;
  GstBuffer* buf = GST_PAD_PROBE_INFO_BUFFER(info);
  gpointer state = nullptr;
  while (GstMeta* meta = gst_buffer_iterate_meta_filtered(buf, &state,
                                                          GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
    auto* roi = reinterpret_cast<GstVideoRegionOfInterestMeta*>(meta);
    if (run->roi_type != g_quark_to_string(roi->roi_type)) continue;
    gboolean lost = FALSE;
    MotBox b;
    b.frame = f;
    b.id = roi->id;
    // The meta's x and y are unsigned: read signed, as runner.cpp does, for a tracker whose box
    // may reach past the left or top edge (ours clamp theirs to the frame).
    b.box = cv::Rect2d(gint32(roi->x), gint32(roi->y), roi->w, roi->h);
    if (GstStructure* s = gst_video_region_of_interest_meta_get_param(roi, "tracking")) {
      gst_structure_get_boolean(s, "lost", &lost);
      gst_structure_get_double(s, "confidence", &b.confidence);
    }
    if (!lost) run->tracks.push_back(b);
  }
  return GST_PAD_PROBE_OK;
}

}  // namespace

std::vector<MotBox> runElementOnMot(const MotSequence& s, const MotInput& in,
                                    const std::string& line, double* ms_per_frame,
                                    std::string* why) {
  gchar* launch = g_strdup_printf(
      "multifilesrc location=\"%s/img1/%%06d.jpg\" index=1 stop-index=%d "
      "caps=image/jpeg,framerate=%d/1 ! jpegdec ! videoconvert ! video/x-raw,format=I420 ! "
      "%s name=tracker ! fakesink sync=false",
      s.dir.c_str(), s.frames, s.fps, line.c_str());
  GError* err = nullptr;
  GstElement* pipeline = gst_parse_launch(launch, &err);
  g_free(launch);
  if (!pipeline || err) {
    *why = err ? err->message : "cannot build the pipeline";
    if (err) g_error_free(err);
    if (pipeline) gst_object_unref(pipeline);
    return {};
  }
  ElementRun run;
  run.in = &in;
  run.roi_type = probeTracker(pipeline, addDetections, collectTracks, &run);
  if (!playToEnd(pipeline, why)) run.tracks.clear();
  gst_object_unref(pipeline);
  *ms_per_frame = run.frame_out > 0 ? run.spent_us / 1000.0 / run.frame_out : 0.0;
  return run.tracks;
}

}  // namespace swarmtrack::eval
