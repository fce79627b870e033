// Every script in pipelines/ builds a pipeline that parses, and the file ones run.
#include <glib/gstdio.h>
#include <gst/gst.h>
#include <sys/wait.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

namespace {

std::string sourceDir() { return SWARMTRACK_SOURCE_DIR; }

bool run(const std::vector<std::string>& args, std::string* out, int* status) {
  std::vector<gchar*> argv;
  for (const auto& a : args) argv.push_back(const_cast<gchar*>(a.c_str()));
  argv.push_back(nullptr);
  gchar* o = nullptr;
  gchar* e = nullptr;
  GError* err = nullptr;
  const bool ok = g_spawn_sync(nullptr, argv.data(), nullptr, G_SPAWN_SEARCH_PATH, nullptr,
                               nullptr, &o, &e, status, &err);
  if (out) *out = std::string(o ? o : "") + std::string(e ? e : "");
  g_free(o);
  g_free(e);
  if (err) g_error_free(err);
  return ok;
}

class Pipelines : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    gst_init(nullptr, nullptr);
    clip_ = std::string(g_get_tmp_dir()) + "/swarmtrack-pipelines-" +
            std::to_string(getpid()) + ".webm";
    GError* err = nullptr;
    GstElement* p = gst_parse_launch(
        ("videotestsrc num-buffers=30 pattern=ball ! video/x-raw,width=160,height=120 ! "
         "vp8enc deadline=1 ! webmmux ! filesink location=" + clip_).c_str(), &err);
    ASSERT_TRUE(p && !err);
    gst_element_set_state(p, GST_STATE_PLAYING);
    GstBus* bus = gst_element_get_bus(p);
    GstMessage* m = gst_bus_timed_pop_filtered(bus, 30 * GST_SECOND,
                                               GstMessageType(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    ASSERT_TRUE(m && GST_MESSAGE_TYPE(m) == GST_MESSAGE_EOS);
    gst_message_unref(m);
    gst_object_unref(bus);
    gst_element_set_state(p, GST_STATE_NULL);
    gst_object_unref(p);
  }
  static void TearDownTestSuite() { g_remove(clip_.c_str()); }

  // The pipeline a script prints with --print (put last, to show it works anywhere).
  static std::string printed(const std::vector<std::string>& script_args) {
    std::vector<std::string> args = {"bash", sourceDir() + "/pipelines/" + script_args[0]};
    args.insert(args.end(), script_args.begin() + 1, script_args.end());
    args.push_back("--print");
    std::string desc;
    int status = -1;
    EXPECT_TRUE(run(args, &desc, &status));
    EXPECT_EQ(status, 0) << desc;
    return desc;
  }
  void expectParses(const std::vector<std::string>& script_args) {
    const std::string desc = printed(script_args);
    GError* err = nullptr;
    GstElement* p = gst_parse_launch(desc.c_str(), &err);
    EXPECT_EQ(err, nullptr) << script_args[0] << ": " << (err ? err->message : "") << "\n" << desc;
    if (p) gst_object_unref(p);
    if (err) g_error_free(err);
  }
  // Runs a script's pipeline on the clip with the display sink swapped for a fakesink: it
  // must reach the end of the stream (a 160x120 clip, where the scripts force 640x480).
  void expectRunsToTheEnd(const std::vector<std::string>& script_args) {
    std::string desc = printed(script_args);
    const std::string display = "autovideosink sync=false";
    const size_t at = desc.find(display);
    ASSERT_NE(at, std::string::npos) << desc;
    desc.replace(at, display.size(), "fakesink");
    GError* err = nullptr;
    GstElement* p = gst_parse_launch(desc.c_str(), &err);
    ASSERT_TRUE(p && !err) << (err ? err->message : "");
    gst_element_set_state(p, GST_STATE_PLAYING);
    GstBus* bus = gst_element_get_bus(p);
    GstMessage* m = gst_bus_timed_pop_filtered(bus, 60 * GST_SECOND,
                                               GstMessageType(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
    ASSERT_NE(m, nullptr);
    GError* error = nullptr;
    if (GST_MESSAGE_TYPE(m) == GST_MESSAGE_ERROR) gst_message_parse_error(m, &error, nullptr);
    EXPECT_EQ(GST_MESSAGE_TYPE(m), GST_MESSAGE_EOS) << (error ? error->message : "") << "\n" << desc;
    if (error) g_error_free(error);
    gst_message_unref(m);
    gst_object_unref(bus);
    gst_element_set_state(p, GST_STATE_NULL);
    gst_object_unref(p);
  }
  static std::string clip_;
};
std::string Pipelines::clip_;

}  // namespace

TEST_F(Pipelines, WebcamParses) { expectParses({"webcam.sh", "10,10,40,40"}); }
TEST_F(Pipelines, RenderFileParses) {
  expectParses({"render-file.sh", clip_, "/tmp/out.webm", "60,40,30,30"});
}
TEST_F(Pipelines, SelectWithMouseParses) { expectParses({"select-with-mouse.sh", clip_}); }
TEST_F(Pipelines, SelectWithMouseRunsOnAnySize) { expectRunsToTheEnd({"select-with-mouse.sh", clip_}); }
TEST_F(Pipelines, FacesParses) {
  GstElementFactory* f = gst_element_factory_find("facedetect");
  if (!f) GTEST_SKIP() << "no facedetect (gstreamer1.0-opencv) here";
  gst_object_unref(f);
  expectParses({"faces.sh", clip_});
  expectRunsToTheEnd({"faces.sh", clip_});
}
// --help prints the script's header, its usage among it, and exits 0; a script short of its
// arguments prints the same and exits 2 (not bash's "1: input video").
TEST_F(Pipelines, HelpAndMissingArgumentsShowTheUsage) {
  for (const char* script : {"render-file.sh", "print-metadata.sh"}) {
    SCOPED_TRACE(script);
    std::string out;
    int status = -1;
    ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/" + script, "--help"}, &out, &status));
    EXPECT_TRUE(g_spawn_check_wait_status(status, nullptr)) << out;
    EXPECT_NE(out.find(std::string("Usage: ") + script), std::string::npos) << out;
    ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/" + script, "--print"}, &out, &status));
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << out;
    EXPECT_NE(out.find(std::string("Usage: ") + script), std::string::npos) << out;
    EXPECT_EQ(out.find("line "), std::string::npos) << "no bash error: " << out;
  }
}

TEST_F(Pipelines, PrintMetadataParses) { expectParses({"print-metadata.sh", clip_, "60,40,30,30"}); }

// A decoded frame of a file, as packed RGB.
struct RgbFrame {
  int width = 0, height = 0;
  std::vector<guint8> rgb;
  const guint8* at(int x, int y) const { return &rgb[size_t(y * width + x) * 3]; }
};

std::vector<RgbFrame> decode(const std::string& path) {
  GError* err = nullptr;
  GstElement* p = gst_parse_launch(
      ("filesrc location=" + path + " ! decodebin ! videoconvert ! video/x-raw,format=RGB ! "
       "appsink name=sink sync=false").c_str(), &err);
  std::vector<RgbFrame> frames;
  if (!p || err) {
    ADD_FAILURE() << (err ? err->message : "no pipeline");
    if (err) g_error_free(err);
    return frames;
  }
  GstElement* sink = gst_bin_get_by_name(GST_BIN(p), "sink");
  GstBus* bus = gst_element_get_bus(p);
  gst_element_set_state(p, GST_STATE_PLAYING);
  for (;;) {
    GstSample* sample = nullptr;
    // NULL at EOS, or when nothing came for 10 s (an error stops the stream without EOS).
    g_signal_emit_by_name(sink, "try-pull-sample", GstClockTime(10 * GST_SECOND), &sample);
    if (!sample) {
      gboolean eos = FALSE;
      g_object_get(sink, "eos", &eos, NULL);
      if (!eos) {
        GstMessage* m = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
        GError* e = nullptr;
        if (m) gst_message_parse_error(m, &e, nullptr);
        ADD_FAILURE() << "decoding " << path << " stopped: " << (e ? e->message : "timeout");
        if (e) g_error_free(e);
        if (m) gst_message_unref(m);
      }
      break;
    }
    GstStructure* s = gst_caps_get_structure(gst_sample_get_caps(sample), 0);
    RgbFrame f;
    gst_structure_get_int(s, "width", &f.width);
    gst_structure_get_int(s, "height", &f.height);
    GstMapInfo map;
    gst_buffer_map(gst_sample_get_buffer(sample), &map, GST_MAP_READ);
    const size_t stride = (size_t(f.width) * 3 + 3) & ~size_t(3);  // GStreamer's RGB rows
    for (int y = 0; y < f.height; ++y)
      f.rgb.insert(f.rgb.end(), map.data + y * stride, map.data + y * stride + f.width * 3);
    gst_buffer_unmap(gst_sample_get_buffer(sample), &map);
    gst_sample_unref(sample);
    frames.push_back(std::move(f));
  }
  gst_element_set_state(p, GST_STATE_NULL);
  gst_object_unref(bus);
  gst_object_unref(sink);
  gst_object_unref(p);
  return frames;
}

// The overlay's green (a box being tracked; particles are small dots, trails are orange).
bool green(const guint8* p) { return p[1] > 150 && p[0] < 120 && p[2] < 120; }

// The longest straight run of green pixels along rows (or columns) of a frame: a side of the
// box (31 px here, where the particles' dots make at most 14 without it).
struct GreenRun {
  int length = 0, x = 0, y = 0;  // where it starts
};
GreenRun longestGreenRun(const RgbFrame& f, bool along_rows) {
  GreenRun best;
  const int lines = along_rows ? f.height : f.width, steps = along_rows ? f.width : f.height;
  for (int l = 0; l < lines; ++l) {
    int run = 0;
    for (int k = 0; k <= steps; ++k) {
      const int x = along_rows ? k : l, y = along_rows ? l : k;
      if (k < steps && green(f.at(x, y))) {
        ++run;
        continue;
      }
      if (run > best.length)
        best = {run, along_rows ? k - run : l, along_rows ? l : k - run};
      run = 0;
    }
  }
  return best;
}

// The render decodes to every frame of the clip, each with the tracked box's green sides
// (the clip itself has none): on the first frame where the roi put it.
TEST_F(Pipelines, RenderFileRuns) {
  const std::string out = clip_ + ".out.webm";
  std::string log;
  int status = -1;
  ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/render-file.sh", clip_, out, "60,40,30,30"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  const std::vector<RgbFrame> rendered = decode(out), clip = decode(clip_);
  g_remove(out.c_str());
  ASSERT_EQ(rendered.size(), 30u) << "every frame rendered";
  ASSERT_EQ(clip.size(), 30u);
  for (const RgbFrame& f : clip) {
    ASSERT_LT(longestGreenRun(f, true).length, 3) << "no green line in the clip";
    ASSERT_LT(longestGreenRun(f, false).length, 3);
  }
  for (size_t i = 0; i < rendered.size(); ++i) {
    ASSERT_EQ(rendered[i].width, 160);
    ASSERT_EQ(rendered[i].height, 120);
    EXPECT_GE(longestGreenRun(rendered[i], true).length, 24) << "a box's side on frame " << i;
    EXPECT_GE(longestGreenRun(rendered[i], false).length, 24) << "a box's side on frame " << i;
  }
  // On the first frame the box is the roi's: sides of 30 px from (60, 40).
  const GreenRun top = longestGreenRun(rendered[0], true), left = longestGreenRun(rendered[0], false);
  EXPECT_NEAR(top.length, 30, 3);
  EXPECT_NEAR(top.x, 60, 2);
  EXPECT_NEAR(left.length, 30, 3);
  EXPECT_NEAR(left.y, 40, 2);
}

// What print-metadata.sh prints on the clip with TRACKER=`tracker`; it must exit 0.
std::string printMetadata(const std::string& clip, const std::string& tracker) {
  std::string log;
  int status = -1;
  EXPECT_TRUE(run({"env", "TRACKER=" + tracker, "bash", sourceDir() + "/pipelines/print-metadata.sh",
                   clip, "60,40,30,30"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  return log;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t pos = 0; (pos = text.find(what, pos)) != std::string::npos; ++pos) ++n;
  return n;
}

TEST_F(Pipelines, PrintMetadataPrintsTheTrack) {
  const std::string log = printMetadata(clip_, "swarmtrack");
  EXPECT_EQ(count(log, "swarmtrack, timestamp"), 30) << log.substr(0, 2000);
}

// Lost, found and ended messages are printed too (a lost-threshold of 1 makes the track lost
// after 3 frames below a perfect confidence; found-threshold may not be below it).
TEST_F(Pipelines, PrintMetadataPrintsLostMessages) {
  const std::string log = printMetadata(clip_, "swarmtrack lost-threshold=1 found-threshold=1");
  EXPECT_GE(count(log, "swarmtrack-lost, timestamp"), 1) << log.substr(0, 2000);
}

// The element's warnings reach the user (gst-launch prints them on stdout, among the
// messages the script keeps only the track's of), and the exit status is gst-launch's.
TEST_F(Pipelines, PrintMetadataShowsTheElementsWarnings) {
  std::string log;
  int status = -1;
  ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/print-metadata.sh", clip_, "60,40,0,0"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  EXPECT_NE(log.find("Ignored roi \"60,40,0,0\""), std::string::npos) << log;
  ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/print-metadata.sh", clip_ + ".missing",
                   "60,40,30,30"}, &log, &status));
  // gst-launch's own failure, not the filter's 1 for "printed nothing".
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 1) << log;
}

TEST_F(Pipelines, PrintMetadataWithTheRagdoll) {
  const std::string log = printMetadata(clip_, "ragdolltrack");
  EXPECT_EQ(count(log, "ragdolltrack, timestamp"), 30) << log.substr(0, 2000);
}
