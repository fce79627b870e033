// GstHarness tests of both elements (and so of the shared tracker base), and of what is
// particular to each.
#include <functional>
#include <map>

#include "element_fixture.h"
#include "track_set.h"

using namespace swarmtrack;
using namespace swarmtrack::test;

// Without a target (and with the overlay on, so nothing is skipped for want of drawing), the
// buffer comes out as it went in: the same pixels, timestamps and flags, and no meta but the
// GstVideoMeta it came with.
TEST_P(Element, PassesBuffersUntouchedWithoutATarget) {
  set("draw", "box+centroid+particles+trails");
  for (int t = 0; t < 3; ++t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    GstBuffer* in = makeBuffer(bgr, info_, t * GST_SECOND / 30);
    GST_BUFFER_DURATION(in) = GST_SECOND / 30;
    GST_BUFFER_OFFSET(in) = guint64(t);
    GST_BUFFER_FLAG_SET(in, GST_BUFFER_FLAG_DISCONT);
    GstMapInfo map;
    ASSERT_TRUE(gst_buffer_map(in, &map, GST_MAP_READ));
    const std::vector<guint8> before(map.data, map.data + map.size);
    gst_buffer_unmap(in, &map);
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(GST_BUFFER_PTS(out), GstClockTime(t * GST_SECOND / 30));
    EXPECT_EQ(GST_BUFFER_DURATION(out), GST_SECOND / 30);
    EXPECT_EQ(GST_BUFFER_OFFSET(out), guint64(t));
    EXPECT_TRUE(GST_BUFFER_FLAG_IS_SET(out, GST_BUFFER_FLAG_DISCONT));
    gpointer state = nullptr;
    while (GstMeta* m = gst_buffer_iterate_meta(out, &state))
      EXPECT_EQ(m->info->api, GST_VIDEO_META_API_TYPE)
          << "only the video meta that came in: " << g_type_name(m->info->api);
    ASSERT_TRUE(gst_buffer_map(out, &map, GST_MAP_READ));
    ASSERT_EQ(map.size, before.size());
    EXPECT_EQ(memcmp(map.data, before.data(), map.size), 0) << "the pixels are untouched";
    gst_buffer_unmap(out, &map);
    gst_buffer_unref(out);
  }
}

TEST_P(Element, MetadataOnEveryBuffer) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 60; ++t) {
    GstBuffer* out = push(t);
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    ASSERT_NE(m, nullptr) << "frame " << t;
    EXPECT_EQ(g_quark_to_string(m->roi_type), name_);
    EXPECT_EQ(m->id, 1);
    EXPECT_EQ(m->parent_id, -1) << "no detection: a user's target";
    const double conf = roiParam(m, "confidence");
    EXPECT_GE(conf, 0.0);
    EXPECT_LE(conf, 1.0);
    EXPECT_FALSE(roiParam(m, "lost"));
    EXPECT_FALSE(std::isnan(roiParam(m, "velocity-x")));
    EXPECT_TRUE(centreInside(m, scene_.box(t))) << "frame " << t;
    GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta(out);
    ASSERT_NE(pm, nullptr);
    EXPECT_EQ(pm->track_id, 1u);
    if (isSwarm()) {
      EXPECT_NEAR(pm->n_particles, 15, 3);
      EXPECT_EQ(pm->n_links, 0u);
    } else {  // a ragdoll: particles with masses, and links between them
      EXPECT_GE(pm->n_particles, 3u);
      EXPECT_GE(pm->n_links, pm->n_particles - 1);
      for (guint i = 0; i < pm->n_links; ++i) {
        ASSERT_LT(pm->links[i].a, pm->n_particles);
        ASSERT_LT(pm->links[i].b, pm->n_particles);
        ASSERT_GT(pm->links[i].rest, 0.f);
      }
      for (guint i = 0; i < pm->n_particles; ++i) ASSERT_GT(pm->particles[i].mass, 0.f);
    }
    for (guint i = 0; i < pm->n_particles; ++i) {
      ASSERT_GE(pm->particles[i].weight, 0.f);
      ASSERT_LE(pm->particles[i].weight, 1.f);
    }
    // The meta survives a copy.
    GstBuffer* copy = gst_buffer_copy(out);
    GstSwarmtrackParticleMeta* cm = gst_buffer_get_swarmtrack_particle_meta(copy);
    ASSERT_NE(cm, nullptr);
    ASSERT_EQ(cm->n_particles, pm->n_particles);
    EXPECT_EQ(cm->particles[2].x, pm->particles[2].x);
    EXPECT_NE(cm->particles, pm->particles);
    ASSERT_EQ(cm->n_links, pm->n_links);
    if (pm->n_links) {
      EXPECT_EQ(cm->links[pm->n_links - 1].b, pm->links[pm->n_links - 1].b);
    }
    gst_buffer_unref(copy);
    gst_buffer_unref(out);
  }
}

TEST_P(Element, RetargetByPropertyWhilePlaying) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 5; ++t) gst_buffer_unref(push(t));
  set("roi", "10,20,30,40");
  GstBuffer* out = push(5);
  GstVideoRegionOfInterestMeta* m = roiMeta(out);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->id, 2);  // a new track
  EXPECT_EQ(m->x, 10u);
  EXPECT_EQ(m->y, 20u);
  EXPECT_EQ(m->w, 30u);
  EXPECT_EQ(m->h, 40u);
  gst_buffer_unref(out);
  gchar* roi = nullptr;
  g_object_get(h_->element, "roi", &roi, NULL);
  EXPECT_STREQ(roi, "10,20,30,40");
  g_free(roi);
}

TEST_P(Element, RetargetBySignalAndReset) {
  gst_buffer_unref(push(0));
  g_signal_emit_by_name(h_->element, "set-target", 50.0, 60.0, 20.0, 10.0);
  GstBuffer* out = push(1);
  ASSERT_NE(roiMeta(out), nullptr);
  EXPECT_EQ(roiMeta(out)->x, 50u);
  EXPECT_EQ(roiMeta(out)->id, 1);
  gst_buffer_unref(out);
  g_signal_emit_by_name(h_->element, "set-target", 100.0, 60.0, 20.0, 10.0);
  out = push(2);
  EXPECT_EQ(roiMeta(out)->id, 2);
  gst_buffer_unref(out);
  g_signal_emit_by_name(h_->element, "reset");
  out = push(3);
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
}

// A flushing seek back to the start, where the object is elsewhere: the track keeps what it
// learnt, says it is lost (reason "flush") with no confidence, never reports a place it has
// not confirmed, and is found again on the object, with the same id.
TEST_P(Element, SeekBackFindsTheTargetWithoutRelearning) {
  constexpr int kBefore = 60;
  ASSERT_EQ(overlap(scene_.box(0), scene_.box(kBefore)), 0.0) << "the scene must move away";
  set("roi", roiOf(0).c_str());
  set("reacquire", "false");  // after a flush it searches anyway
  for (int t = 0; t <= kBefore; ++t) gst_buffer_unref(push(t));
  countMessages("");
  flushingSeek();

  GstBuffer* first = push(0);
  GstVideoRegionOfInterestMeta* m = roiMeta(first);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->id, 1);
  EXPECT_TRUE(roiParam(m, "lost") != 0.0) << "lost at once after the seek";
  EXPECT_EQ(roiParam(m, "confidence"), 0.0);
  gst_buffer_unref(first);
  EXPECT_TRUE(lostWithReason("flush")) << "a lost message says why";

  int found_at = -1;
  for (int t = 1; t < 60; ++t) {
    GstBuffer* out = push(t);
    m = roiMeta(out);
    ASSERT_NE(m, nullptr);
    EXPECT_EQ(m->id, 1);
    const bool lost = roiParam(m, "lost") != 0.0;
    if (!lost) {
      EXPECT_TRUE(centreInside(m, scene_.box(t))) << "reported found off the object, frame " << t;
      if (found_at < 0) found_at = t;
    } else if (found_at < 0) {
      EXPECT_TRUE(roiParam(m, "confidence") == 0.0 ||
                  centreInside(m, scene_.box(t))) << "confidence on an unconfirmed place, frame " << t;
    }
    gst_buffer_unref(out);
  }
  EXPECT_GE(found_at, 0) << "found again after the seek";
  EXPECT_GE(countMessages(message("-found").c_str()), 1);
}

// A track waiting on a flat box through a flush: it stays as it was, with no second lost
// message.
TEST_P(Element, AWaitingTrackCrossesAFlushQuietly) {
  set("roi", "10,10,40,40");
  const cv::Mat black(240, 320, CV_8UC3, cv::Scalar::all(0));
  for (int t = 0; t < 3; ++t)
    gst_buffer_unref(gst_harness_push_and_pull(h_, makeBuffer(black, info_, GstClockTime(t))));
  countMessages("");
  flushingSeek();
  GstBuffer* out = gst_harness_push_and_pull(h_, makeBuffer(black, info_, 0));
  ASSERT_NE(roiMeta(out), nullptr);
  EXPECT_NE(roiParam(roiMeta(out), "lost"), 0.0) << "still waiting";
  gst_buffer_unref(out);
  EXPECT_EQ(countMessages(message("-lost").c_str()), 0) << "no second lost message";
}

// A flush where the object still is (a seek to where the stream was): tracking goes on, with
// no lost frame and the same id.
TEST_P(Element, FlushWhereTheTargetIsGoesOn) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 20; ++t) gst_buffer_unref(push(t));
  flushingSeek();
  GstBuffer* after = push(20);
  GstVideoRegionOfInterestMeta* m = roiMeta(after);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->id, 1);
  EXPECT_EQ(roiParam(m, "lost"), 0.0);
  EXPECT_TRUE(centreInside(m, scene_.box(20)));
  gst_buffer_unref(after);
}

TEST_P(Element, MalformedRoiWarnsAndKeepsTheTarget) {
  int notified = 0;
  g_signal_connect(h_->element, "notify::roi", G_CALLBACK(+[](GObject*, GParamSpec*, gpointer n) {
                     ++*static_cast<int*>(n);
                   }), &notified);
  set("roi", "10,20,30,40");
  EXPECT_EQ(notified, 1) << "a box set notifies roi";
  gst_buffer_unref(push(0));
  for (const char* bad : {"1,2,3", "a,b,c,d", "10,20,0,40", "10,20,30,-4", "1,2,3,4,5",
                          "10;20;30;40", "nan,1,2,3", "1e400,0,5,5", "10,20,30,40;",
                          "1,2,3,4;x"}) {
    set("roi", bad);
    std::string text;
    ASSERT_TRUE(popWarning(&text)) << bad;
    EXPECT_NE(text.find(bad), std::string::npos) << text;
    gchar* roi = nullptr;
    g_object_get(h_->element, "roi", &roi, NULL);
    EXPECT_STREQ(roi, "10,20,30,40");
    g_free(roi);
  }
  EXPECT_EQ(notified, 1) << "a refused roi is unchanged, and not notified";
  GstBuffer* out = push(1);
  ASSERT_NE(roiMeta(out), nullptr);
  EXPECT_EQ(roiMeta(out)->id, 1);  // still the first track
  gst_buffer_unref(out);
}

TEST_P(Element, BoxPartlyOutsideIsClipped) {
  set("roi", "-10,-20,40,50");
  GstBuffer* out = push(0);
  GstVideoRegionOfInterestMeta* m = roiMeta(out);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->x, 0u);
  EXPECT_EQ(m->y, 0u);
  EXPECT_EQ(m->w, 30u);
  EXPECT_EQ(m->h, 30u);
  gst_buffer_unref(out);
  set("roi", "300,200,100,100");
  out = push(1);
  EXPECT_EQ(roiMeta(out)->w, 20u);
  EXPECT_EQ(roiMeta(out)->h, 40u);
  gst_buffer_unref(out);
}

TEST_P(Element, BoxWhollyOutsideWarnsAndBuffersFlow) {
  set("roi", "1000,1000,20,20");
  GstBuffer* out = push(0);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("outside"), std::string::npos) << text;
  // Its ended message gives the box as it was set, its centre, and no confidence.
  GstStructure* ended = takeMessage(message("-ended").c_str());
  ASSERT_NE(ended, nullptr);
  EXPECT_STREQ(gst_structure_get_string(ended, "reason"), "outside-frame");
  double cx = 0, cy = 0, confidence = 1;
  gboolean lost = FALSE;
  gst_structure_get_double(ended, "centre-x", &cx);
  gst_structure_get_double(ended, "centre-y", &cy);
  gst_structure_get_double(ended, "confidence", &confidence);
  gst_structure_get_boolean(ended, "lost", &lost);
  EXPECT_DOUBLE_EQ(cx, 1010.0);
  EXPECT_DOUBLE_EQ(cy, 1010.0);
  EXPECT_DOUBLE_EQ(confidence, 0.0);
  EXPECT_TRUE(lost);
  gst_structure_free(ended);
  out = push(1);  // still flowing, still not tracking
  EXPECT_EQ(roiMeta(out), nullptr);
  gst_buffer_unref(out);
}

TEST_P(Element, ResolutionChangeScalesTheBox) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 10; ++t) gst_buffer_unref(push(t));
  GstBuffer* last = push(10);
  const double x = roiMeta(last)->x, w = roiMeta(last)->w;
  gst_buffer_unref(last);
  setFormat(GST_VIDEO_FORMAT_BGRx, 640, 480);
  GstBuffer* out = push(11);
  GstVideoRegionOfInterestMeta* m = roiMeta(out);
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(m->w, 2 * w, 2);
  EXPECT_NEAR(m->x, 2 * x, 2);
  gst_buffer_unref(out);
  for (int t = 12; t < 20; ++t) {
    out = push(t);
    ASSERT_NE(roiMeta(out), nullptr);
    gst_buffer_unref(out);
  }
  setFormat(GST_VIDEO_FORMAT_I420, 81, 61);  // down to an odd, tiny size
  for (int t = 20; t < 25; ++t) {
    out = push(t);
    ASSERT_NE(roiMeta(out), nullptr);
    EXPECT_LE(roiMeta(out)->x + roiMeta(out)->w, 81u);
    gst_buffer_unref(out);
  }
}

TEST_P(Element, NoCopyWhenNothingIsDrawn) {
  set("roi", roiOf(0).c_str());
  // A twin buffer shares the memory, so any write mapping would have to copy it.
  auto pushShared = [&](int t, GstMemory** shared) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    GstBuffer* in = makeBuffer(bgr, info_, t);
    GstBuffer* twin = gst_buffer_copy(in);
    *shared = gst_buffer_peek_memory(twin, 0);
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    EXPECT_EQ(out, in) << "the same buffer comes out";
    EXPECT_NE(roiMeta(out), nullptr);
    const bool same = gst_buffer_peek_memory(out, 0) == *shared;
    gst_buffer_unref(out);
    gst_buffer_unref(twin);
    return same;
  };
  GstMemory* mem;
  set("draw", "");
  for (int t = 0; t < 3; ++t) EXPECT_TRUE(pushShared(t, &mem)) << "memory not copied";
  // The same check sees the copy a drawing needs.
  set("draw", "box");
  EXPECT_FALSE(pushShared(3, &mem));
}

TEST_P(Element, PostsTrackLostAndFoundMessages) {
  scene_.setSpeed(0.2);  // slow, so that it comes back within the swarm's reach
  set("roi", roiOf(0).c_str());
  set("post-messages", "true");
  for (int t = 0; t < 10; ++t) gst_buffer_unref(push(t));
  EXPECT_EQ(countMessages(message().c_str()), 10);
  set("post-messages", "false");
  scene_.hide(10, 20);
  for (int t = 10; t < 20; ++t) gst_buffer_unref(push(t));
  // Drain: lost once while hidden, found once when back.
  int lost = 0, found = 0, track = 0;
  while (GstMessage* m = gst_bus_pop_filtered(bus_, GST_MESSAGE_ELEMENT)) {
    const GstStructure* s = gst_message_get_structure(m);
    lost += gst_structure_has_name(s, message("-lost").c_str());
    found += gst_structure_has_name(s, message("-found").c_str());
    track += gst_structure_has_name(s, message().c_str());
    if (gst_structure_has_name(s, message("-lost").c_str())) {
      guint64 rt;
      EXPECT_TRUE(gst_structure_get_uint64(s, "running-time", &rt));
      EXPECT_TRUE(gst_structure_has_field(s, "confidence"));
    }
    gst_message_unref(m);
  }
  EXPECT_EQ(lost, 1);
  EXPECT_EQ(track, 0);
  for (int t = 20; t < 30 && !found; ++t) {
    gst_buffer_unref(push(t));
    found += countMessages(message("-found").c_str());
  }
  EXPECT_EQ(found, 1);
}

// A target larger than the working area (200 x 200 pixels) is tracked on the frame scaled
// down: its box, centre and particles still come out in frame pixels, on the object.
TEST_P(Element, ALargeTargetIsTrackedAtItsWorkingScale) {
  info_ = makeInfo(GST_VIDEO_FORMAT_I420, 960, 720, false);
  scene_ = SyntheticScene({960, 720}, {320, 320}, 3);
  gst_harness_set_src_caps_str(h_, capsString(info_).c_str());
  ASSERT_LT(WorkingScale::forBox(scene_.box(0)).scale(), 1.0);
  set("roi", roiOf(0).c_str());
  int inside = 0, particles_inside = 0, particles = 0;
  for (int t = 0; t < 40; ++t) {
    GstBuffer* out = push(t);
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    ASSERT_NE(m, nullptr);
    inside += centreInside(m, scene_.box(t));
    EXPECT_NEAR(m->w, scene_.box(t).width, 0.25 * scene_.box(t).width) << t;
    const GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta(out);
    for (guint i = 0; pm && i < pm->n_particles; ++i) {
      particles_inside += scene_.box(t).contains({pm->particles[i].x, pm->particles[i].y});
      ++particles;
    }
    gst_buffer_unref(out);
  }
  EXPECT_GE(inside, 38);
  EXPECT_GT(particles_inside, 0.8 * particles) << "particles in frame pixels, on the object";
}

// What came out of `frames` frames of `scene` (pushed by `push`): the frames whose box centre
// lies on the object, and the mean overlap (IoU) of box and object.
struct Followed {
  int inside = 0;
  double iou = 0.0;
};
static Followed follow(const SyntheticScene& scene, int frames,
                       const std::function<GstBuffer*(int)>& push) {
  Followed f;
  for (int i = 0; i < frames; ++i) {
    GstBuffer* out = push(i);
    GstVideoRegionOfInterestMeta* m = roiMeta(out);
    EXPECT_NE(m, nullptr) << i;
    if (m) {
      const cv::Rect2d box(m->x, m->y, m->w, m->h), truth = scene.box(i);
      f.inside += centreInside(m, truth);
      f.iou += (box & truth).area() / (box | truth).area() / frames;
    }
    gst_buffer_unref(out);
  }
  return f;
}

// A small target (12 pixels: a ball, a face in a crowd) is tracked at the working size of
// each tracker (the ragdoll's root resamples it to its filter's cells): on every frame, with
// its box on it.
TEST_P(Element, ASmallTargetIsFollowed) {
  setFormat(GST_VIDEO_FORMAT_I420, 320, 240);
  scene_ = SyntheticScene({320, 240}, {12, 12}, 1);
  set("roi", roiOf(0).c_str());
  const Followed f = follow(scene_, 90, [this](int t) { return push(t); });
  EXPECT_GE(f.inside, 88);  // 90 measured; a lost track scores far lower
  EXPECT_GT(f.iou, 0.75);
}

// A target that moves up to three quarters of its side between frames (18 pixels a frame at
// its fastest for a 24-pixel one): beyond the swarm's hunt windows and the ragdoll's part windows, it is
// followed by the swarm's flocking and the ragdoll's root and inertia.
TEST_P(Element, AFastTargetIsFollowed) {
  setFormat(GST_VIDEO_FORMAT_I420, 320, 240);
  scene_ = SyntheticScene({320, 240}, {24, 24}, 1);
  scene_.setSpeed(5.0);
  double fastest = 0.0;
  for (int t = 1; t < 90; ++t)
    fastest = std::max(fastest, cv::norm(scene_.box(t).tl() - scene_.box(t - 1).tl()));
  ASSERT_GT(fastest, 0.75 * 24);
  set("roi", roiOf(0).c_str());
  const Followed f = follow(scene_, 90, [this](int t) { return push(t); });
  EXPECT_GE(f.inside, 87);
  EXPECT_GT(f.iou, 0.7);
}

// Faster still for the ragdoll: a 12-pixel target moving up to 19 pixels (1.6 of its sides)
// a frame. The root's window, three times the box, and the Verlet step's inertia reach it;
// without the root the parts lag (IoU 0.43 measured).
TEST_F(RagdollElement, ASmallTargetMovingFasterThanItsSizeIsFollowed) {
  setFormat(GST_VIDEO_FORMAT_I420, 320, 240);
  scene_ = SyntheticScene({320, 240}, {12, 12}, 1);
  scene_.setSpeed(5.0);
  set("roi", roiOf(0).c_str());
  const Followed f = follow(scene_, 90, [this](int t) { return push(t); });
  EXPECT_GE(f.inside, 88);  // 90 measured
  EXPECT_GT(f.iou, 0.85);
}

// A frozen frame of colour bars (videotestsrc's first pattern, a camera pointed at a fence):
// along the bars every place looks alike, and each tracker's motion went wherever noise,
// inertia or a tie broken in raster order pushed it (to the frame's top within ten frames).
// The box holds still, on the frozen frame and under a camera's noise.
TEST_P(Element, AFrozenFrameOfBarsHoldsTheBoxStill) {
  setFormat(GST_VIDEO_FORMAT_I420, 320, 240);
  // As smpte's: the bars on the top two thirds, other blocks below (where a box 40 px above
  // them, moved down by its whole length, would no longer look like itself).
  cv::Mat bars(240, 320, CV_8UC3, cv::Scalar(20, 20, 20));
  const cv::Scalar colours[] = {{192, 192, 192}, {0, 192, 192}, {192, 192, 0}, {0, 192, 0},
                                {192, 0, 192},   {0, 0, 192},   {192, 0, 0}};
  for (int i = 0; i < 7; ++i) {
    bars(cv::Range(0, 160), cv::Range(i * 320 / 7, (i + 1) * 320 / 7)).setTo(colours[i]);
    bars(cv::Range(180, 240), cv::Range(i * 320 / 7, (i + 1) * 320 / 7)).setTo(colours[6 - i]);
  }
  for (const double noise : {0.0, 3.0}) {
    set("roi", "100,60,60,60");
    int still = 0;
    for (int t = 0; t < 60; ++t) {
      cv::Mat f = bars.clone();
      addSensorNoise(f, noise, unsigned(t));
      GstBuffer* out = gst_harness_push_and_pull(h_, makeBuffer(f, info_, t * GST_SECOND / 30));
      const GstVideoRegionOfInterestMeta* m = roiMeta(out);
      ASSERT_NE(m, nullptr);
      still += std::abs(int(m->x) - 100) <= 3 && std::abs(int(m->y) - 60) <= 2;
      gst_buffer_unref(out);
    }
    EXPECT_EQ(still, 60) << "noise " << noise;
  }
}

TEST_P(Element, TracksInEveryFormat) {
  const GstVideoFormat formats[] = {GST_VIDEO_FORMAT_RGB,  GST_VIDEO_FORMAT_BGR,
                                    GST_VIDEO_FORMAT_RGBx, GST_VIDEO_FORMAT_BGRx,
                                    GST_VIDEO_FORMAT_xRGB, GST_VIDEO_FORMAT_xBGR,
                                    GST_VIDEO_FORMAT_RGBA, GST_VIDEO_FORMAT_BGRA,
                                    GST_VIDEO_FORMAT_ARGB, GST_VIDEO_FORMAT_ABGR,
                                    GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12,
                                    GST_VIDEO_FORMAT_YUY2, GST_VIDEO_FORMAT_UYVY,
                                    GST_VIDEO_FORMAT_GRAY8};
  for (GstVideoFormat f : formats) {
    SCOPED_TRACE(gst_video_format_to_string(f));
    setFormat(f, 318, 238, true);  // padded strides, width not a multiple of 4
    set("draw", "box+centroid+particles+trails");
    set("roi", roiOf(0).c_str());
    int inside = 0;
    for (int t = 0; t < 40; ++t) {
      GstBuffer* out = push(t);
      GstVideoRegionOfInterestMeta* m = roiMeta(out);
      ASSERT_NE(m, nullptr);
      inside += centreInside(m, scene_.box(t));
      gst_buffer_unref(out);
    }
    EXPECT_GE(inside, 38);
  }
}

// The same scene as I420 (cameras, decoders: the element converts) and as RGB (converted
// upstream, as many applications give it) differs by a level here and there after the two
// conversions; the tracks must not part (issue 38: the swarm's outcome flipped on such
// rounding). The swarm's centroid is chaotic within its object (a one-level difference, like
// another seed, moves it by a few pixels: 1.7 mean, 6.7 at most here), so it is held to a
// tenth of the object's side on average and a quarter at most; the ragdoll's template
// matches land on the same pixels (0.2 and 1).
TEST_P(Element, I420AndRgbGiveTheSameTrack) {
  const int frames = 150;
  const double side = 40.0;  // the scene's object
  std::vector<cv::Point2d> centres[2];
  const GstVideoFormat formats[] = {GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_RGB};
  for (int k = 0; k < 2; ++k) {
    gst_harness_teardown(h_);
    h_ = gst_harness_new(name_.c_str());
    setFormat(formats[k], 320, 240);
    scene_.setDeformation(0.2);  // a target that changes, so the trackers keep deciding
    set("roi", roiOf(0).c_str());
    for (int t = 0; t < frames; ++t) {
      GstBuffer* out = push(t);
      GstVideoRegionOfInterestMeta* m = roiMeta(out);
      ASSERT_NE(m, nullptr);
      centres[k].push_back({m->x + m->w / 2.0, m->y + m->h / 2.0});
      gst_buffer_unref(out);
    }
  }
  double sum = 0.0, largest = 0.0;
  for (int t = 0; t < frames; ++t) {
    const double d = cv::norm(centres[0][size_t(t)] - centres[1][size_t(t)]);
    sum += d;
    largest = std::max(largest, d);
  }
  const double mean_bound = isSwarm() ? 0.1 : 0.025, largest_bound = isSwarm() ? 0.25 : 0.075;
  EXPECT_LT(sum / frames, mean_bound * side) << "mean distance between the two tracks, pixels";
  EXPECT_LT(largest, largest_bound * side) << "largest distance, pixels";
}

TEST_F(SwarmElement, PropertiesChangeWhilePlaying) {
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 5; ++t) gst_buffer_unref(push(t));
  // A weight applies in place: same particles, same track.
  set("cohesion", "0.5");
  GstBuffer* out = push(5);
  EXPECT_NEAR(gst_buffer_get_swarmtrack_particle_meta(out)->n_particles, 15, 3);
  EXPECT_NE(roiParam(roiMeta(out), "velocity-x"), 0.0);  // not re-initialised
  gst_buffer_unref(out);
  // The particle count rebuilds the swarm from the current box, on the same track.
  set("particles", "40");
  out = push(6);
  EXPECT_NEAR(gst_buffer_get_swarmtrack_particle_meta(out)->n_particles, 40, 6);
  EXPECT_EQ(roiMeta(out)->id, 1);
  EXPECT_TRUE(centreInside(roiMeta(out), scene_.box(6)));
  gst_buffer_unref(out);
  for (int t = 7; t < 30; ++t) {
    out = push(t);
    EXPECT_TRUE(centreInside(roiMeta(out), scene_.box(t))) << t;
    gst_buffer_unref(out);
  }
}

// hold-look turned off while playing reaches the running track (the element gives its core
// the new policy): from then on the track is the one a swarm without the hold follows.
TEST_F(SwarmElement, HoldLookTurnsOffWhilePlaying) {
  std::vector<cv::Rect> boxes[2];
  for (int k = 0; k < 2; ++k) {
    gst_harness_teardown(h_);
    h_ = gst_harness_new(name_.c_str());
    setFormat(GST_VIDEO_FORMAT_BGRx, 320, 240);
    set("hold-look", k == 0 ? "true" : "false");
    set("roi", roiOf(0).c_str());
    for (int t = 0; t < 40; ++t) {
      GstBuffer* out = push(t);
      if (t == 0) set("hold-look", "false");  // the track started on frame 0, not held yet
      GstVideoRegionOfInterestMeta* m = roiMeta(out);
      ASSERT_NE(m, nullptr);
      boxes[k].push_back(cv::Rect(int(m->x), int(m->y), int(m->w), int(m->h)));
      gst_buffer_unref(out);
    }
  }
  EXPECT_EQ(boxes[0], boxes[1]);
}

TEST_F(RagdollElement, PropertiesChangeWhilePlaying) {
  set("layout", "delaunay-grid");
  set("roi", roiOf(0).c_str());
  for (int t = 0; t < 5; ++t) gst_buffer_unref(push(t));
  set("iterations", "10");  // applies in place
  GstBuffer* out = push(5);
  const guint particles = gst_buffer_get_swarmtrack_particle_meta(out)->n_particles;
  EXPECT_NE(roiParam(roiMeta(out), "velocity-x"), 0.0);
  gst_buffer_unref(out);
  set("layout", "rigid-grid");  // rebuilds the ragdoll from the current box
  out = push(6);
  GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta(out);
  EXPECT_EQ(roiMeta(out)->id, 1);
  EXPECT_EQ(roiParam(roiMeta(out), "velocity-x"), 0.0);
  EXPECT_GT(pm->n_links, 2 * pm->n_particles);  // eight neighbours
  EXPECT_GT(pm->n_particles, particles / 2);   // a grid over the same box
  gst_buffer_unref(out);
  for (int t = 7; t < 30; ++t) {
    out = push(t);
    EXPECT_TRUE(centreInside(roiMeta(out), scene_.box(t))) << t;
    gst_buffer_unref(out);
  }
}

TEST_F(RagdollElement, DrawsLinksAndMasses) {
  set("roi", roiOf(0).c_str());
  set("draw", "links+masses");
  cv::Mat bgr;
  scene_.render(0, bgr);
  GstBuffer* out = gst_harness_push_and_pull(h_, makeBuffer(bgr, info_, 0));
  const cv::Mat drawn = toBgr(out, info_);
  cv::Mat diff;
  cv::absdiff(drawn, bgr, diff);
  const cv::Rect box = cv::Rect(scene_.box(0));
  EXPECT_GT(cv::countNonZero(diff(box).reshape(1) > 60), 100) << "links drawn on the object";
  EXPECT_EQ(cv::countNonZero(diff(cv::Rect(0, 0, 40, 40)).reshape(1) > 60), 0) << "nothing away";
  gst_buffer_unref(out);
}


// Two targets from one roi string: the moving object and a patch of the still background.
// Each gets its own ROI meta and particle meta; the object's track follows it, the other
// stays put.
TEST_P(Element, SeveralTargetsEachWithItsOwnMetas) {
  const cv::Rect2d still(20, 180, 40, 40);  // background, away from the object's path
  set("roi", (roiOf(0) + ";20,180,40,40").c_str());
  for (int t = 0; t < 40; ++t) {
    GstBuffer* out = push(t);
    const auto metas = roiMetas(out);
    ASSERT_EQ(metas.size(), 2u) << t;
    ASSERT_TRUE(metas.count(1) && metas.count(2)) << t;
    EXPECT_TRUE(centreInside(metas.at(1), scene_.box(t))) << t;
    EXPECT_TRUE(centreInside(metas.at(2), still)) << t;
    for (int id : {1, 2}) {
      GstSwarmtrackParticleMeta* pm = gst_buffer_get_swarmtrack_particle_meta_id(out, guint(id));
      ASSERT_NE(pm, nullptr) << id;
      EXPECT_GT(pm->n_particles, 0u);
      EXPECT_DOUBLE_EQ(pm->estimate.centre_x, roiParam(metas.at(id), "centre-x"));
    }
    gst_buffer_unref(out);
  }
  gchar* roi = nullptr;
  g_object_get(h_->element, "roi", &roi, NULL);
  EXPECT_NE(std::string(roi).find(';'), std::string::npos) << roi;
  g_free(roi);
}

TEST_P(Element, AddAndRemoveTargets) {
  set("roi", roiOf(0).c_str());
  gst_buffer_unref(push(0));
  guint added = 0;
  g_signal_emit_by_name(h_->element, "add-target", 20.0, 180.0, 40.0, 40.0, &added);
  EXPECT_EQ(added, 2u);
  GstBuffer* out = push(1);
  EXPECT_EQ(roiMetas(out).size(), 2u);
  EXPECT_NE(roiParam(roiMetas(out).at(1), "velocity-x"), 0.0) << "track 1 went on, not restarted";
  gst_buffer_unref(out);
  gboolean removed = FALSE;
  g_signal_emit_by_name(h_->element, "remove-target", 1u, &removed);
  EXPECT_TRUE(removed);
  g_signal_emit_by_name(h_->element, "remove-target", 99u, &removed);
  EXPECT_FALSE(removed);
  out = push(2);
  auto metas = roiMetas(out);
  ASSERT_EQ(metas.size(), 1u);
  EXPECT_EQ(metas.begin()->first, 2);
  gst_buffer_unref(out);
  // max-targets: a second target is refused with a warning.
  set("max-targets", "1");
  g_signal_emit_by_name(h_->element, "add-target", 100.0, 100.0, 20.0, 20.0, &added);
  EXPECT_EQ(added, 0u);
  std::string text;
  ASSERT_TRUE(popWarning(&text));
  EXPECT_NE(text.find("max-targets"), std::string::npos) << text;
  // The last one removed: buffers pass untouched.
  g_signal_emit_by_name(h_->element, "remove-target", 2u, &removed);
  out = push(3);
  EXPECT_TRUE(roiMetas(out).empty());
  gst_buffer_unref(out);
}

// A detector that boxes a flat patch on every frame: the track it starts waits, lost with
// reason "flat", and the warning comes once, though every round restarts the track from its
// detection (correction=always, the default).
TEST_P(Element, AFlatDetectionWarnsOnce) {
  set("roi-from", "face");
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar::all(128));
  int warnings = 0;
  bool flat_lost = false;
  for (int t = 0; t < 12; ++t) {
    GstBuffer* in = makeBuffer(grey, info_, GstClockTime(t) * GST_SECOND / 30);
    gst_buffer_add_video_region_of_interest_meta(in, "face", 100, 100, 30, 30)->id = 7;
    gst_buffer_unref(gst_harness_push_and_pull(h_, in));
    while (GstMessage* m = gst_bus_pop(bus_)) {  // each kind of pop drops the others
      if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_WARNING) {
        GError* err = nullptr;
        gst_message_parse_warning(m, &err, nullptr);
        warnings += std::string(err->message).find("nothing to track") != std::string::npos;
        g_error_free(err);
      } else if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ELEMENT) {
        const GstStructure* st = gst_message_get_structure(m);
        flat_lost |= gst_structure_has_name(st, message("-lost").c_str()) &&
                     g_strcmp0(gst_structure_get_string(st, "reason"), "flat") == 0;
      }
      gst_message_unref(m);
    }
  }
  EXPECT_EQ(warnings, 1);
  EXPECT_TRUE(flat_lost) << "its lost message says why";
}

// Detections from upstream (GstVideoRegionOfInterestMeta of roi_type "face", as facedetect
// makes), from a detector run every third frame, start tracks where there is none (reported
// at once in the stream's first rounds, later after confirm-rounds rounds); ids stay while the
// object is tracked; a track lost for lost-timeout frames ends with a message.
TEST_P(Element, TracksSeededFromUpstreamDetections) {
  set("roi-from", "face");
  set("detection-interval", "3");
  set("lost-rounds", "100");  // this test is about lost-timeout
  set("end-rounds", "100");
  set("lost-timeout", "5");
  scene_.setSpeed(0.3);
  scene_.hide(30, 200);
  auto pushWithDetections = [&](int t, const std::vector<std::pair<int, cv::Rect2d>>& faces) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    GstBuffer* in = makeBuffer(bgr, info_, GstClockTime(t) * GST_SECOND / 30);
    for (const auto& [id, b] : faces) {
      GstVideoRegionOfInterestMeta* m = gst_buffer_add_video_region_of_interest_meta(
          in, "face", guint(b.x), guint(b.y), guint(b.width), guint(b.height));
      m->id = id;
    }
    return gst_harness_push_and_pull(h_, in);
  };
  const cv::Rect2d still(20, 180, 40, 40);
  for (int t = 0; t < 30; ++t) {
    std::vector<std::pair<int, cv::Rect2d>> faces;
    if (t % 3 == 0) faces.push_back({100 + t, scene_.box(t)});  // a detector every third frame
    if (t >= 10) faces.push_back({500 + t, still});
    GstBuffer* out = pushWithDetections(t, faces);
    std::map<int, GstVideoRegionOfInterestMeta*> ours;
    for (const auto& [id, m] : roiMetas(out))
      if (g_quark_to_string(m->roi_type) == name_) ours[id] = m;
    // The still patch's track: tentative from frame 10, confirmed by its second round (11):
    // with a detector every 3 frames, confirm-rounds 0 means 2.
    ASSERT_EQ(ours.size(), t < 11 ? 1u : 2u) << "frame " << t;
    EXPECT_EQ(ours.begin()->first, 1) << "the first track keeps its id";
    EXPECT_TRUE(centreInside(ours.at(1), scene_.box(t))) << t;
    if (t % 3 == 0)
      EXPECT_EQ(ours.at(1)->parent_id, 100 + t) << "linked to its detection";
    else
      EXPECT_EQ(ours.at(1)->parent_id, -1) << "no detection on this frame";
    EXPECT_EQ(roiParam(ours.at(1), "age"), t + 1) << "frames followed";
    if (t >= 11) {
      ASSERT_TRUE(ours.count(2)) << t;
      EXPECT_EQ(ours.at(2)->parent_id, 500 + t) << "the detection matched on this frame";
      EXPECT_EQ(roiParam(ours.at(2), "hits"), t - 9) << "rounds in a row that matched it";
    }
    gst_buffer_unref(out);
  }
  countMessages("");  // drop what is queued
  // The object leaves; detections stop: its track ends after being lost 5 frames, with
  // exactly one ended message, posted with its last frame.
  int ended = 0, ended_at = -1, last_frame_with_track_1 = -1, first_lost = -1;
  for (int t = 30; t < 70; ++t) {
    GstBuffer* out = pushWithDetections(t, {});
    const auto metas = roiMetas(out);
    if (metas.count(1)) {
      last_frame_with_track_1 = t;
      if (first_lost < 0 && roiParam(metas.at(1), "lost")) first_lost = t;
    }
    gst_buffer_unref(out);
    const int n = countMessages(message("-ended").c_str());
    if (n && ended_at < 0) ended_at = t;
    ended += n;
  }
  EXPECT_EQ(ended, 1) << "one ended message";
  ASSERT_GE(first_lost, 30) << "lost once the object is gone";
  EXPECT_LE(first_lost, 30 + 6) << "lost within a few frames";
  EXPECT_EQ(last_frame_with_track_1, first_lost + 4) << "ended after lost-timeout=5 lost frames";
  EXPECT_EQ(ended_at, last_frame_with_track_1) << "the message comes with the track's last frame";
}

// With a detector every 5th frame, a round that misses the object: the swarm, whose box does
// not hold a person the detector missed (TargetPolicy::holds_between_rounds), reports its track
// lost from that round on; the ragdoll's stays reported until lost-rounds (2 rounds). The next
// detection finds it again, with its id.
TEST_P(Element, ARoundThatMissesTheObjectLosesTheTrackIfItsTrackerDoesNotHold) {
  set("roi-from", "det");
  set("detection-interval", "5");
  scene_.setSpeed(0.3);
  const bool holds = name_ == "ragdolltrack";
  for (int t = 0; t < 25; ++t) {
    cv::Mat bgr;
    scene_.render(t, bgr);
    GstBuffer* in = makeBuffer(bgr, info_, GstClockTime(t) * GST_SECOND / 30);
    if (t % 5 == 0 && t != 15) {  // the detector runs; on frame 15 it misses the object
      const cv::Rect2d b = scene_.box(t);
      gst_buffer_add_video_region_of_interest_meta(in, "det", guint(b.x), guint(b.y),
                                                   guint(b.width), guint(b.height));
    }
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    std::map<int, GstVideoRegionOfInterestMeta*> ours;
    for (const auto& [id, m] : roiMetas(out))
      if (g_quark_to_string(m->roi_type) == name_) ours[id] = m;
    ASSERT_EQ(ours.size(), 1u) << "frame " << t;
    ASSERT_EQ(ours.begin()->first, 1) << "one id throughout, frame " << t;
    const bool lost = roiParam(ours.at(1), "lost") != 0.0;
    if (t >= 15 && t < 20) {
      EXPECT_EQ(lost, !holds) << "frame " << t << " after the round that missed it";
    } else if (t != 20) {  // 20: restarted by the detection, reported found from 21
      EXPECT_FALSE(lost) << "frame " << t;
    }
    gst_buffer_unref(out);
    if (t == 15) {  // the lost message, with its reason
      EXPECT_EQ(lostWithReason("no-detections"), !holds) << "a lost message says why";
    }
  }
}

// The association asks each track's own look, read from the frame, how a detection looks like
// it: a detection on the track's object is matched; the same box on a different-looking
// object that took its place is not (the track is not restarted there, and nothing starts).
TEST_P(Element, ADetectionThatLooksNothingLikeItsTrackIsNotMatched) {
  set("roi-from", "det");
  const cv::Rect box(140, 100, 40, 40);
  cv::Mat checks(240, 320, CV_8UC3, cv::Scalar(90, 100, 110)), stripes = checks.clone();
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      const bool light = (x / 8 + y / 8) % 2, band = (y / 5) % 2;
      checks(box).at<cv::Vec3b>(y, x) = light ? cv::Vec3b(230, 220, 210) : cv::Vec3b(30, 40, 50);
      stripes(box).at<cv::Vec3b>(y, x) = band ? cv::Vec3b(40, 200, 60) : cv::Vec3b(200, 40, 160);
    }
  auto push = [&](int t, const cv::Mat& picture, int detection) {
    GstBuffer* in = makeBuffer(picture, info_, GstClockTime(t) * GST_SECOND / 30);
    GstVideoRegionOfInterestMeta* m = gst_buffer_add_video_region_of_interest_meta(
        in, "det", guint(box.x), guint(box.y), guint(box.width), guint(box.height));
    m->id = detection;
    GstBuffer* out = gst_harness_push_and_pull(h_, in);
    std::map<int, GstVideoRegionOfInterestMeta*> ours;
    for (const auto& [id, meta] : roiMetas(out))
      if (g_quark_to_string(meta->roi_type) == name_) ours[id] = meta;
    std::vector<int> parents;
    for (const auto& [id, meta] : ours) parents.push_back(meta->parent_id);
    gst_buffer_unref(out);
    return std::make_pair(ours.size(), parents);
  };
  for (int t = 0; t < 4; ++t) push(t, checks, 100 + t);
  auto [n, parents] = push(4, stripes, 200);
  EXPECT_EQ(n, 1u) << "the stripes start no track of their own";
  EXPECT_NE(parents.at(0), 200) << "the stripes are not the checks' detection";
  std::tie(n, parents) = push(5, checks, 300);
  ASSERT_EQ(n, 1u);
  EXPECT_EQ(parents.at(0), 300) << "the checks back: matched again";
}

// GLib CRITICALs logged under `domain` while alive (a g_return_if_fail failed in there).
class CriticalCount {
 public:
  explicit CriticalCount(const char* domain)
      : domain_(domain),
        handler_(g_log_set_handler(domain, GLogLevelFlags(G_LOG_LEVEL_CRITICAL | G_LOG_FLAG_FATAL),
                                   count, &n_)) {}
  ~CriticalCount() { g_log_remove_handler(domain_, handler_); }
  int n() const { return n_; }

 private:
  static void count(const gchar*, GLogLevelFlags, const gchar*, gpointer n) { ++*static_cast<int*>(n); }
  const char* domain_;
  int n_ = 0;
  guint handler_;
};

// Press, drag and release in the video window (navigation events from the display sink)
// sets the target; a click does not; mouse-select=false ignores the mouse. Moves and keys
// alone pass without a CRITICAL from GStreamer's parsers.
TEST_P(Element, MouseSelectsTheTarget) {
  {
    CriticalCount criticals("GStreamer-Video");
    ASSERT_TRUE(gst_harness_push_upstream_event(
        h_, gst_navigation_event_new_mouse_move(3, 4, GST_NAVIGATION_MODIFIER_NONE)));
    ASSERT_TRUE(gst_harness_push_upstream_event(
        h_, gst_navigation_event_new_key_press("a", GST_NAVIGATION_MODIFIER_NONE)));
    EXPECT_EQ(criticals.n(), 0) << "a move or a key is no button";
  }
  auto drag = [&](double x0, double y0, double x1, double y1) {
    ASSERT_TRUE(gst_harness_push_upstream_event(
        h_, gst_navigation_event_new_mouse_button_press(1, x0, y0, GST_NAVIGATION_MODIFIER_NONE)));
    ASSERT_TRUE(gst_harness_push_upstream_event(
        h_, gst_navigation_event_new_mouse_move(x1 - 1, y1 - 1, GST_NAVIGATION_MODIFIER_NONE)));
    ASSERT_TRUE(gst_harness_push_upstream_event(
        h_, gst_navigation_event_new_mouse_button_release(1, x1, y1,
                                                          GST_NAVIGATION_MODIFIER_NONE)));
  };
  gst_buffer_unref(push(0));
  const cv::Rect2d b = scene_.box(1);
  drag(b.br().x, b.br().y, b.x, b.y);  // dragged from the bottom-right corner
  GstBuffer* out = push(1);
  GstVideoRegionOfInterestMeta* m = roiMeta(out);
  ASSERT_NE(m, nullptr) << "the drag set a target";
  EXPECT_NEAR(m->x, b.x, 1.0);
  EXPECT_NEAR(m->y, b.y, 1.0);
  EXPECT_NEAR(m->w, b.width, 1.0);
  gst_buffer_unref(out);
  drag(5, 5, 6, 6);  // a click
  out = push(2);
  EXPECT_EQ(roiMeta(out)->id, 1) << "a click changes nothing";
  gst_buffer_unref(out);
  set("mouse-select", "false");
  drag(10, 10, 60, 60);
  out = push(3);
  EXPECT_EQ(roiMeta(out)->id, 1) << "mouse-select=false";
  gst_buffer_unref(out);
}

INSTANTIATE_TEST_SUITE_P(Both, Element, ::testing::Values("swarmtrack", "ragdolltrack"));
