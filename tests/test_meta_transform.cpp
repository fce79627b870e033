// The particle meta through other elements: copied with buffers, rescaled by videoscale.
#include <gst/check/gstharness.h>
#include <gst/gst.h>
#include <gtest/gtest.h>

#include <cmath>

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
