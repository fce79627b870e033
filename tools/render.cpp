// swarmtrack-render: the main job. Renders an annotated copy of a video and writes the track
// (CSV or JSON). Without an input it tracks a clip it generates, and scores itself on it.
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "gstragdolltrack.h"
#include "gstswarmtrack.h"
#include "roi_parse.h"
#include "synthetic_scene.h"

namespace {

struct Options {
  gchar* input = nullptr;
  gchar* roi = nullptr;
  gchar* output = nullptr;
  gchar* track = nullptr;
  gchar* tracker = nullptr;
  gint frames = 300;
  gboolean quiet = FALSE;
  Options() = default;
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options() {  // GOption hands over newly allocated strings
    for (gchar* s : {input, roi, output, track, tracker}) g_free(s);
  }
};

struct Row {
  guint64 frame, pts;
  gint id;
  double x, y, w, h, cx, cy, confidence;
  bool lost, has_track;
};

struct Job {
  Options opt;
  std::unique_ptr<swarmtrack::SyntheticScene> scene;
  gint pushed = 0;
  std::vector<Row> rows;
  std::atomic<guint64> frames{0};  // written by the streaming thread, read by progress()
  std::string roi_type;
  GMainLoop* loop = nullptr;
  GstElement* pipeline = nullptr;
  bool failed = false;
};

void needData(GstAppSrc* src, guint, gpointer data) {
  Job* job = static_cast<Job*>(data);
  if (job->pushed >= job->opt.frames) {
    gst_app_src_end_of_stream(src);
    return;
  }
  cv::Mat bgr;
  job->scene->render(job->pushed, bgr);
  GstBuffer* buf = gst_buffer_new_memdup(bgr.data, bgr.total() * bgr.elemSize());
  GST_BUFFER_PTS(buf) = gst_util_uint64_scale(job->pushed, GST_SECOND, 30);
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  job->pushed++;
  gst_app_src_push_buffer(src, buf);
}

GstPadProbeReturn onBuffer(GstPad*, GstPadProbeInfo* info, gpointer data) {
  Job* job = static_cast<Job*>(data);
  GstBuffer* buf = GST_PAD_PROBE_INFO_BUFFER(info);
  const guint64 frame = job->frames++;
  gpointer state = nullptr;
  GstMeta* meta;
  while ((meta = gst_buffer_iterate_meta_filtered(buf, &state,
                                                  GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE))) {
    auto* roi = reinterpret_cast<GstVideoRegionOfInterestMeta*>(meta);
    if (job->roi_type != g_quark_to_string(roi->roi_type)) continue;
    Row r{};  // one per track and frame
    r.frame = frame;
    r.pts = GST_BUFFER_PTS(buf);
    r.has_track = true;
    r.id = roi->id;
    r.x = roi->x;
    r.y = roi->y;
    r.w = roi->w;
    r.h = roi->h;
    if (GstStructure* s = gst_video_region_of_interest_meta_get_param(roi, "tracking")) {
      gboolean lost = FALSE;
      gst_structure_get_double(s, "centre-x", &r.cx);
      gst_structure_get_double(s, "centre-y", &r.cy);
      gst_structure_get_double(s, "confidence", &r.confidence);
      gst_structure_get_boolean(s, "lost", &lost);
      r.lost = lost;
    }
    job->rows.push_back(r);
  }
  return GST_PAD_PROBE_OK;
}

gboolean onBus(GstBus*, GstMessage* msg, gpointer data) {
  Job* job = static_cast<Job*>(data);
  switch (GST_MESSAGE_TYPE(msg)) {
    case GST_MESSAGE_ERROR: {
      GError* err;
      gchar* dbg;
      gst_message_parse_error(msg, &err, &dbg);
      g_printerr("\nerror from %s: %s\n%s\n", GST_OBJECT_NAME(msg->src), err->message,
                 dbg ? dbg : "");
      g_error_free(err);
      g_free(dbg);
      job->failed = true;
      g_main_loop_quit(job->loop);
      break;
    }
    case GST_MESSAGE_WARNING: {
      GError* err;
      gst_message_parse_warning(msg, &err, nullptr);
      g_printerr("\nwarning from %s: %s\n", GST_OBJECT_NAME(msg->src), err->message);
      g_error_free(err);
      break;
    }
    case GST_MESSAGE_EOS:
      g_main_loop_quit(job->loop);
      break;
    default:
      break;
  }
  return TRUE;
}

gboolean progress(gpointer data) {
  Job* job = static_cast<Job*>(data);
  if (job->opt.quiet) return G_SOURCE_CONTINUE;
  gint64 pos = -1, dur = -1;
  gst_element_query_position(job->pipeline, GST_FORMAT_TIME, &pos);
  gst_element_query_duration(job->pipeline, GST_FORMAT_TIME, &dur);
  if (job->scene) dur = gst_util_uint64_scale(job->opt.frames, GST_SECOND, 30);
  if (dur > 0 && pos >= 0)
    g_printerr("\r%" G_GUINT64_FORMAT " frames, %3.0f%%", job->frames.load(),
               100.0 * double(pos) / double(dur));
  else
    g_printerr("\r%" G_GUINT64_FORMAT " frames", job->frames.load());
  return G_SOURCE_CONTINUE;
}

bool writeTrack(const Job& job, const char* path) {
  FILE* f = fopen(path, "w");
  if (!f) return false;
  const bool json = g_str_has_suffix(path, ".json");
  if (json) fprintf(f, "[\n");
  else fprintf(f, "frame,timestamp_ns,track_id,x,y,width,height,centre_x,centre_y,confidence,lost\n");
  bool first = true;
  for (const Row& r : job.rows) {
    if (!r.has_track) continue;
    if (json) {
      fprintf(f,
              "%s  {\"frame\": %" G_GUINT64_FORMAT ", \"timestamp_ns\": %" G_GUINT64_FORMAT
              ", \"track_id\": %d, \"x\": %g, \"y\": %g, \"width\": %g, \"height\": %g, "
              "\"centre_x\": %.2f, \"centre_y\": %.2f, \"confidence\": %.4f, \"lost\": %s}",
              first ? "" : ",\n", r.frame, r.pts, r.id, r.x, r.y, r.w, r.h, r.cx, r.cy,
              r.confidence, r.lost ? "true" : "false");
    } else {
      fprintf(f, "%" G_GUINT64_FORMAT ",%" G_GUINT64_FORMAT ",%d,%g,%g,%g,%g,%.2f,%.2f,%.4f,%d\n",
              r.frame, r.pts, r.id, r.x, r.y, r.w, r.h, r.cx, r.cy, r.confidence, int(r.lost));
    }
    first = false;
  }
  if (json) fprintf(f, "\n]\n");
  fclose(f);
  return true;
}

std::string sourceFor(const gchar* input) {
  gchar* img = g_build_filename(input, "img", nullptr);
  std::string src;
  if (g_file_test(img, G_FILE_TEST_IS_DIR)) {  // an OTB-style sequence folder
    gchar* loc = g_build_filename(img, "%04d.jpg", nullptr);
    src = std::string("multifilesrc location=\"") + loc +
          "\" index=1 caps=image/jpeg,framerate=30/1 ! jpegdec";
    g_free(loc);
  } else {
    gchar* uri = gst_uri_is_valid(input) ? g_strdup(input) : gst_filename_to_uri(input, nullptr);
    src = std::string("uridecodebin uri=\"") + uri + "\"";
    g_free(uri);
  }
  g_free(img);
  return src;
}

// The OTB ground truth's first box, as a roi string, when the input is such a folder.
std::string otbFirstBox(const gchar* input) {
  gchar* path = g_build_filename(input, "groundtruth_rect.txt", nullptr);
  gchar* text = nullptr;
  std::string roi;
  if (g_file_get_contents(path, &text, nullptr, nullptr)) {
    double v[4];
    if (sscanf(text, "%lf%*[ ,\t]%lf%*[ ,\t]%lf%*[ ,\t]%lf", &v[0], &v[1], &v[2], &v[3]) == 4) {
      gchar* s = g_strdup_printf("%g,%g,%g,%g", v[0] - 1, v[1] - 1, v[2], v[3]);  // 1-based
      roi = s;
      g_free(s);
    }
    g_free(text);
  }
  g_free(path);
  return roi;
}

}  // namespace

int main(int argc, char** argv) {
  // A write to a closed pipe fails with EPIPE instead of killing the job: GStreamer then sees
  // a plugin scanner that died (as the uninstrumented one does on a sanitizer build's plugin)
  // and scans without it, rather than the renderer dying by SIGPIPE half the time.
  std::signal(SIGPIPE, SIG_IGN);
  Job job;
  Options& o = job.opt;
  GOptionEntry entries[] = {
      {"input", 'i', 0, G_OPTION_ARG_STRING, &o.input,
       "Video file, URI or OTB sequence folder (default: a generated clip)", "PATH"},
      {"roi", 'r', 0, G_OPTION_ARG_STRING, &o.roi,
       "Target on the first frame, x,y,w,h (default: the generated object, or the OTB box)",
       "BOX"},
      {"output", 'o', 0, G_OPTION_ARG_STRING, &o.output,
       "Annotated video, WebM (default: out/render.webm)", "FILE"},
      {"track", 't', 0, G_OPTION_ARG_STRING, &o.track,
       "Track file, .csv or .json (default: out/track.csv)", "FILE"},
      {"tracker", 'e', 0, G_OPTION_ARG_STRING, &o.tracker,
       "Tracker element with properties (default: \"swarmtrack draw=box+centroid+particles+trails\")",
       "ELEMENT"},
      {"frames", 'n', 0, G_OPTION_ARG_INT, &o.frames, "Frames of the generated clip (300)", "N"},
      {"quiet", 'q', 0, G_OPTION_ARG_NONE, &o.quiet, "No progress", nullptr},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext* ctx = g_option_context_new("- render a tracked, annotated copy of a video");
  g_option_context_add_main_entries(ctx, entries, nullptr);
  g_option_context_add_group(ctx, gst_init_get_option_group());
  GError* err = nullptr;
  if (!g_option_context_parse(ctx, &argc, &argv, &err)) {
    g_printerr("%s\n", err->message);
    g_error_free(err);
    g_option_context_free(ctx);
    return 2;
  }
  g_option_context_free(ctx);
  // Not installed nor on GST_PLUGIN_PATH: use the linked-in elements.
  if (!gst_element_factory_find("swarmtrack"))
    gst_element_register(nullptr, "swarmtrack", GST_RANK_NONE, GST_TYPE_SWARMTRACK);
  if (!gst_element_factory_find("ragdolltrack"))
    gst_element_register(nullptr, "ragdolltrack", GST_RANK_NONE, GST_TYPE_RAGDOLLTRACK);

  const std::string output = o.output ? o.output : "out/render.webm";
  const std::string track = o.track ? o.track : "out/track.csv";
  const std::string tracker = o.tracker ? o.tracker
                                        : "swarmtrack draw=box+ids+centroid+particles+trails";
  for (const std::string& p : {output, track}) {
    gchar* dir = g_path_get_dirname(p.c_str());
    g_mkdir_with_parents(dir, 0755);
    g_free(dir);
  }

  std::string roi = o.roi ? o.roi : "";
  std::vector<cv::Rect2d> boxes;
  std::string why;
  if (!roi.empty() && !swarmtrack::parseRois(roi.c_str(), &boxes, &why)) {
    g_printerr("--roi \"%s\": %s. Give the target as x,y,w,h in pixels (several separated "
               "by \";\").\n", roi.c_str(), why.c_str());
    return 2;
  }
  std::string source;
  if (o.input) {
    source = sourceFor(o.input);
    if (roi.empty()) roi = otbFirstBox(o.input);
    if (roi.empty()) {
      g_printerr("--roi x,y,w,h is needed: which object should be tracked in %s?\n", o.input);
      return 2;
    }
  } else {
    job.scene = std::make_unique<swarmtrack::SyntheticScene>(cv::Size(640, 480),
                                                             cv::Size(64, 64), 11);
    const cv::Rect2d b = job.scene->box(0);
    gchar* s = g_strdup_printf("%.0f,%.0f,%.0f,%.0f", b.x, b.y, b.width, b.height);
    roi = s;
    g_free(s);
    source = "appsrc name=clip format=time is-live=false "
             "caps=video/x-raw,format=BGR,width=640,height=480,framerate=30/1";
    g_printerr("no --input: tracking a generated %d-frame clip, target %s\n", o.frames,
               roi.c_str());
  }

  gchar* launch = g_strdup_printf(
      "%s ! videoconvert ! %s name=tracker roi=\"%s\" ! videoconvert ! "
      "vp8enc deadline=1 cpu-used=8 ! webmmux ! filesink location=\"%s\"",
      source.c_str(), tracker.c_str(), roi.c_str(), output.c_str());
  job.pipeline = gst_parse_launch(launch, &err);
  g_free(launch);
  if (!job.pipeline || err) {
    g_printerr("could not build the pipeline: %s\n", err ? err->message : "?");
    return 1;
  }
  GstElement* element = gst_bin_get_by_name(GST_BIN(job.pipeline), "tracker");
  job.roi_type = GST_OBJECT_NAME(gst_element_get_factory(element));
  GstPad* pad = gst_element_get_static_pad(element, "src");
  gst_pad_add_probe(pad, GST_PAD_PROBE_TYPE_BUFFER, onBuffer, &job, nullptr);
  gst_object_unref(pad);
  gst_object_unref(element);
  if (job.scene) {
    GstElement* src = gst_bin_get_by_name(GST_BIN(job.pipeline), "clip");
    GstAppSrcCallbacks cb = {};
    cb.need_data = needData;
    gst_app_src_set_callbacks(GST_APP_SRC(src), &cb, &job, nullptr);
    gst_object_unref(src);
  }

  job.loop = g_main_loop_new(nullptr, FALSE);
  GstBus* bus = gst_element_get_bus(job.pipeline);
  gst_bus_add_watch(bus, onBus, &job);
  gst_object_unref(bus);
  g_timeout_add(250, progress, &job);
  const gint64 start = g_get_monotonic_time();
  gst_element_set_state(job.pipeline, GST_STATE_PLAYING);
  g_main_loop_run(job.loop);
  g_main_loop_unref(job.loop);
  job.loop = nullptr;
  const double seconds = (g_get_monotonic_time() - start) / 1e6;
  gst_element_set_state(job.pipeline, GST_STATE_NULL);
  gst_object_unref(job.pipeline);
  if (job.failed) return 1;

  if (!writeTrack(job, track.c_str())) {
    g_printerr("could not write %s\n", track.c_str());
    return 1;
  }
  g_printerr("\r%" G_GUINT64_FORMAT " frames in %.1f s -> %s, %s\n", job.frames.load(), seconds,
             output.c_str(), track.c_str());
  const bool tracked = std::any_of(job.rows.begin(), job.rows.end(),
                                   [](const Row& r) { return r.has_track; });
  if (!tracked) {
    g_printerr("nothing was tracked: the target box %s never held a track in %s (see the "
               "warnings above).\n", roi.c_str(), o.input ? o.input : "the generated clip");
    return 3;
  }
  if (job.scene) {  // the generated clip has a ground truth: say how it went
    int inside = 0, scored = 0;
    double error = 0.0;
    for (const Row& r : job.rows) {
      if (!r.has_track || r.frame == 0) continue;
      const cv::Rect2d b = job.scene->box(int(r.frame));
      const cv::Point2d truth(b.x + b.width / 2, b.y + b.height / 2);
      error += std::hypot(r.cx - truth.x, r.cy - truth.y);
      inside += b.contains(cv::Point2d(r.cx, r.cy));
      ++scored;
    }
    if (scored)
      printf("generated clip: centre inside the object on %d of %d frames (%.1f%%), mean "
             "centre error %.2f px\n", inside, scored, 100.0 * inside / scored, error / scored);
  }
  return 0;
}
