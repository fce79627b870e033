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
#include <cstring>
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
  gchar* codec = nullptr;
  gint frames = 300;
  gint bitrate = 2000;  // kbit/s: vp8enc's own default (256) is blocky at 640x480
  gboolean quiet = FALSE;
  Options() = default;
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;
  ~Options() {  // GOption hands over newly allocated strings
    for (gchar* s : {input, roi, output, track, tracker, codec}) g_free(s);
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
  if (g_str_has_suffix(path, ".txt")) {
    // MOTChallenge's result format (frames and pixels from 1), the tracks not lost: what
    // its devkit and py-motmetrics read.
    for (const Row& r : job.rows)
      if (r.has_track && !r.lost)
        fprintf(f, "%" G_GUINT64_FORMAT ",%d,%g,%g,%g,%g,%.4f,-1,-1,-1\n", r.frame + 1, r.id,
                r.x + 1, r.y + 1, r.w, r.h, r.confidence);
    fclose(f);
    return true;
  }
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

// The encoder and muxer for `output`, chosen by its extension; "" with `why` set when there
// is none.
std::string encoderFor(const std::string& output, const char* codec, int kbps, std::string* why) {
  gchar* lower = g_ascii_strdown(output.c_str(), -1);
  const std::string name = lower;
  g_free(lower);
  auto has = [](const char* factory) {
    GstElementFactory* f = gst_element_factory_find(factory);
    if (f) gst_object_unref(f);
    return f != nullptr;
  };
  const std::string want = codec ? codec : "";
  if (!want.empty() && want != "vp8" && want != "vp9" && want != "h264") {
    *why = "--codec " + want + ": expected vp8, vp9 or h264";
    return "";
  }
  const bool webm = g_str_has_suffix(name.c_str(), ".webm"), mkv = g_str_has_suffix(name.c_str(), ".mkv");
  if (webm || mkv) {
    if (!want.empty() && want != "vp8" && want != "vp9") {
      *why = "--codec " + want + " does not go in " + (webm ? "WebM" : "Matroska") +
             ": use vp8 or vp9";
      return "";
    }
    const std::string enc = want == "vp9" ? "vp9enc" : "vp8enc";
    if (!has(enc.c_str())) {
      *why = enc + " is not installed (Debian: apt-get install gstreamer1.0-plugins-good)";
      return "";
    }
    return enc + " deadline=1 cpu-used=8 target-bitrate=" + std::to_string(kbps * 1000) + " ! " +
           (webm ? "webmmux" : "matroskamux");
  }
  if (g_str_has_suffix(name.c_str(), ".mp4")) {
    if (!want.empty() && want != "h264") {
      *why = "--codec " + want + " does not go in MP4 here: use h264 (or write .webm)";
      return "";
    }
    if (!has("x264enc")) {
      *why = "writing " + output + " (MP4, H.264) needs x264enc, from Debian's "
             "gstreamer1.0-plugins-ugly (apt-get install gstreamer1.0-plugins-ugly); or "
             "write .webm";
      return "";
    }
    return "x264enc speed-preset=veryfast bitrate=" + std::to_string(kbps) +
           " ! video/x-h264,profile=high ! mp4mux";
  }
  *why = "the container follows the output's extension: .webm (VP8 or VP9), .mkv (VP8 or "
         "VP9) or .mp4 (H.264), not " + output;
  return "";
}

// Whether every property of the --tracker line is one the element has, with a value it
// takes as given (GLib would only warn, and keep the default, for one out of range).
bool checkTracker(const std::string& line, std::string* why) {
  gchar** argv = nullptr;
  GError* err = nullptr;
  if (!g_shell_parse_argv(line.c_str(), nullptr, &argv, &err)) {
    *why = err->message;
    g_error_free(err);
    return false;
  }
  GstElement* element = gst_element_factory_make(argv[0], nullptr);
  bool ok = element != nullptr;
  if (!ok) *why = std::string("no element \"") + argv[0] + "\"";
  // A tracker takes its target as roi (the line gets one); identity and the like do not.
  if (ok && !g_object_class_find_property(G_OBJECT_GET_CLASS(element), "roi")) {
    *why = std::string(argv[0]) + " is not a tracker: it has no roi property";
    ok = false;
  }
  for (int i = 1; ok && argv[i]; ++i) {
    const gchar* eq = strchr(argv[i], '=');
    const std::string key = eq ? std::string(argv[i], size_t(eq - argv[i])) : std::string(argv[i]);
    GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(element), key.c_str());
    if (!eq || !spec) {
      *why = std::string(argv[0]) + " has no property \"" + key + "\" (gst-inspect-1.0 " +
             argv[0] + " lists them)";
      ok = false;
      break;
    }
    GValue v = G_VALUE_INIT;
    g_value_init(&v, G_PARAM_SPEC_VALUE_TYPE(spec));
    if (!gst_value_deserialize(&v, eq + 1)) {
      *why = "property " + key + ": \"" + (eq + 1) + "\" is not a " +
             g_type_name(G_PARAM_SPEC_VALUE_TYPE(spec));
      ok = false;
    } else if (g_param_value_validate(spec, &v)) {
      *why = "property " + key + ": " + (eq + 1) + " is out of its range (gst-inspect-1.0 " +
             argv[0] + " gives it)";
      ok = false;
    }
    g_value_unset(&v);
  }
  if (element) gst_object_unref(element);
  g_strfreev(argv);
  return ok;
}

// Warnings the tracker posted about its settings when it joined the pipeline (a refused or
// adjusted value): printed; false when there was one.
bool settingsAccepted(GstElement* pipeline, GstElement* tracker) {
  GstBus* bus = gst_element_get_bus(pipeline);
  bool ok = true;
  while (GstMessage* m = gst_bus_pop_filtered(bus, GST_MESSAGE_WARNING)) {
    GError* err = nullptr;
    gst_message_parse_warning(m, &err, nullptr);
    if (GST_MESSAGE_SRC(m) == GST_OBJECT(tracker) && err->domain == GST_RESOURCE_ERROR &&
        err->code == GST_RESOURCE_ERROR_SETTINGS) {
      g_printerr("--tracker: %s\n", err->message);
      ok = false;
    } else {
      g_printerr("warning from %s: %s\n", GST_OBJECT_NAME(GST_MESSAGE_SRC(m)), err->message);
    }
    g_error_free(err);
    gst_message_unref(m);
  }
  gst_object_unref(bus);
  return ok;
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
       "Annotated video; its extension picks the container: .webm, .mkv (VP8, or VP9 with "
       "--codec vp9) or .mp4 (H.264, needs x264enc) (default: out/render.webm)", "FILE"},
      {"bitrate", 'b', 0, G_OPTION_ARG_INT, &o.bitrate,
       "Video bitrate in kbit/s, 50..100000 (2000)", "KBPS"},
      {"codec", 'c', 0, G_OPTION_ARG_STRING, &o.codec, "vp8, vp9 or h264 (by the extension)",
       "CODEC"},
      {"track", 't', 0, G_OPTION_ARG_STRING, &o.track,
       "Track file: .csv, .json, or .txt for MOTChallenge's result format (default: "
       "out/track.csv)", "FILE"},
      {"tracker", 'e', 0, G_OPTION_ARG_STRING, &o.tracker,
       "Tracker element with properties (default: \"swarmtrack draw=box+centroid+particles+trails\")",
       "ELEMENT"},
      {"frames", 'n', 0, G_OPTION_ARG_INT, &o.frames,
       "Frames of the generated clip, 1..1000000 (300)", "N"},
      {"quiet", 'q', 0, G_OPTION_ARG_NONE, &o.quiet,
       "Print nothing but warnings and errors", nullptr},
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
  if (argc > 1) {
    g_printerr("unexpected argument \"%s\" (see --help)\n", argv[1]);
    return 2;
  }
  if (o.frames < 1 || o.frames > 1000000) {
    g_printerr("--frames %d: give a number of frames from 1 to 1000000\n", o.frames);
    return 2;
  }
  if (o.bitrate < 50 || o.bitrate > 100000) {
    g_printerr("--bitrate %d: give kbit/s from 50 to 100000\n", o.bitrate);
    return 2;
  }
  // Not installed nor on GST_PLUGIN_PATH: use the linked-in elements.
  if (!gst_element_factory_find("swarmtrack"))
    gst_element_register(nullptr, "swarmtrack", GST_RANK_NONE, GST_TYPE_SWARMTRACK);
  if (!gst_element_factory_find("ragdolltrack"))
    gst_element_register(nullptr, "ragdolltrack", GST_RANK_NONE, GST_TYPE_RAGDOLLTRACK);

  const std::string output = o.output ? o.output : "out/render.webm";
  const std::string track = o.track ? o.track : "out/track.csv";
  const std::string tracker = o.tracker ? o.tracker
                                        : "swarmtrack draw=box+ids+centroid+particles+trails";
  std::string why;
  const std::string encoder = encoderFor(output, o.codec, o.bitrate, &why);
  if (encoder.empty()) {
    g_printerr("-o %s: %s\n", output.c_str(), why.c_str());
    return 2;
  }
  if (!g_str_has_suffix(track.c_str(), ".csv") && !g_str_has_suffix(track.c_str(), ".json") &&
      !g_str_has_suffix(track.c_str(), ".txt")) {
    g_printerr("--track %s: the track file is .csv, .json or .txt (MOTChallenge)\n",
               track.c_str());
    return 2;
  }
  if (!checkTracker(tracker, &why)) {
    g_printerr("--tracker \"%s\": %s\n", tracker.c_str(), why.c_str());
    return 2;
  }
  for (const std::string& p : {output, track}) {
    gchar* dir = g_path_get_dirname(p.c_str());
    g_mkdir_with_parents(dir, 0755);
    g_free(dir);
  }

  std::string roi = o.roi ? o.roi : "";
  std::vector<cv::Rect2d> boxes;
  if (!roi.empty() && !swarmtrack::parseRois(roi.c_str(), &boxes, &why)) {
    g_printerr("--roi \"%s\": %s. Give the target as x,y,w,h in pixels (several separated "
               "by \";\").\n", roi.c_str(), why.c_str());
    return 2;
  }
  std::string source;
  if (o.input) {
    if (!gst_uri_is_valid(o.input) && !g_file_test(o.input, G_FILE_TEST_EXISTS)) {
      g_printerr("--input %s: no such file or folder\n", o.input);
      return 2;
    }
    source = sourceFor(o.input);
    if (roi.empty()) roi = otbFirstBox(o.input);
    if (roi.empty()) {
      g_printerr("--roi x,y,w,h is needed: which object should be tracked in %s?\n", o.input);
      return 2;
    }
  } else {
    job.scene = std::make_unique<swarmtrack::SyntheticScene>(cv::Size(640, 480),
                                                             cv::Size(64, 64), 11);
    if (roi.empty()) {  // the generated object, unless the user chose another box
      const cv::Rect2d b = job.scene->box(0);
      gchar* s = g_strdup_printf("%.0f,%.0f,%.0f,%.0f", b.x, b.y, b.width, b.height);
      roi = s;
      g_free(s);
    }
    source = "appsrc name=clip format=time is-live=false "
             "caps=video/x-raw,format=BGR,width=640,height=480,framerate=30/1";
    if (!o.quiet)
      g_printerr("no --input: tracking a generated %d-frame clip, target %s\n", o.frames,
                 roi.c_str());
  }

  gchar* launch = g_strdup_printf(
      "%s ! videoconvert ! %s name=tracker roi=\"%s\" ! videoconvert ! %s ! "
      "filesink location=\"%s\"",
      source.c_str(), tracker.c_str(), roi.c_str(), encoder.c_str(), output.c_str());
  job.pipeline = gst_parse_launch(launch, &err);
  g_free(launch);
  if (!job.pipeline || err) {
    g_printerr("could not build the pipeline: %s\n", err ? err->message : "?");
    return 1;
  }
  GstElement* element = gst_bin_get_by_name(GST_BIN(job.pipeline), "tracker");
  job.roi_type = GST_OBJECT_NAME(gst_element_get_factory(element));
  // Settings the element refused or adjusted are posted when it joins the pipeline: a run
  // with other settings than asked for would mislead.
  gst_element_set_state(job.pipeline, GST_STATE_READY);
  if (!settingsAccepted(job.pipeline, element)) {
    gst_element_set_state(job.pipeline, GST_STATE_NULL);
    gst_object_unref(element);
    gst_object_unref(job.pipeline);
    return 2;
  }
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
  if (!o.quiet)
    g_printerr("\r%" G_GUINT64_FORMAT " frames in %.1f s -> %s, %s\n", job.frames.load(),
               seconds, output.c_str(), track.c_str());
  const bool tracked = std::any_of(job.rows.begin(), job.rows.end(),
                                   [](const Row& r) { return r.has_track; });
  if (!tracked) {
    g_printerr("nothing was tracked: the target box %s never held a track in %s (see the "
               "warnings above).\n", roi.c_str(), o.input ? o.input : "the generated clip");
    return 3;
  }
  // The generated clip has a ground truth, for its object: say how that went (a --roi
  // elsewhere tracks something else).
  if (job.scene && !o.quiet && !o.roi) {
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
