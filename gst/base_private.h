/* GstSwarmtrackBase's instance data, shared by its two halves: gstswarmtrackbase.cpp (the
 * GObject: properties, signals, events) and base_streaming.cpp (the per-frame step). */
#pragma once

#include <array>
#include <string>
#include <vector>

#include "detector_pace.h"
#include "frame_convert.h"
#include "gstswarmtrackbase.h"
#include "mouse_selection.h"
#include "object_lock.h"
#include "overlay.h"
#include "target_requests.h"
#include "track_drawing.h"
#include "track_set.h"

namespace swarmtrack::base {

constexpr guint kDefaultDraw = kDrawBox | kDrawIds;
constexpr double kDefaultLostThreshold = 0.25;
constexpr guint kDefaultMaxTargets = 16;
constexpr guint kMaxTargets = 256;

// A warning about a setting given before the element had a bus.
struct PendingWarning {
  std::string text;
  bool refused;  // refused or adjusted (else: used, but expected to be slow)
};

// The base's settings that are plain values: each is one row of the property table
// (base_interface.cpp), and each frame takes a copy of them all (State::now).
struct StreamSettings {
  gboolean post_messages = FALSE;
  double lost_threshold = kDefaultLostThreshold;
  guint max_targets = kDefaultMaxTargets;
  Correction correction = Correction::Always;  // measured: docs/design/detection-rounds.md
  guint detection_interval = 0;  // frames from one detector run to the next (0: inferred)
  DetectionRules rules;
  guint lost_timeout = 0;        // frames lost after which a track ends (0: never)
  gboolean reacquire = TRUE;     // a lost track searches the whole frame
  guint trail_length = kDefaultTrailLength;
};

// What the user asked for; read and written under the object lock.
struct Settings {
  TargetRequests requests;
  MouseSelection mouse;
  StreamSettings stream;
  guint draw = kDefaultDraw;
  double found_threshold = 0.0;  // each element's own default (gst_swarmtrack_base_class_install_found_threshold)
  bool params_dirty = false;
  GQuark roi_from = 0;  // roi_type of the upstream detections that seed tracks
  gboolean mouse_select = TRUE;  // press-drag-release in the video window sets the target
  // The last lost and found thresholds that made sense together (found not below lost), to
  // go back to when a setting crosses them (refuseCrossedThresholds).
  bool valid_thresholds_known = false;
  double valid_lost = 0.0, valid_found = 0.0;
  std::vector<PendingWarning> pending_warnings;  // for when the element joins a pipeline
  std::vector<double> read_only_told;  // the read-only rows' values last notified
};

// What the stream built; touched only by the streaming thread (and by state changes, when
// no streaming thread runs).
struct State {
  TrackSet tracks;
  cv::Size size;
  cv::Mat bgr;
  std::array<cv::Mat, WorkingScale::kSteps + 1> working;  // a picture per working scale
  ConvertScratch scratch;
  Overlay overlay;
  bool new_stream = false;  // a STREAM_START came: restart before the next frame
  bool failed = false;      // this buffer's preparation failed: its transform returns an error
  DetectorPace pace;  // which frames are detection rounds, since the stream (re)started
  size_t refused_births = 0;  // this frame's, by max-targets
  bool warned_max = false;    // once a stream
  // This frame's snapshot of the settings, and buffers reused from frame to frame.
  StreamSettings now;
  guint draw = 0;
  DetectionRules rules;  // now.rules resolved for the detection interval
  std::vector<Detection> detections;
  bool round = false;  // this frame is a detection round (roi-from)
  TargetChanges changes;
  std::vector<LiveTrack> live;
  std::vector<unsigned> ended_ids;
  std::vector<unsigned> unbuilt;  // tracks whose core could not be built on this frame
  std::vector<std::string> fatals;  // per track, when several are stepped in parallel
  std::vector<cv::Rect> search_tiles;  // this frame's, of the lost tracks
  std::vector<guint> read_only_changed;  // publishTracks's
};

struct Private {
  Settings settings;
  State state;
};

Private* priv(GstSwarmtrackBase* self);

// base_interface.cpp: the base's properties and action signals. The ones below by id (their
// values are not plain: strings, or a setting with side effects); every other one is a row of
// the property table, from id PROP_TABLE on.
enum {
  PROP_0,
  PROP_ROI,
  PROP_TRACKS,
  PROP_ROI_FROM,
  PROP_MOUSE_SELECT,
  PROP_TABLE
};
void install_properties(GObjectClass* klass);
void install_signals(GstSwarmtrackBaseClass* klass);
// A row of the property table set from, or read into, `value` (object lock held); false when
// `prop_id` is not one of them.
bool set_table_property(Settings& s, guint prop_id, const GValue* value);
bool get_table_property(const Settings& s, guint prop_id, GValue* value);
// The ids of the read-only rows whose value changed since they were last notified (a frame,
// or a signal, changed them under the application), into `changed`; they count as notified
// now. Object lock held; `changed` keeps its storage from call to call.
void read_only_changes(Settings& s, std::vector<guint>& changed);
// g_object_notify for a base property whose value changed other than by g_object_set (the
// targets by a signal or the mouse, the tracks after a frame). Without the object lock.
void notify(GstSwarmtrackBase* self, guint prop_id);

// gstswarmtrackbase.cpp, object lock held: when found-threshold is below lost-threshold
// (a lost track would be found again while still below the lost level), both go back to the
// last pair that made sense; the warning to give then, or "".
std::string refuseCrossedThresholds(GstSwarmtrackBase* self);

// base_settings.cpp: GObject's set/get of the base's properties, and the action signals.
void set_property(GObject* object, guint prop_id, const GValue* value, GParamSpec* pspec);
void get_property(GObject* object, guint prop_id, GValue* value, GParamSpec* pspec);
void set_target(GstSwarmtrackBase* self, gdouble x, gdouble y, gdouble w, gdouble h);
guint add_target(GstSwarmtrackBase* self, gdouble x, gdouble y, gdouble w, gdouble h);
gboolean remove_target(GstSwarmtrackBase* self, guint id);
void reset(GstSwarmtrackBase* self);
// roi and tracks, and read-only rows that changed, other than by g_object_set (without the
// object lock).
void notify_targets(GstSwarmtrackBase* self);
// base_streaming.cpp: tells the user's side the state's live tracks and ended ids (roi,
// tracks and read-only rows notified where they changed; the ended ids taken).
void report_tracks(GstSwarmtrackBase* self);

// base_events.cpp: caps, start, stop; before READY, the warnings held back (false: failed);
// a navigation event (the mouse selects a target); flushes and new streams on the sink pad.
gboolean set_info(GstVideoFilter* filter, GstCaps*, GstVideoInfo*, GstCaps*, GstVideoInfo* out);
gboolean start(GstBaseTransform* trans);
gboolean stop(GstBaseTransform* trans);
bool post_pending_warnings(GstSwarmtrackBase* self);
void select_with_mouse(GstSwarmtrackBase* self, GstEvent* event);
void follow_stream(GstSwarmtrackBase* self, GstEvent* event);

// gstswarmtrackbase.cpp: a warning about a setting, on the bus.
void post_setting_warning(GstSwarmtrackBase* self, const PendingWarning& w);

// base_streaming.cpp: the GstBaseTransform steps.
void beforeTransform(GstBaseTransform* trans, GstBuffer* buf);
GstFlowReturn transformIp(GstBaseTransform* trans, GstBuffer* buf);

}  // namespace swarmtrack::base
