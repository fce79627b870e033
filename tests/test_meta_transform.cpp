#include <vector>
// The tracking metadata through other elements: copied by videoconvert, rescaled by
// videoscale (the particle meta by its own transform, the ROI meta by GstVideo's).
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gtest/gtest.h>

#include <cmath>

#include <gst/video/video.h>

#include "gst/swarmtrack/particlemeta.h"

TEST(ParticleMeta, RescaledByVideoscale) {
  gst_init(nullptr, nullptr);
  GstHarness* h = gst_harness_new("videoscale");
  gst_harness_set_src_caps_str(h, "video/x-raw,format=RGBx,width=320,height=240,framerate=30/1");
  gst_harness_set_sink_caps_str(h, "video/x-raw,format=RGBx,width=160,height=60,framerate=30/1");
  GstBuffer* in = gst_buffer_new_allocate(nullptr, 320 * 240 * 4, nullptr);
  gst_buffer_memset(in, 0, 0, 320 * 240 * 4);
  GstSwarmtrackParticleMeta* m = gst_buffer_add_swarmtrack_particle_meta(in, 7, 2, 1);
  m->particles[0] = {100.f, 40.f, 0.5f, 2.f};
  m->particles[1] = {300.f, 200.f, 1.f, 1.f};
  m->links[0] = {0, 1, 100.f, 0.1f};
  GstBuffer* out = gst_harness_push_and_pull(h, in);
  ASSERT_NE(out, nullptr);
  GstSwarmtrackParticleMeta* o = gst_buffer_get_swarmtrack_particle_meta(out);
  ASSERT_NE(o, nullptr) << "videoscale kept the meta";
  EXPECT_EQ(o->track_id, 7u);
  ASSERT_EQ(o->n_particles, 2u);
  EXPECT_FLOAT_EQ(o->particles[0].x, 50.f);  // x / 2
  EXPECT_FLOAT_EQ(o->particles[0].y, 10.f);  // y / 4
  EXPECT_FLOAT_EQ(o->particles[1].weight, 1.f);
  EXPECT_FLOAT_EQ(o->particles[0].mass, 2.f);
  ASSERT_EQ(o->n_links, 1u);
  EXPECT_FLOAT_EQ(o->links[0].strain, 0.1f);
  EXPECT_NEAR(o->links[0].rest, 100.f * std::sqrt(0.5 * 0.25), 1e-3);
  gst_buffer_unref(out);
  gst_harness_teardown(h);
}

namespace {
GstBuffer* trackedBuffer() {
  GstBuffer* in = gst_buffer_new_allocate(nullptr, 320 * 240 * 4, nullptr);
  gst_buffer_memset(in, 0, 0, 320 * 240 * 4);
  GstVideoRegionOfInterestMeta* roi =
      gst_buffer_add_video_region_of_interest_meta(in, "swarmtrack", 100, 50, 40, 30);
  roi->id = 3;
  gst_video_region_of_interest_meta_add_param(
      roi, gst_structure_new("tracking", "confidence", G_TYPE_DOUBLE, 0.8, NULL));
  GstSwarmtrackParticleMeta* m = gst_buffer_add_swarmtrack_particle_meta(in, 3, 1, 0);
  m->particles[0] = {110.f, 60.f, 0.5f, 1.f};
  m->estimate = {0.8, FALSE, 120.0, 65.0, 2.0, -1.0, 9.0};
  m->x = 100.0;
  m->y = 50.0;
  m->width = 40.0;
  m->height = 30.0;
  return in;
}

// trackedBuffer() (320x240 BGRx) through `chain` to a sink of `sink_caps`.
GstBuffer* through(const char* chain, const char* sink_caps) {
  gst_init(nullptr, nullptr);
  GstHarness* h = gst_harness_new_parse(chain);
  gst_harness_set_src_caps_str(h, "video/x-raw,format=BGRx,width=320,height=240,framerate=30/1");
  gst_harness_set_sink_caps_str(h, sink_caps);
  GstBuffer* out = gst_harness_push_and_pull(h, trackedBuffer());
  gst_harness_teardown(h);
  return out;
}
}  // namespace

// A format conversion keeps both metas (GStreamer 1.22's videoconvert drops the ROI meta's
// parameter structures: the particle meta carries the same estimate).
TEST(ParticleMeta, KeptWholeByVideoconvert) {
  GstBuffer* out =
      through("videoconvert", "video/x-raw,format=I420,width=320,height=240,framerate=30/1");
  ASSERT_NE(out, nullptr);
  GstVideoRegionOfInterestMeta* r = gst_buffer_get_video_region_of_interest_meta(out);
  ASSERT_NE(r, nullptr) << "the ROI meta was dropped";
  EXPECT_EQ(r->id, 3);
  EXPECT_EQ(r->x, 100u);
  GstSwarmtrackParticleMeta* o = gst_buffer_get_swarmtrack_particle_meta(out);
  ASSERT_NE(o, nullptr) << "the particle meta was dropped";
  EXPECT_FLOAT_EQ(o->particles[0].x, 110.f);
  EXPECT_DOUBLE_EQ(o->estimate.confidence, 0.8);
  EXPECT_DOUBLE_EQ(o->estimate.centre_x, 120.0);
  EXPECT_DOUBLE_EQ(o->estimate.dispersion, 9.0);
  gst_buffer_unref(out);
}

// The usual chain after a tracker: boxes and particles reach the sink in its coordinates.
// (GStreamer 1.22's own scale transform of the ROI meta keeps the box, id and parent_id but
// not the parameter structures; the particle meta, with the estimate, is rescaled by ours.)
TEST(ParticleMeta, RescaledThroughVideoconvertAndVideoscale) {
  GstBuffer* out = through("videoconvert ! videoscale",
                           "video/x-raw,format=I420,width=640,height=480,framerate=30/1");
  ASSERT_NE(out, nullptr);
  GstVideoRegionOfInterestMeta* r = gst_buffer_get_video_region_of_interest_meta(out);
  ASSERT_NE(r, nullptr) << "the ROI meta was dropped";
  EXPECT_EQ(r->id, 3);
  EXPECT_EQ(r->x, 200u);
  EXPECT_EQ(r->y, 100u);
  EXPECT_EQ(r->w, 80u);
  EXPECT_EQ(r->h, 60u);
  GstSwarmtrackParticleMeta* o = gst_buffer_get_swarmtrack_particle_meta(out);
  ASSERT_NE(o, nullptr) << "the particle meta was dropped";
  EXPECT_EQ(o->track_id, 3u);
  EXPECT_FLOAT_EQ(o->particles[0].x, 220.f);
  EXPECT_FLOAT_EQ(o->particles[0].y, 120.f);
  EXPECT_DOUBLE_EQ(o->estimate.confidence, 0.8);
  EXPECT_FALSE(o->estimate.lost);
  EXPECT_DOUBLE_EQ(o->estimate.centre_x, 240.0);
  EXPECT_DOUBLE_EQ(o->estimate.centre_y, 130.0);
  EXPECT_DOUBLE_EQ(o->x, 200.0);
  EXPECT_DOUBLE_EQ(o->y, 100.0);
  EXPECT_DOUBLE_EQ(o->width, 80.0);
  EXPECT_DOUBLE_EQ(o->height, 60.0);
  EXPECT_DOUBLE_EQ(o->estimate.velocity_x, 4.0);
  EXPECT_DOUBLE_EQ(o->estimate.velocity_y, -2.0);
  EXPECT_DOUBLE_EQ(o->estimate.dispersion, 18.0);
  gst_buffer_unref(out);
}

// Every track of a buffer, without knowing its ids, in the order they were added.
TEST(ParticleMeta, TracksListsEveryTrack) {
  gst_init(nullptr, nullptr);
  GstBuffer* buf = gst_buffer_new();
  EXPECT_EQ(gst_buffer_get_swarmtrack_tracks(buf), nullptr);
  for (guint id : {7u, 2u, 40u}) gst_buffer_add_swarmtrack_particle_meta(buf, id, 0, 0);
  GList* tracks = gst_buffer_get_swarmtrack_tracks(buf);
  std::vector<guint> ids;
  for (GList* l = tracks; l; l = l->next)
    ids.push_back(static_cast<GstSwarmtrackParticleMeta*>(l->data)->track_id);
  EXPECT_EQ(ids, (std::vector<guint>{7u, 2u, 40u}));
  g_list_free(tracks);
  gst_buffer_unref(buf);
}
