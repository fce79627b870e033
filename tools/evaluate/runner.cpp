#include "runner.h"

#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>

#include "gst/swarmtrack/particlemeta.h"
#include "camshift_tracker.h"

namespace swarmtrack::eval {

namespace {

// Upscaled frames (seq.scale > 1) keep their format: bilinear videoscale to the first
// image's size times the scale.
// The caps fields that upscale a sequence scaled by scaledBy() (after a videoscale), or none.
std::string upscaledSize(const Sequence& seq) {
  if (seq.scale <= 1) return "";
  const std::string path = cv::format("%s/img/%04d.jpg", seq.dir.c_str(), seq.first);
  const cv::Mat first = cv::imread(path);
  if (first.empty()) {  // the truth is scaled already: never score unscaled frames against it
    g_printerr("cannot read %s to upscale its sequence\n", path.c_str());
    std::exit(1);
  }
  return ",width=" + std::to_string(first.cols * seq.scale) +
         ",height=" + std::to_string(first.rows * seq.scale);
}

// The decoded frames, gray or not, upscaled or not, in the format asked: one caps filter for
// size and format (gst-launch takes no caps filter straight after another).
std::string source(const Sequence& seq, const Input& input) {
  const std::string size = upscaledSize(seq);
  const std::string format = input.format.empty() ? "" : ",format=" + input.format;
  std::string caps;
  if (!size.empty()) caps = " ! videoscale";
  if (!size.empty() || !format.empty()) caps += " ! video/x-raw" + size + format;
  return "multifilesrc location=\"" + seq.dir + "/img/%04d.jpg\" index=" +
         std::to_string(seq.first) + " start-index=" + std::to_string(seq.first) +
         " caps=image/jpeg,framerate=30/1 ! jpegdec ! videoconvert" +
         (input.gray ? " ! video/x-raw,format=GRAY8 ! videoconvert" : "") + caps + " ! queue";
}

// The factory of the element named first in `line` (unref it), or null.
GstElementFactory* factoryOf(const std::string& line) {
  return gst_element_factory_find(line.substr(0, line.find(' ')).c_str());
}

// Whether the element named first in `line` takes raw video in `format` on its sink pad.
bool takesFormat(const std::string& line, const std::string& format) {
  GstElementFactory* f = factoryOf(line);
  if (!f) return false;
  GstCaps* want = gst_caps_from_string(("video/x-raw,format=" + format).c_str());
  bool takes = false;
  for (const GList* t = gst_element_factory_get_static_pad_templates(f); t; t = t->next) {
    auto* tmpl = static_cast<GstStaticPadTemplate*>(t->data);
    if (tmpl->direction != GST_PAD_SINK) continue;
    GstCaps* caps = gst_static_pad_template_get_caps(tmpl);
    takes = takes || gst_caps_can_intersect(caps, want);
    gst_caps_unref(caps);
  }
  gst_caps_unref(want);
  gst_object_unref(f);
  return takes;
}

// Whether the element named first in `line` has property `name`.
bool hasProperty(const std::string& line, const char* name) {
  GstElementFactory* f = factoryOf(line);
  if (!f) return false;
  GstElement* e = gst_element_factory_create(f, nullptr);
  const bool has = e && g_object_class_find_property(G_OBJECT_GET_CLASS(e), name);
  if (e) gst_object_unref(e);
  gst_object_unref(f);
  return has;
}

}  // namespace

std::string withInitialBox(const std::string& tracker, const cv::Rect2d& b) {
  gchar* s;
  if (!hasProperty(tracker, "roi") && !hasProperty(tracker, "object-initial-x"))
    return tracker;  // not a tracker (identity, as the cost floor)
  if (hasProperty(tracker, "object-initial-x"))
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

Report reportOf(GstBuffer* buf) {
  Report r;
  GstVideoRegionOfInterestMeta* roi = gst_buffer_get_video_region_of_interest_meta(buf);
  if (!roi) return r;
  r.reported = true;
  // ROI meta holds unsigned coordinates: a box reaching past the left or top edge (cvtracker
  // reports those) arrives wrapped round, near 2^32. Read it as the signed value it was.
  r.box = cv::Rect2d(gint32(roi->x), gint32(roi->y), roi->w, roi->h);
  r.centre = (r.box.tl() + r.box.br()) * 0.5;
  if (GstStructure* s = gst_video_region_of_interest_meta_get_param(roi, "tracking")) {
    gboolean lost = FALSE;
    gst_structure_get_double(s, "centre-x", &r.centre.x);
    gst_structure_get_double(s, "centre-y", &r.centre.y);
    gst_structure_get_boolean(s, "lost", &lost);
    gst_structure_get_double(s, "confidence", &r.confidence);
    r.lost = lost;
  }
  r.size = enclosingRadius(r.box);
  GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta(buf);
  if (pm && pm->n_links > 0) {  // a ragdoll: its size is the furthest particle (6.2)
    r.size = 0.0;
    for (guint i = 0; i < pm->n_particles; ++i)
      r.size = std::max(r.size, std::hypot(pm->particles[i].x - r.centre.x,
                                           pm->particles[i].y - r.centre.y));
  }
  return r;
}

namespace {

struct Probe {
  gint64 entered = 0;
  double busy_us = 0.0;
  std::vector<Report>* reports;
};

GstPadProbeReturn enter(GstPad*, GstPadProbeInfo*, gpointer data) {
  static_cast<Probe*>(data)->entered = g_get_monotonic_time();
  return GST_PAD_PROBE_OK;
}

GstPadProbeReturn leave(GstPad*, GstPadProbeInfo* info, gpointer data) {
  Probe* p = static_cast<Probe*>(data);
  p->busy_us += double(g_get_monotonic_time() - p->entered);
  p->reports->push_back(reportOf(GST_PAD_PROBE_INFO_BUFFER(info)));
  return GST_PAD_PROBE_OK;
}

}  // namespace

std::string probeTracker(GstElement* pipeline, GstPadProbeCallback on_sink,
                         GstPadProbeCallback on_src, gpointer data) {
  GstElement* el = gst_bin_get_by_name(GST_BIN(pipeline), "tracker");
  const std::string factory = GST_OBJECT_NAME(gst_element_get_factory(el));
  GstPad* sink = gst_element_get_static_pad(el, "sink");
  GstPad* src = gst_element_get_static_pad(el, "src");
  gst_pad_add_probe(sink, GST_PAD_PROBE_TYPE_BUFFER, on_sink, data, nullptr);
  gst_pad_add_probe(src, GST_PAD_PROBE_TYPE_BUFFER, on_src, data, nullptr);
  gst_object_unref(sink);
  gst_object_unref(src);
  gst_object_unref(el);
  return factory;
}

bool playToEnd(GstElement* pipeline, std::string* error) {
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  GstBus* bus = gst_element_get_bus(pipeline);
  GstMessage* msg = gst_bus_timed_pop_filtered(
      bus, GST_CLOCK_TIME_NONE, GstMessageType(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  const bool ok = GST_MESSAGE_TYPE(msg) == GST_MESSAGE_EOS;
  if (!ok) {
    GError* e;
    gst_message_parse_error(msg, &e, nullptr);
    *error = e->message;
    g_error_free(e);
  }
  gst_message_unref(msg);
  gst_object_unref(bus);
  gst_element_set_state(pipeline, GST_STATE_NULL);
  return ok;
}

namespace {

Run runElement(const Sequence& seq, const std::string& tracker, const Input& input) {
  Run run;
  // A tracker that cannot take the format (cvtracker: RGB only) gets the same frames converted.
  const bool convert = !input.format.empty() && !takesFormat(tracker, input.format);
  const std::string launch = source(seq, input) + (convert ? " ! videoconvert" : "") + " ! " +
                             withInitialBox(tracker, seq.truth[0]) +
                             " name=tracker ! fakesink sync=false";
  GError* err = nullptr;
  GstElement* pipeline = gst_parse_launch(launch.c_str(), &err);
  if (!pipeline || err) {
    run.error = err ? err->message : "cannot build the pipeline";
    if (err) g_error_free(err);
    if (pipeline) gst_object_unref(pipeline);
    return run;
  }
  Probe probe{0, 0.0, &run.reports};
  probeTracker(pipeline, enter, leave, &probe);
  run.ok = playToEnd(pipeline, &run.error);
  gst_object_unref(pipeline);
  run.ms_per_frame = run.reports.empty() ? 0.0 : probe.busy_us / run.reports.size() / 1000.0;
  return run;
}

Run runCamShift(const Sequence& seq, const Input& input) {
  Run run;
  const std::string launch =
      source(seq, input) + " ! videoconvert ! video/x-raw,format=BGR ! appsink name=sink sync=false";
  GstElement* pipeline = gst_parse_launch(launch.c_str(), nullptr);
  GstElement* sink = gst_bin_get_by_name(GST_BIN(pipeline), "sink");
  CamShiftTracker tracker;
  gst_element_set_state(pipeline, GST_STATE_PLAYING);
  double busy_us = 0.0;
  cv::Mat bgr;
  while (GstSample* sample = gst_app_sink_pull_sample(GST_APP_SINK(sink))) {
    GstVideoInfo info;
    gst_video_info_from_caps(&info, gst_sample_get_caps(sample));
    GstVideoFrame frame;
    gst_video_frame_map(&frame, &info, gst_sample_get_buffer(sample), GST_MAP_READ);
    const cv::Mat view(info.height, info.width, CV_8UC3, GST_VIDEO_FRAME_PLANE_DATA(&frame, 0),
                       GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0));
    const gint64 start = g_get_monotonic_time();
    Report r;
    r.reported = true;
    if (run.reports.empty()) {
      tracker.init(view, seq.truth[0]);
      r.box = seq.truth[0];
      r.centre = (r.box.tl() + r.box.br()) * 0.5;
    } else {
      const Estimate e = tracker.update(view);
      r.box = e.box;
      r.centre = e.centre;
      r.lost = e.lost;
      r.confidence = e.confidence;
    }
    busy_us += double(g_get_monotonic_time() - start);
    r.size = enclosingRadius(r.box);
    run.reports.push_back(r);
    gst_video_frame_unmap(&frame);
    gst_sample_unref(sample);
  }
  gst_element_set_state(pipeline, GST_STATE_NULL);
  gst_object_unref(sink);
  gst_object_unref(pipeline);
  run.ok = !run.reports.empty();
  run.ms_per_frame = run.ok ? busy_us / run.reports.size() / 1000.0 : 0.0;
  return run;
}

}  // namespace

Run runTracker(const Sequence& seq, const std::string& tracker, const Input& input) {
  return tracker == "camshift" ? runCamShift(seq, input) : runElement(seq, tracker, input);
}

std::string jsonString(const std::string& s) {
  gchar* e = g_strescape(s.c_str(), nullptr);
  std::string out = std::string("\"") + e + "\"";
  g_free(e);
  return out;
}

}  // namespace swarmtrack::eval
