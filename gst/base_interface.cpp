/* What users see of GstSwarmtrackBase: its properties and action signals, with their
 * documentation. */
#include "base_private.h"
#include "base_types.h"
#include "property_table.h"

namespace swarmtrack::base {

namespace {
// Every plain setting of the base: one row each (its GParamSpec, set and get). A row without
// a setter is read-only, and notifies when a frame changes it.
const Property < Settings > kTable[] = {
  {PropertyKind::Boolean, "post-messages", "Post messages",
      "Post an element message (named after the element) with the track on every frame. "
      "Lost, found and ended messages are always posted.", 0, 0, nullptr,
      SWARMTRACK_FIELD (Settings, stream.post_messages)},
  {PropertyKind::Double, "lost-threshold", "Lost threshold",
      "The target counts as lost after 3 frames with confidence below this", 0.0, 1.0,
      nullptr, SWARMTRACK_FIELD (Settings, stream.lost_threshold)},
  {PropertyKind::UInt, "max-targets", "Maximum targets",
      "How many targets are tracked at most (roi boxes beyond are ignored, add-target "
      "refuses more; lowered while tracks run, it ends none of them)", 1, kMaxTargets, nullptr, SWARMTRACK_FIELD (Settings, stream.max_targets)},
  {PropertyKind::Enum, "correction", "Correction",
      "What a roi-from detection matched to a track does to it (always: the tracker "
      "starts again from the detection's box, keeping the track's id; measured best on "
      "MOTChallenge sequences: README, \"Targets from an upstream detector\")", 0, 0,
      gst_swarmtrack_correction_get_type, SWARMTRACK_FIELD (Settings, stream.correction)},
  {PropertyKind::UInt, "lost-timeout", "Lost timeout",
      "A track lost for this many frames in a row ends, with an <element>-ended message "
      "(0: tracks never end by themselves)", 0, G_MAXUINT, nullptr,
      SWARMTRACK_FIELD (Settings, stream.lost_timeout)},
  {PropertyKind::UInt, "detection-interval", "Detection interval",
      "With roi-from: the detector runs every this many frames, from the stream's first "
      "(a run that found nothing leaves no meta); those frames, and any carrying a "
      "detection, are detection rounds, which confirm and end tracks. 0 (the default): "
      "inferred, as the smallest gap seen twice between the last 9 frames that carried "
      "detections, counted from the last of them (until two did, only frames carrying "
      "detections are rounds)", 0, 10000, nullptr,
      SWARMTRACK_FIELD (Settings, stream.detection_interval)},
  {PropertyKind::UInt, "confirm-rounds", "Confirm rounds",
      "With roi-from: a new detection starts a tentative track, reported (with its id, "
      "meta and messages) once detections matched it on this many rounds in a row (in "
      "the stream's first rounds, at once); one a round does not match ends unseen. 0: "
      "for the detection-interval, 3 rounds with a detector on every frame, 2 with one "
      "every 2 frames or more", 0, 100, nullptr,
      SWARMTRACK_FIELD (Settings, stream.rules.confirm_rounds)},
  {PropertyKind::UInt, "lost-rounds", "Lost rounds",
      "With roi-from: a track started by detections that no detection matches for this "
      "many rounds in a row is reported lost (an <element>-lost message, reason "
      "no-detections); the visual tracker carries it in between and after, and it is "
      "found again, with its id, by a detection that matches it (its look answering at a "
      "likeness of 0.5 or more, no other track overlapping it), or by a new track about to "
      "be confirmed within a diagonal of it that its look answers at 0.2 or more (or that "
      "it overlaps, where no other followed track is near it). At end-rounds or above, it "
      "ends without going lost (unless no other followed track is near it). 0: for the "
      "detection-interval, as confirm-rounds' default, except for an element whose tracker "
      "does not hold a missed object between rounds (swarmtrack): its track is reported lost "
      "once its unmatched rounds span three frames (1 round with a detector every 3rd frame "
      "or sparser), still matched as a followed track until the rounds above. Set, it is "
      "the rounds of every element",
      0, 1000, nullptr, SWARMTRACK_FIELD (Settings, stream.rules.lost_rounds)},
  {PropertyKind::UInt, "end-rounds", "End rounds",
      "With roi-from: a track started by detections that no detection matches for this "
      "many rounds in a row ends, with an <element>-ended message (reason "
      "no-detections). 0: for the detection-interval, 30 frames' worth (30 rounds with a "
      "detector on every frame, 6 with one every 5th frame; at least confirm-rounds' "
      "default), counting only the rounds another followed track was within two of its "
      "diagonals: a track with nobody near ends after 300 frames' worth. A value set here "
      "is the life, alone or not (only 0 keeps the longer life alone)",
      0, 1000, nullptr,
      SWARMTRACK_FIELD (Settings, stream.rules.end_rounds)},
  {PropertyKind::UInt, "trail-length", "Trail length",
      "How many of the centroid's last positions draw=trails draws", 0, Trail::kLength,
      nullptr, SWARMTRACK_FIELD (Settings, stream.trail_length)},
  {PropertyKind::Boolean, "reacquire", "Re-acquire",
      "While a track is lost, search the whole frame for the target's first look (a tile "
      "per frame, up to 256x256 pixels or what tracking reads), and put the tracker there "
      "when it answers clearly better than any look-alike of the first frame did; the "
      "track then goes on with the same id, and an <element>-found message once its "
      "confidence is back", 0, 0, nullptr, SWARMTRACK_FIELD (Settings, stream.reacquire)},
  {PropertyKind::UInt, "live-tracks", "Live tracks",
      "How many tracks live after the last frame, lost ones included (each reported, with "
      "its id: the first part of tracks)", 0, G_MAXUINT, nullptr,
      [](const Settings & s) { return double (s.requests.liveCount ()); }, nullptr},
};
constexpr guint kTableSize = G_N_ELEMENTS (kTable);

GParamSpec *base_pspecs[PROP_TABLE + kTableSize];

void
install (GObjectClass * klass, guint prop_id, GParamSpec * pspec)
{
  base_pspecs[prop_id] = pspec;
  g_object_class_install_property (klass, prop_id, pspec);
}

const Property < Settings > *
row (guint prop_id)
{
  return prop_id >= PROP_TABLE && prop_id < PROP_TABLE + kTableSize ?
      &kTable[prop_id - PROP_TABLE] : nullptr;
}
}

void
notify (GstSwarmtrackBase * self, guint prop_id)
{
  g_object_notify_by_pspec (G_OBJECT (self), base_pspecs[prop_id]);
}

bool
set_table_property (Settings & s, guint prop_id, const GValue * value)
{
  const Property < Settings > *p = row (prop_id);
  if (!p || !p->set)
    return false;
  std::string unused;           // no odd-sized base settings
  property_set (*p, s, value, &unused);
  return true;
}

bool
get_table_property (const Settings & s, guint prop_id, GValue * value)
{
  const Property < Settings > *p = row (prop_id);
  if (!p)
    return false;
  property_get (*p, s, value);
  return true;
}

void
read_only_changes (Settings & s, std::vector < guint > &changed)
{
  changed.clear ();
  if (s.read_only_told.empty ())        // first call: what the defaults were
    for (const Property < Settings > &p:kTable)
      if (!p.set)
        s.read_only_told.push_back (p.get (Settings ()));
  size_t k = 0;                 // the read-only rows, in table order
  for (guint i = 0; i < kTableSize; ++i) {
    if (kTable[i].set)
      continue;
    const double now = kTable[i].get (s);
    if (now != s.read_only_told[k])
      changed.push_back (PROP_TABLE + i);
    s.read_only_told[k++] = now;
  }
}

void
install_properties (GObjectClass * gobject_class)
{
  const GParamFlags rw = GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING);
  const GParamFlags ro = GParamFlags (G_PARAM_READABLE | G_PARAM_STATIC_STRINGS);
  install (gobject_class, PROP_ROI,
      g_param_spec_string ("roi", "Region of interest",
          "The targets as \"x,y,w,h\" in pixels of the incoming frames, several separated by "
          "\";\". Setting it (also while playing) starts new tracks on the next frame, with "
          "new ids (see tracks); an empty string stops tracking. A box partly outside the "
          "frame is clipped; a malformed value is refused with a warning.", "",
          GParamFlags (rw | G_PARAM_EXPLICIT_NOTIFY)));
  install (gobject_class, PROP_TRACKS,
      g_param_spec_string ("tracks", "Tracks",
          "The live tracks as \"id:x,y,w,h\" separated by \";\" (after the last frame), then "
          "the targets set and not started yet. The id is the ROI meta's id.", "", ro));
  install (gobject_class, PROP_ROI_FROM,
      g_param_spec_string ("roi-from", "ROI from",
          "roi_type of upstream GstVideoRegionOfInterestMeta (e.g. \"face\" from facedetect) "
          "whose detections start a track where none is; empty: none", "", rw));
  install (gobject_class, PROP_MOUSE_SELECT,
      g_param_spec_boolean ("mouse-select", "Mouse select",
          "Pressing, dragging and releasing the first mouse button in the video window sets "
          "the target (GstNavigation events from the display sink)", TRUE, rw));
  const Settings defaults;
  for (guint i = 0; i < kTableSize; ++i)
    install (gobject_class, PROP_TABLE + i,
        property_spec (kTable[i], defaults, kTable[i].set ? rw : ro));
}

void
install_signals (GstSwarmtrackBaseClass * klass)
{
  const GType type = G_TYPE_FROM_CLASS (klass);
  const GSignalFlags action = GSignalFlags (G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION);
  /**
   * GstSwarmtrackBase::add-target:
   * @element: the element
   * @x: left edge of the box, in pixels of the incoming frames
   * @y: top edge of the box, in pixels
   * @width: width of the box, in pixels (positive)
   * @height: height of the box, in pixels (positive)
   *
   * Tracks the box as well, from the next frame on.
   *
   * Returns: its track id (the ROI meta's id), or 0 when max-targets are tracked already or
   * the box is refused (a warning says why).
   */
  g_signal_new ("add-target", type, action,
      G_STRUCT_OFFSET (GstSwarmtrackBaseClass, add_target), NULL, NULL, NULL, G_TYPE_UINT, 4,
      G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /**
   * GstSwarmtrackBase::remove-target:
   * @element: the element
   * @id: a track id, as add-target returned it, as the ROI meta carries it, or as the
   *   tracks property lists it (tracks started from upstream detections too)
   *
   * Stops that track on the next frame, with an <element>-ended message.
   *
   * Returns: whether there was a target or live track with that id.
   */
  g_signal_new ("remove-target", type, action,
      G_STRUCT_OFFSET (GstSwarmtrackBaseClass, remove_target), NULL, NULL, NULL,
      G_TYPE_BOOLEAN, 1, G_TYPE_UINT);
  /**
   * GstSwarmtrackBase::set-target:
   * @element: the element
   * @x: left edge of the box, in pixels of the incoming frames
   * @y: top edge of the box, in pixels
   * @width: width of the box, in pixels (positive)
   * @height: height of the box, in pixels (positive)
   *
   * Tracks the box from the next frame on, instead of every current user target.
   */
  g_signal_new ("set-target", type, action,
      G_STRUCT_OFFSET (GstSwarmtrackBaseClass, set_target), NULL, NULL, NULL, G_TYPE_NONE, 4,
      G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /**
   * GstSwarmtrackBase::reset:
   * @element: the element
   *
   * Ends every track (those from upstream detections too): buffers pass untouched until a
   * new target is set or detected.
   */
  g_signal_new ("reset", type, action,
      G_STRUCT_OFFSET (GstSwarmtrackBaseClass, reset), NULL, NULL, NULL, G_TYPE_NONE, 0);
}

}  // namespace swarmtrack::base
