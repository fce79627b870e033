// Every script in pipelines/ builds a pipeline that parses, and the file ones run.
#include <glib/gstdio.h>
#include <gst/gst.h>
#include <unistd.h>
#include <gtest/gtest.h>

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

  void expectParses(const std::vector<std::string>& script_args) {
    std::vector<std::string> args = {"bash", sourceDir() + "/pipelines/" + script_args[0],
                                     "--print"};
    args.insert(args.end(), script_args.begin() + 1, script_args.end());
    std::string desc;
    int status = -1;
    ASSERT_TRUE(run(args, &desc, &status));
    ASSERT_EQ(status, 0) << desc;
    GError* err = nullptr;
    GstElement* p = gst_parse_launch(desc.c_str(), &err);
    EXPECT_EQ(err, nullptr) << script_args[0] << ": " << (err ? err->message : "") << "\n" << desc;
    if (p) gst_object_unref(p);
    if (err) g_error_free(err);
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
TEST_F(Pipelines, FacesParses) {
  GstElementFactory* f = gst_element_factory_find("facedetect");
  if (!f) GTEST_SKIP() << "no facedetect (gstreamer1.0-opencv) here";
  gst_object_unref(f);
  expectParses({"faces.sh", clip_});
}
TEST_F(Pipelines, PrintMetadataParses) { expectParses({"print-metadata.sh", clip_, "60,40,30,30"}); }

TEST_F(Pipelines, RenderFileRuns) {
  const std::string out = clip_ + ".out.webm";
  std::string log;
  int status = -1;
  ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/render-file.sh", clip_, out, "60,40,30,30"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  GStatBuf st;
  ASSERT_EQ(g_stat(out.c_str(), &st), 0);
  EXPECT_GT(st.st_size, 1000);
  g_remove(out.c_str());
}

TEST_F(Pipelines, PrintMetadataPrintsTheTrack) {
  std::string log;
  int status = -1;
  ASSERT_TRUE(run({"bash", sourceDir() + "/pipelines/print-metadata.sh", clip_, "60,40,30,30"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  int lines = 0;
  for (size_t pos = 0; (pos = log.find("track, timestamp", pos)) != std::string::npos; ++pos)
    ++lines;
  EXPECT_EQ(lines, 30) << log.substr(0, 2000);
}

TEST_F(Pipelines, PrintMetadataWithTheRagdoll) {
  std::string log;
  int status = -1;
  ASSERT_TRUE(run({"env", "TRACKER=ragdolltrack", "bash",
                   sourceDir() + "/pipelines/print-metadata.sh", clip_, "60,40,30,30"},
                  &log, &status));
  EXPECT_EQ(status, 0) << log;
  int lines = 0;
  for (size_t pos = 0; (pos = log.find("ragdolltrack, timestamp", pos)) != std::string::npos; ++pos)
    ++lines;
  EXPECT_EQ(lines, 30) << log.substr(0, 2000);
}
