#include "track_output.h"

#include <algorithm>

#include "gst/swarmtrack/particlemeta.h"

namespace swarmtrack {

void attachTrackMeta(GstBuffer* buf, const char* name, const Track& t, cv::Size size) {
  const Estimate& e = t.estimate;
  // Rounded edges (not origin and size apart), so the box never reaches past the frame.
  auto span = [](double lo, double length, int limit, guint* start, guint* extent) {
    const long a = std::clamp(std::lround(lo), 0L, long(limit) - 1);
    const long b = std::clamp(std::lround(lo + length), a + 1, long(limit));
    *start = guint(a);
    *extent = guint(b - a);
  };
  guint x, y, w, h;
  span(e.box.x, e.box.width, size.width, &x, &w);
  span(e.box.y, e.box.height, size.height, &y, &h);
  GstVideoRegionOfInterestMeta* roi = gst_buffer_add_video_region_of_interest_meta(buf, name, x, y, w, h);
  roi->id = gint(t.id);
  roi->parent_id = t.parent_id >= 0 ? t.parent_id : -1;  // the meta's 0 could be a real id
  gst_video_region_of_interest_meta_add_param(
      roi, gst_structure_new("tracking", "confidence", G_TYPE_DOUBLE, e.confidence, "lost",
                             G_TYPE_BOOLEAN, gboolean(e.lost), "centre-x", G_TYPE_DOUBLE,
                             e.centre.x, "centre-y", G_TYPE_DOUBLE, e.centre.y, "velocity-x",
                             G_TYPE_DOUBLE, e.velocity.x, "velocity-y", G_TYPE_DOUBLE,
                             e.velocity.y, "dispersion", G_TYPE_DOUBLE, e.dispersion, "age",
                             G_TYPE_UINT, guint(t.age), "hits", G_TYPE_UINT, guint(t.hits),
                             NULL));

  GstSwarmtrackParticleMeta* pm = gst_buffer_add_swarmtrack_particle_meta(
      buf, t.id, guint(t.particles.size()), guint(t.links.size()));
  pm->estimate = {e.confidence, gboolean(e.lost), e.centre.x, e.centre.y,
                  e.velocity.x, e.velocity.y, e.dispersion};
  pm->x = x;
  pm->y = y;
  pm->width = w;
  pm->height = h;
  for (size_t i = 0; i < t.particles.size(); ++i) {
    const auto& p = t.particles[i];
    pm->particles[i] = {p.x, p.y, p.weight, p.mass};
  }
  for (size_t i = 0; i < t.links.size(); ++i) {
    const auto& l = t.links[i];
    pm->links[i] = {l.a, l.b, l.rest, l.strain};
  }
}

void postTrack(GstBaseTransform* trans, GstBuffer* buf, const char* element, const Track& t,
               const char* event, const char* reason) {
  const GstClockTime pts = buf ? GST_BUFFER_PTS(buf) : GST_CLOCK_TIME_NONE;
  const GstSegment* seg = &trans->segment;
  const Estimate& e = t.estimate;
  gchar* name = event ? g_strdup_printf("%s-%s", element, event) : g_strdup(element);
  GstStructure* s = gst_structure_new(
      name, "timestamp", G_TYPE_UINT64, pts, "stream-time", G_TYPE_UINT64,
      gst_segment_to_stream_time(seg, GST_FORMAT_TIME, pts), "running-time", G_TYPE_UINT64,
      gst_segment_to_running_time(seg, GST_FORMAT_TIME, pts), "track-id", G_TYPE_UINT, t.id,
      "x", G_TYPE_DOUBLE, e.box.x, "y", G_TYPE_DOUBLE, e.box.y, "width", G_TYPE_DOUBLE,
      e.box.width, "height", G_TYPE_DOUBLE, e.box.height, "centre-x", G_TYPE_DOUBLE, e.centre.x,
      "centre-y", G_TYPE_DOUBLE, e.centre.y, "confidence", G_TYPE_DOUBLE, e.confidence, "lost",
      G_TYPE_BOOLEAN, gboolean(e.lost), NULL);
  if (reason) gst_structure_set(s, "reason", G_TYPE_STRING, reason, NULL);
  g_free(name);
  gst_element_post_message(GST_ELEMENT(trans), gst_message_new_element(GST_OBJECT(trans), s));
}

void readDetections(GstBuffer* buf, GQuark type, cv::Size size, std::vector<Detection>& out) {
  out.clear();
  if (!type) return;
  const cv::Rect2d frame(0, 0, size.width, size.height);
  gpointer state = nullptr;
  while (GstMeta* m = gst_buffer_iterate_meta_filtered(buf, &state,
                                                       GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
    const auto* d = reinterpret_cast<GstVideoRegionOfInterestMeta*>(m);
    if (d->roi_type != type) continue;
    const cv::Rect2d box = cv::Rect2d(d->x, d->y, d->w, d->h) & frame;
    if (box.width >= 1 && box.height >= 1) out.push_back({d->id, box});
  }
}

}  // namespace swarmtrack
