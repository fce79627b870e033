// swarmtrack-bench: the cost per frame of one tracker element on generated I420 frames, timed
// inside the element (pad probes), so producing the frames is left out. One configuration per
// run; bench/run.py runs them all, each in its own process (peak memory per configuration).
// Prints one JSON line.
#include <gst/app/gstappsrc.h>
#include <gst/gst.h>
#include <gst/video/video.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "runner.h"
#include "synthetic_scene.h"

namespace {

struct Bench {
  swarmtrack::SyntheticScene* scene = nullptr;
  int frames = 0, pushed = 0;
  cv::Mat bgr, yuv;
  gint64 entered = 0;
  std::vector<double> costs_us;
  // With --detect-every: the detector's boxes on its frames (the object's, then the patches').
  int detect_every = 0;
  std::vector<cv::Rect2d> patches;
};

void addDetection(GstBuffer* buf, const cv::Rect2d& r) {
  gst_buffer_add_video_region_of_interest_meta(buf, "det", guint(r.x), guint(r.y),
                                               guint(r.width), guint(r.height));
}

void needData(GstAppSrc* src, guint, gpointer data) {
  Bench* b = static_cast<Bench*>(data);
  if (b->pushed >= b->frames) {
    gst_app_src_end_of_stream(src);
    return;
  }
  b->scene->render(b->pushed, b->bgr);
  cv::cvtColor(b->bgr, b->yuv, cv::COLOR_BGR2YUV_I420);
  GstBuffer* buf = gst_buffer_new_memdup(b->yuv.data, b->yuv.total());
  GST_BUFFER_PTS(buf) = gst_util_uint64_scale(b->pushed, GST_SECOND, 30);
  GST_BUFFER_DURATION(buf) = GST_SECOND / 30;
  if (b->detect_every > 0 && b->pushed % b->detect_every == 0) {
    addDetection(buf, b->scene->box(b->pushed));
    for (const cv::Rect2d& r : b->patches) addDetection(buf, r);
  }
  b->pushed++;
  gst_app_src_push_buffer(src, buf);
}

GstPadProbeReturn enter(GstPad*, GstPadProbeInfo*, gpointer data) {
  static_cast<Bench*>(data)->entered = g_get_monotonic_time();
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn leave(GstPad*, GstPadProbeInfo*, gpointer data) {
  Bench* b = static_cast<Bench*>(data);
  b->costs_us.push_back(double(g_get_monotonic_time() - b->entered));
  return GST_PAD_PROBE_OK;
}

}  // namespace

int main(int argc, char** argv) {
  gchar* tracker = nullptr;
  gint width = 640, height = 480, target = 64, frames = 150, threads = 0, targets = 1, away = -1;
  gint detect_every = 0;
  GOptionEntry entries[] = {
      {"tracker", 't', 0, G_OPTION_ARG_STRING, &tracker, "Element line (default swarmtrack)", "E"},
      {"width", 'w', 0, G_OPTION_ARG_INT, &width, "Frame width (640)", "W"},
      {"height", 'h', 0, G_OPTION_ARG_INT, &height, "Frame height (480)", "H"},
      {"target", 's', 0, G_OPTION_ARG_INT, &target, "Target side in pixels (64)", "S"},
      {"frames", 'n', 0, G_OPTION_ARG_INT, &frames, "Frames (150; the first 10 are not timed)", "N"},
      {"threads", 'j', 0, G_OPTION_ARG_INT, &threads, "OpenCV threads (0: all cores)", "J"},
      {"targets", 'k', 0, G_OPTION_ARG_INT, &targets,
       "Targets: the moving object, then patches of the background on a grid (1)", "K"},
      {"away", 'a', 0, G_OPTION_ARG_INT, &away,
       "The object leaves at this frame for good, and only frames from 20 after are timed: "
       "the cost of a lost track (-1: it stays)", "A"},
      {"detect-every", 'd', 0, G_OPTION_ARG_INT, &detect_every,
       "The targets come from a detector run every K frames (their boxes as upstream ROI meta, "
       "roi-from=det detection-interval=K) instead of roi (0: roi)", "K"},
      {nullptr, 0, 0, G_OPTION_ARG_NONE, nullptr, nullptr, nullptr}};
  GOptionContext* ctx = g_option_context_new("- cost per frame of a tracker element");
  g_option_context_add_main_entries(ctx, entries, nullptr);
  g_option_context_add_group(ctx, gst_init_get_option_group());
  GError* err = nullptr;
  if (!g_option_context_parse(ctx, &argc, &argv, &err)) {
    g_printerr("%s\n", err->message);
    return 2;
  }
  const std::string line = tracker ? tracker : "swarmtrack";
  if (threads > 0) cv::setNumThreads(threads);

  swarmtrack::SyntheticScene scene({width, height}, {target, target}, 5);
  scene.setNoise(0.0);  // rendering time is not what is measured; keep it short
  // The same motion in pixels at every frame size (the path's amplitude grows with the frame).
  scene.setSpeed(std::max(1.0, 640.0 - target) / std::max(1.0, double(width - target)));
  if (away >= 0) scene.hide(away, 1 << 30);
  const size_t untimed = away >= 0 ? size_t(away) + 20 : 10;
  Bench bench;
  bench.scene = &scene;
  bench.frames = frames;
  const cv::Rect2d b = scene.box(0);
  std::string element = swarmtrack::eval::withInitialBox(line, b);
  // The object, then target-sized boxes spread over the frame.
  std::string roi = cv::format("%.1f,%.1f,%.1f,%.1f", b.x, b.y, b.width, b.height);
  const int cols = int(std::ceil(std::sqrt(double(std::max(1, targets - 1)))));
  for (int k = 0; k < targets - 1; ++k) {
    const double x = std::max(0.0, (k % cols + 0.5) * width / cols - target / 2.0);
    const double y = std::max(0.0, (k / cols + 0.5) * height / cols - target / 2.0);
    roi += cv::format(";%.1f,%.1f,%d,%d", x, y, target, target);
    bench.patches.emplace_back(x, y, target, target);
  }
  if (detect_every > 0) {
    bench.detect_every = detect_every;
    element = line + cv::format(" roi-from=det detection-interval=%d max-targets=%d", detect_every,
                                std::max(16, targets));
  } else if (targets > 1) {
    element = line + " roi=\"" + roi + "\"";
  }
  gchar* launch = g_strdup_printf(
      "appsrc name=src format=time caps=video/x-raw,format=I420,width=%d,height=%d,framerate=30/1"
      " ! videoconvert ! %s name=tracker ! fakesink sync=false",
      width, height, element.c_str());
  GstElement* pipeline = gst_parse_launch(launch, &err);
  if (!pipeline || err) {
    g_printerr("cannot build \"%s\": %s\n", launch, err ? err->message : "?");
    return 1;
  }
  GstElement* src = gst_bin_get_by_name(GST_BIN(pipeline), "src");
  GstAppSrcCallbacks cb = {};
  cb.need_data = needData;
  gst_app_src_set_callbacks(GST_APP_SRC(src), &cb, &bench, nullptr);
  GstElement* el = gst_bin_get_by_name(GST_BIN(pipeline), "tracker");
  GstPad* sink = gst_element_get_static_pad(el, "sink");
  GstPad* srcpad = gst_element_get_static_pad(el, "src");
  gst_pad_add_probe(sink, GST_PAD_PROBE_TYPE_BUFFER, enter, &bench, nullptr);
  gst_pad_add_probe(srcpad, GST_PAD_PROBE_TYPE_BUFFER, leave, &bench, nullptr);
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstBus* bus = gst_element_get_bus(pipeline);
  GstMessage* msg = gst_bus_timed_pop_filtered(
      bus, GST_CLOCK_TIME_NONE, GstMessageType(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  const bool ok = GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS;
  gst_message_unref(msg);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  if (!ok || bench.costs_us.size() <= untimed) {
    g_printerr("\"%s\" did not run\n", line.c_str());
    return 1;
  }
  std::vector<double> timed(bench.costs_us.begin() + long(untimed), bench.costs_us.end());
  std::sort(timed.begin(), timed.end());
  double mean = 0;
  for (double v : timed) mean += v / timed.size();
  printf("{\"tracker\": \"%s\", \"width\": %d, \"height\": %d, \"target\": %d, \"threads\": %d, "
         "\"targets\": %d, \"away\": %d, \"detect_every\": %d, \"frames\": %zu, \"median_ms\": %.4f, \"mean_ms\": %.4f, \"p90_ms\": %.4f}\n",
         line.c_str(), width, height, target, threads ? threads : cv::getNumberOfCPUs(), targets,
         away, detect_every, timed.size(), timed[timed.size() / 2] / 1000.0, mean / 1000.0,
         timed[timed.size() * 9 / 10] / 1000.0);
  return 0;
}
