#include "gsttrackerbase.h"
#include "object_lock.h"

#include <algorithm>
#include <deque>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "frame_convert.h"
#include "gst/swarmtrack/particlemeta.h"
#include "overlay.h"
#include "roi_parse.h"
#include "swarmtrack/tracker.h"

#include <opencv2/imgproc.hpp>

GST_DEBUG_CATEGORY_STATIC (gst_tracker_base_debug);
#define GST_CAT_DEFAULT gst_tracker_base_debug

namespace {

constexpr guint kDefaultDraw = GST_TRACKER_DRAW_BOX;
constexpr double kDefaultLostThreshold = 0.25;
constexpr double kDefaultFoundThreshold = 0.4;
constexpr size_t kTrailLength = 64;
constexpr guint kDefaultMaxTargets = 16;
constexpr double kDetectionOverlap = 0.2;  // IoU above which a detection is of a track
constexpr guint kMaxTargets = 256;

// What the user asked for; read and written under the object lock.
struct Target {
  guint id;
  cv::Rect2d box;
};

struct Settings {
  std::string roi;
  std::vector<Target> targets;  // as the user set them; the stream follows on the next frame
  bool targets_dirty = false;
  guint next_track_id = 1;
  guint max_targets = kDefaultMaxTargets;
  guint draw = kDefaultDraw;
  gboolean post_messages = FALSE;
  double lost_threshold = kDefaultLostThreshold;
  double found_threshold = kDefaultFoundThreshold;
  bool params_dirty = false;
  GQuark roi_from = 0;  // roi_type of the upstream detections that seed tracks
  GstTrackerCorrection correction = GST_TRACKER_CORRECT_WHEN_LOST;
  guint lost_timeout = 0;  // frames lost after which a track ends (0: never)
  gboolean mouse_select = TRUE;  // press-drag-release in the video window sets the target
  bool pressed = false;          // a drag is under way, from press_at
  cv::Point2d press_at;
  bool clear_seeded = false;  // reset: detection-seeded tracks end too
};

// One target followed by its own core tracker.
struct Track {
  guint id = 0;
  std::unique_ptr<swarmtrack::Tracker> tracker;
  bool need_init = true;
  cv::Rect2d target_box;  // as the user set it
  cv::Rect2d box;         // where the target is now
  bool lost = false;
  guint lost_for = 0;    // frames in a row
  gint parent_id = -1;   // the upstream detection it comes from (roi-from), or -1
  bool seeded = false;   // started by a detection rather than by the user
  std::deque<cv::Point2f> trail;
  std::vector<swarmtrack::ParticleSample> particles;
  std::vector<swarmtrack::LinkSample> links;
  // This frame's outcome.
  swarmtrack::Estimate estimate;
  bool lost_changed = false;
  std::string failure;  // what OpenCV said, when tracking failed on this frame

  // Starts this target again on the next frame, from `from`.
  void rearm(const cv::Rect2d& from) {
    tracker.reset();
    box = from;
    need_init = true;
    lost = false;
    trail.clear();
  }
};

// What the stream built; touched only by the streaming thread (and by state changes, when
// no streaming thread runs).
struct State {
  std::vector<Track> tracks;
  cv::Size size;
  cv::Mat bgr, scratch;
  swarmtrack::Overlay overlay;

  void rearm(bool from_target) {
    for (Track& t : tracks) t.rearm(from_target ? t.target_box : t.box);
  }
  // Follows the user's targets: tracks no longer wanted end, new ones start. Tracks seeded
  // by detections stay unless `clear_seeded`.
  void follow(const std::vector<Target>& targets, bool clear_seeded) {
    std::vector<Track> kept;
    if (!clear_seeded)
      for (Track& t : tracks)
        if (t.seeded) kept.push_back(std::move(t));
    for (const Target& want : targets) {
      auto it = std::find_if(tracks.begin(), tracks.end(),
                             [&](const Track& t) { return t.id == want.id; });
      if (it != tracks.end()) {
        kept.push_back(std::move(*it));
        continue;
      }
      Track t;
      t.id = want.id;
      t.target_box = t.box = want.box;
      kept.push_back(std::move(t));
    }
    tracks = std::move(kept);
  }
};

}  // namespace

struct GstTrackerBasePrivate {
  Settings settings;
  State state;
};
using Private = GstTrackerBasePrivate;

enum {
  PROP_0,
  PROP_ROI,
  PROP_DRAW,
  PROP_POST_MESSAGES,
  PROP_LOST_THRESHOLD,
  PROP_FOUND_THRESHOLD,
  PROP_MAX_TARGETS,
  PROP_ROI_FROM,
  PROP_CORRECTION,
  PROP_LOST_TIMEOUT,
  PROP_MOUSE_SELECT,
};

enum { SIGNAL_SET_TARGET, SIGNAL_RESET, SIGNAL_ADD_TARGET, SIGNAL_REMOVE_TARGET, N_SIGNALS };
static guint signals[N_SIGNALS];

G_DEFINE_ABSTRACT_TYPE_WITH_CODE (GstTrackerBase, gst_tracker_base, GST_TYPE_VIDEO_FILTER,
    G_ADD_PRIVATE (GstTrackerBase)
    GST_DEBUG_CATEGORY_INIT (gst_tracker_base_debug, "trackerbase", 0,
        "swarmtrack elements' shared base"));

static Private *
priv (GstTrackerBase * self)
{
  return static_cast < Private * >(gst_tracker_base_get_instance_private (self));
}

GType
gst_tracker_correction_get_type (void)
{
  static GType type = 0;
  static const GEnumValue values[] = {
    {GST_TRACKER_CORRECT_NEVER, "Detections only start tracks where there is none", "never"},
    {GST_TRACKER_CORRECT_WHEN_LOST, "A lost track restarts from an overlapping detection",
        "when-lost"},
    {GST_TRACKER_CORRECT_ALWAYS, "Every overlapped track restarts from the detection",
        "always"},
    {0, NULL, NULL}
  };
  if (g_once_init_enter (&type)) {
    GType t = g_enum_register_static ("GstTrackerCorrection", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

GType
gst_tracker_draw_flags_get_type (void)
{
  static GType type = 0;
  static const GFlagsValue values[] = {
    {GST_TRACKER_DRAW_BOX, "The estimated bounding box", "box"},
    {GST_TRACKER_DRAW_CENTROID, "The weighted centroid", "centroid"},
    {GST_TRACKER_DRAW_PARTICLES, "Every particle, coloured by its weight", "particles"},
    {GST_TRACKER_DRAW_TRAILS, "The centroid's recent path", "trails"},
    {GST_TRACKER_DRAW_LINKS, "Links between particles, coloured by strain", "links"},
    {GST_TRACKER_DRAW_MASSES, "Particles coloured by their mass", "masses"},
    {0, NULL, NULL}
  };
  if (g_once_init_enter (&type)) {
    GType t = g_flags_register_static ("GstTrackerDrawFlags", values);
    g_once_init_leave (&type, t);
  }
  return type;
}

#define VIDEO_FORMATS \
  "{ RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR, I420, NV12 }"

static std::string
box_to_string (const cv::Rect2d & b)
{
  gchar buf[4][G_ASCII_DTOSTR_BUF_SIZE];
  gchar *s = g_strdup_printf ("%s,%s,%s,%s",
      g_ascii_formatd (buf[0], sizeof buf[0], "%.6g", b.x),
      g_ascii_formatd (buf[1], sizeof buf[1], "%.6g", b.y),
      g_ascii_formatd (buf[2], sizeof buf[2], "%.6g", b.width),
      g_ascii_formatd (buf[3], sizeof buf[3], "%.6g", b.height));
  std::string out (s);
  g_free (s);
  return out;
}

/* Object lock held. The roi property shows the targets as the user set them. */
static void
targets_changed (Settings & s)
{
  s.roi.clear ();
  for (const Target & t:s.targets)
    s.roi += (s.roi.empty ()? "" : ";") + box_to_string (t.box);
  s.targets_dirty = true;
}

/* Object lock held: these targets replace every current one, each with a new track id. */
static void
request_targets (GstTrackerBase * self, const std::vector < cv::Rect2d > &boxes)
{
  Settings & s = priv (self)->settings;
  s.targets.clear ();
  for (const cv::Rect2d & b:boxes)
    s.targets.push_back ({s.next_track_id++, b});
  targets_changed (s);
}

/* Object lock held. */
static void
request_clear (GstTrackerBase * self)
{
  Settings & s = priv (self)->settings;
  s.targets.clear ();
  s.clear_seeded = true;
  targets_changed (s);
}

static double
iou (const cv::Rect2d & a, const cv::Rect2d & b)
{
  const double inter = (a & b).area ();
  return inter > 0 ? inter / (a.area () + b.area () - inter) : 0.0;
}

/* Object lock held (track ids come from the settings). Upstream detections of the roi-from
 * type start tracks where none is, and may restart the tracks they overlap. */
static void
seed_from_detections (GstTrackerBase * self, GstBuffer * buf, Settings & s, State & st)
{
  if (!s.roi_from)
    return;
  const cv::Rect2d frame (0, 0, st.size.width, st.size.height);
  gpointer state = NULL;
  while (GstMeta * m = gst_buffer_iterate_meta_filtered (buf, &state,
          GST_VIDEO_REGION_OF_INTEREST_META_API_TYPE)) {
    const auto *d = reinterpret_cast < GstVideoRegionOfInterestMeta * >(m);
    if (d->roi_type != s.roi_from)
      continue;
    const cv::Rect2d box = cv::Rect2d (d->x, d->y, d->w, d->h) & frame;
    if (box.width < 1 || box.height < 1)
      continue;
    Track *best = nullptr;
    double best_iou = kDetectionOverlap;
    for (Track & t:st.tracks) {
      const double overlap = iou (t.box, box);
      if (overlap > best_iou) {
        best_iou = overlap;
        best = &t;
      }
    }
    if (best) {
      if (s.correction == GST_TRACKER_CORRECT_ALWAYS ||
          (s.correction == GST_TRACKER_CORRECT_WHEN_LOST && best->lost)) {
        GST_DEBUG_OBJECT (self, "track %u restarted from detection %d", best->id, d->id);
        best->rearm (box);
        best->parent_id = d->id;
      }
      continue;
    }
    if (st.tracks.size () >= s.max_targets)
      continue;
    Track t;
    t.id = s.next_track_id++;
    t.target_box = t.box = box;
    t.parent_id = d->id;
    t.seeded = true;
    GST_INFO_OBJECT (self, "track %u started from detection %d", t.id, d->id);
    st.tracks.push_back (std::move (t));
  }
}

static bool
valid_box (GstTrackerBase * self, gdouble x, gdouble y, gdouble w, gdouble h)
{
  if (w > 0 && h > 0 && std::isfinite (x) && std::isfinite (y) && std::isfinite (w)
      && std::isfinite (h))
    return true;
  GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS,
      ("Ignored target %g,%g,%g,%g: it needs a finite position and a positive width and "
          "height. The targets are unchanged.", x, y, w, h), (NULL));
  return false;
}

void
gst_tracker_base_settings_changed (GstTrackerBase * self)
{
  priv (self)->settings.params_dirty = true;
}

static void
gst_tracker_base_set_target (GstTrackerBase * self, gdouble x, gdouble y, gdouble w, gdouble h)
{
  if (!valid_box (self, x, y, w, h))
    return;
  TRACKER_OBJECT_LOCK (self);
  request_targets (self, {cv::Rect2d (x, y, w, h)});
  TRACKER_OBJECT_UNLOCK (self);
}

static guint
gst_tracker_base_add_target (GstTrackerBase * self, gdouble x, gdouble y, gdouble w, gdouble h)
{
  if (!valid_box (self, x, y, w, h))
    return 0;
  TRACKER_OBJECT_LOCK (self);
  Settings & s = priv (self)->settings;
  guint id = 0;
  const guint max = s.max_targets;
  if (s.targets.size () < max) {
    id = s.next_track_id++;
    s.targets.push_back ({id, cv::Rect2d (x, y, w, h)});
    targets_changed (s);
  }
  TRACKER_OBJECT_UNLOCK (self);
  if (!id)
    GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS,
        ("Ignored target %g,%g,%g,%g: already %u targets (max-targets).", x, y, w, h, max),
        (NULL));
  return id;
}

static gboolean
gst_tracker_base_remove_target (GstTrackerBase * self, guint id)
{
  TRACKER_OBJECT_LOCK (self);
  Settings & s = priv (self)->settings;
  const size_t before = s.targets.size ();
  s.targets.erase (std::remove_if (s.targets.begin (), s.targets.end (),
          [id](const Target & t) { return t.id == id; }), s.targets.end ());
  const bool removed = s.targets.size () != before;
  if (removed)
    targets_changed (s);
  TRACKER_OBJECT_UNLOCK (self);
  return removed;
}

static void
gst_tracker_base_reset (GstTrackerBase * self)
{
  TRACKER_OBJECT_LOCK (self);
  request_clear (self);
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_tracker_base_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GstTrackerBase *self = GST_TRACKER_BASE (object);
  Settings & s = priv (self)->settings;

  if (prop_id == PROP_ROI) {     /* the one setting that may warn: not under the lock */
    const gchar *text = g_value_get_string (value);
    std::vector < cv::Rect2d > boxes;
    if (!text || !*text) {
      TRACKER_OBJECT_LOCK (self);
      request_clear (self);
      TRACKER_OBJECT_UNLOCK (self);
    } else if (swarmtrack::parseRois (text, &boxes)) {
      TRACKER_OBJECT_LOCK (self);
      if (boxes.size () > s.max_targets)
        boxes.resize (s.max_targets);
      request_targets (self, boxes);
      TRACKER_OBJECT_UNLOCK (self);
    } else {
      GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS,
          ("Ignored roi \"%s\": expected \"x,y,w,h\" in pixels, with a positive width and "
              "height, several separated by \";\". The targets are unchanged.", text),
          (NULL));
    }
    return;
  }

  TRACKER_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_DRAW:
      s.draw = g_value_get_flags (value);
      break;
    case PROP_POST_MESSAGES:
      s.post_messages = g_value_get_boolean (value);
      break;
    case PROP_MAX_TARGETS:
      s.max_targets = g_value_get_uint (value);
      if (s.targets.size () > s.max_targets) {
        s.targets.resize (s.max_targets);
        targets_changed (s);
      }
      break;
    case PROP_ROI_FROM:{
      const gchar *type = g_value_get_string (value);
      s.roi_from = type && *type ? g_quark_from_string (type) : 0;
      break;
    }
    case PROP_CORRECTION:
      s.correction = GstTrackerCorrection (g_value_get_enum (value));
      break;
    case PROP_LOST_TIMEOUT:
      s.lost_timeout = g_value_get_uint (value);
      break;
    case PROP_MOUSE_SELECT:
      s.mouse_select = g_value_get_boolean (value);
      break;
    case PROP_LOST_THRESHOLD:
      s.lost_threshold = g_value_get_double (value);
      s.params_dirty = true;
      break;
    case PROP_FOUND_THRESHOLD:
      s.found_threshold = g_value_get_double (value);
      s.params_dirty = true;
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  TRACKER_OBJECT_UNLOCK (self);
}

static void
gst_tracker_base_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstTrackerBase *self = GST_TRACKER_BASE (object);
  Settings & s = priv (self)->settings;

  TRACKER_OBJECT_LOCK (self);
  switch (prop_id) {
    case PROP_ROI:
      g_value_set_string (value, s.roi.c_str ());
      break;
    case PROP_DRAW:
      g_value_set_flags (value, s.draw);
      break;
    case PROP_POST_MESSAGES:
      g_value_set_boolean (value, s.post_messages);
      break;
    case PROP_MAX_TARGETS:
      g_value_set_uint (value, s.max_targets);
      break;
    case PROP_ROI_FROM:
      g_value_set_string (value, s.roi_from ? g_quark_to_string (s.roi_from) : "");
      break;
    case PROP_CORRECTION:
      g_value_set_enum (value, s.correction);
      break;
    case PROP_LOST_TIMEOUT:
      g_value_set_uint (value, s.lost_timeout);
      break;
    case PROP_MOUSE_SELECT:
      g_value_set_boolean (value, s.mouse_select);
      break;
    case PROP_LOST_THRESHOLD:
      g_value_set_double (value, s.lost_threshold);
      break;
    case PROP_FOUND_THRESHOLD:
      g_value_set_double (value, s.found_threshold);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      break;
  }
  TRACKER_OBJECT_UNLOCK (self);
}

static const gchar *
element_name (GstTrackerBase * self)
{
  GstElementFactory *factory = gst_element_get_factory (GST_ELEMENT (self));
  return factory ? GST_OBJECT_NAME (factory) : G_OBJECT_TYPE_NAME (self);
}

static gboolean
gst_tracker_base_set_info (GstVideoFilter * filter, GstCaps *, GstVideoInfo *,
    GstCaps *, GstVideoInfo * out_info)
{
  GstTrackerBase *self = GST_TRACKER_BASE (filter);
  State & st = priv (self)->state;
  const cv::Size size (GST_VIDEO_INFO_WIDTH (out_info), GST_VIDEO_INFO_HEIGHT (out_info));

  if (st.size != size) {
    if (st.size.area () > 0) {
      // Same place in the picture at the new resolution.
      const double sx = double (size.width) / st.size.width;
      const double sy = double (size.height) / st.size.height;
      auto scale =[&](const cv::Rect2d & b) {
        return cv::Rect2d (b.x * sx, b.y * sy, b.width * sx, b.height * sy);
      };
      for (Track & t:st.tracks) {
        t.target_box = scale (t.target_box);
        t.rearm (scale (t.box));
      }
      GST_INFO_OBJECT (self, "resolution %dx%d -> %dx%d: tracking again from the scaled boxes",
          st.size.width, st.size.height, size.width, size.height);
    } else {
      st.rearm (false);
    }
    st.size = size;
    st.bgr.create (size, CV_8UC3);
  }
  return TRUE;
}

static gboolean
gst_tracker_base_start (GstBaseTransform * trans)
{
  State & st = priv (GST_TRACKER_BASE (trans))->state;
  st.size = cv::Size ();
  return TRUE;
}

static gboolean
gst_tracker_base_stop (GstBaseTransform * trans)
{
  GstTrackerBase *self = GST_TRACKER_BASE (trans);
  State & st = priv (self)->state;
  // Back to READY: the next run starts from the targets as the user set them.
  st.rearm (true);
  st.bgr.release ();
  st.scratch.release ();
  st.size = cv::Size ();
  return TRUE;
}

/* Navigation from a display sink: a drag with the first button draws the new target (the
 * sink and videoscale translate pointer positions to stream pixels). The event goes on
 * upstream either way. */
static gboolean
gst_tracker_base_src_event (GstBaseTransform * trans, GstEvent * event)
{
  GstTrackerBase *self = GST_TRACKER_BASE (trans);
  if (GST_EVENT_TYPE (event) == GST_EVENT_NAVIGATION) {
    const GstNavigationEventType type = gst_navigation_event_get_type (event);
    gint button = 0;
    gdouble x = 0, y = 0;
    if ((type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS ||
            type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_RELEASE) &&
        gst_navigation_event_parse_mouse_button_event (event, &button, &x, &y) && button == 1) {
      TRACKER_OBJECT_LOCK (self);
      Settings & s = priv (self)->settings;
      if (s.mouse_select && type == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS) {
        s.pressed = true;
        s.press_at = cv::Point2d (x, y);
      } else if (s.mouse_select && s.pressed) {
        s.pressed = false;
        const cv::Rect2d box (cv::Point2d (std::min (x, s.press_at.x), std::min (y,
                    s.press_at.y)), cv::Point2d (std::max (x, s.press_at.x), std::max (y,
                    s.press_at.y)));
        if (box.width >= 4 && box.height >= 4) {  // a click is not a selection
          GST_INFO_OBJECT (self, "target selected with the mouse: %s",
              box_to_string (box).c_str ());
          request_targets (self, {box});
        }
      }
      TRACKER_OBJECT_UNLOCK (self);
    }
  }
  return GST_BASE_TRANSFORM_CLASS (gst_tracker_base_parent_class)->src_event (trans, event);
}

static gboolean
gst_tracker_base_sink_event (GstBaseTransform * trans, GstEvent * event)
{
  GstTrackerBase *self = GST_TRACKER_BASE (trans);
  if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_STOP) {
    State & st = priv (self)->state;
    GST_DEBUG_OBJECT (self, "flush: tracking again from the last boxes");
    st.rearm (false);
  }
  return GST_BASE_TRANSFORM_CLASS (gst_tracker_base_parent_class)->sink_event (trans, event);
}

namespace {

cv::Scalar weight_colour (float w)
{
  return cv::Scalar (255 * (1 - w), 255 * w, 0);
}

// White at rest, towards red when stretched and blue when compressed (full at 50%).
cv::Scalar strain_colour (float strain)
{
  const double t = std::clamp (std::abs (strain) * 2.0, 0.0, 1.0);
  return strain > 0 ? cv::Scalar (255, 255 * (1 - t), 255 * (1 - t))
      : cv::Scalar (255 * (1 - t), 255 * (1 - t), 255);
}

void
add_to_overlay (swarmtrack::Overlay & o, const Track & st, guint draw)
{
  const swarmtrack::Estimate & e = st.estimate;
  if (draw & GST_TRACKER_DRAW_TRAILS && st.trail.size () >= 2)
    o.polyline (std::vector < cv::Point2f > (st.trail.begin (), st.trail.end ()),
        cv::Scalar (0, 200, 255), 1);
  if (draw & GST_TRACKER_DRAW_LINKS)
    for (const auto & l:st.links) {
      const auto & a = st.particles[l.a], &b = st.particles[l.b];
      o.polyline ({cv::Point2f (a.x, a.y), cv::Point2f (b.x, b.y)}, strain_colour (l.strain), 1);
    }
  if (draw & (GST_TRACKER_DRAW_PARTICLES | GST_TRACKER_DRAW_MASSES)) {
    float heaviest = 0.f;
    for (const auto & p:st.particles)
      heaviest = std::max (heaviest, p.mass);
    const bool by_mass = (draw & GST_TRACKER_DRAW_MASSES) && heaviest > 0.f;
    for (const auto & p:st.particles)
      o.circle (cv::Point2d (p.x, p.y), by_mass ? 2.5f : 1.5f,
          weight_colour (by_mass ? p.mass / heaviest : p.weight), cv::FILLED);
  }
  if (draw & GST_TRACKER_DRAW_BOX)
    o.rect (e.box, e.lost ? cv::Scalar (255, 40, 40) : cv::Scalar (40, 255, 40), 2);
  if (draw & GST_TRACKER_DRAW_CENTROID)
    o.circle (e.centre, 3.f, cv::Scalar (255, 255, 0), cv::FILLED);
}

void
attach_meta (GstBuffer * buf, const gchar * name, const Track & st, const cv::Size & size)
{
  const swarmtrack::Estimate & e = st.estimate;
  // Rounded edges (not origin and size apart), so the box never reaches past the frame.
  auto span =[](double lo, double length, int limit, guint * start, guint * size) {
    const long a = std::clamp (std::lround (lo), 0L, long (limit) - 1);
    const long b = std::clamp (std::lround (lo + length), a + 1, long (limit));
    *start = guint (a);
    *size = guint (b - a);
  };
  guint x, y, w, h;
  span (e.box.x, e.box.width, size.width, &x, &w);
  span (e.box.y, e.box.height, size.height, &y, &h);
  GstVideoRegionOfInterestMeta *roi =
      gst_buffer_add_video_region_of_interest_meta (buf, name, x, y, w, h);
  roi->id = gint (st.id);
  if (st.parent_id >= 0)
    roi->parent_id = st.parent_id;
  gst_video_region_of_interest_meta_add_param (roi,
      gst_structure_new ("tracking",
          "confidence", G_TYPE_DOUBLE, e.confidence,
          "lost", G_TYPE_BOOLEAN, gboolean (e.lost),
          "centre-x", G_TYPE_DOUBLE, e.centre.x,
          "centre-y", G_TYPE_DOUBLE, e.centre.y,
          "velocity-x", G_TYPE_DOUBLE, e.velocity.x,
          "velocity-y", G_TYPE_DOUBLE, e.velocity.y,
          "dispersion", G_TYPE_DOUBLE, e.dispersion, NULL));

  GstSwarmtrackParticleMeta *pm = gst_buffer_add_swarmtrack_particle_meta (buf, st.id,
      guint (st.particles.size ()), guint (st.links.size ()));
  pm->estimate = {e.confidence, gboolean (e.lost), e.centre.x, e.centre.y, e.velocity.x,
    e.velocity.y, e.dispersion};
  for (size_t i = 0; i < st.particles.size (); ++i) {
    const auto & p = st.particles[i];
    pm->particles[i] = {p.x, p.y, p.weight, p.mass};
  }
  for (size_t i = 0; i < st.links.size (); ++i) {
    const auto & l = st.links[i];
    pm->links[i] = {l.a, l.b, l.rest, l.strain};
  }
}

GstStructure *
track_structure (const gchar * name, GstBaseTransform * trans, GstBuffer * buf,
    const Track & r)
{
  const GstClockTime pts = GST_BUFFER_PTS (buf);
  const GstSegment *seg = &trans->segment;
  const swarmtrack::Estimate & e = r.estimate;
  return gst_structure_new (name,
      "timestamp", G_TYPE_UINT64, pts,
      "stream-time", G_TYPE_UINT64, gst_segment_to_stream_time (seg, GST_FORMAT_TIME, pts),
      "running-time", G_TYPE_UINT64, gst_segment_to_running_time (seg, GST_FORMAT_TIME, pts),
      "track-id", G_TYPE_UINT, r.id,
      "x", G_TYPE_DOUBLE, e.box.x, "y", G_TYPE_DOUBLE, e.box.y,
      "width", G_TYPE_DOUBLE, e.box.width, "height", G_TYPE_DOUBLE, e.box.height,
      "centre-x", G_TYPE_DOUBLE, e.centre.x, "centre-y", G_TYPE_DOUBLE, e.centre.y,
      "confidence", G_TYPE_DOUBLE, e.confidence,
      "lost", G_TYPE_BOOLEAN, gboolean (e.lost), NULL);
}

}  // namespace

/* Posts track `t` as an element message named after the element, or "<element>-<event>". */
static void
post_track (GstTrackerBase * self, GstBaseTransform * trans, GstBuffer * buf, const Track & t,
    const gchar * event)
{
  gchar *name = event ? g_strdup_printf ("%s-%s", element_name (self), event)
      : g_strdup (element_name (self));
  gst_element_post_message (GST_ELEMENT (self),
      gst_message_new_element (GST_OBJECT (self), track_structure (name, trans, buf, t)));
  g_free (name);
}

static GstFlowReturn
gst_tracker_base_transform_ip (GstBaseTransform * trans, GstBuffer * buf)
{
  GstTrackerBase *self = GST_TRACKER_BASE (trans);
  GstTrackerBaseClass *klass = GST_TRACKER_BASE_GET_CLASS (self);
  GstVideoFilter *filter = GST_VIDEO_FILTER (trans);
  Private *p = priv (self);
  State & st = p->state;

  if (!filter->negotiated)
    return GST_FLOW_NOT_NEGOTIATED;

  // Take the user's requests, then work without the lock.
  TRACKER_OBJECT_LOCK (self);
  Settings & s = p->settings;
  if (s.targets_dirty) {
    st.follow (s.targets, s.clear_seeded);
    s.targets_dirty = false;
    s.clear_seeded = false;
  }
  seed_from_detections (self, buf, s, st);
  const guint draw = s.draw;
  const gboolean post_messages = s.post_messages;
  const guint lost_timeout = s.lost_timeout;
  for (Track & t:st.tracks) {
    bool create = t.need_init || !t.tracker;
    if (!create && s.params_dirty && !klass->configure_tracker (self, t.tracker.get ())) {
      t.need_init = true;       // rebuilt from where the target is now
      create = true;
    }
    if (create)
      t.tracker.reset (klass->create_tracker (self));
    t.tracker->setLossThresholds (s.lost_threshold, s.found_threshold);
  }
  s.params_dirty = false;
  TRACKER_OBJECT_UNLOCK (self);

  if (st.tracks.empty ())
    return GST_FLOW_OK;         // nothing to track: the buffer passes untouched

  const cv::Rect2d frame_rect (0, 0, st.size.width, st.size.height);
  for (auto it = st.tracks.begin (); it != st.tracks.end ();) {
    Track & t = *it;
    if (t.need_init) {
      const cv::Rect2d clipped = t.box & frame_rect;
      if (clipped.width < 1 || clipped.height < 1) {
        GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS,
            ("The target box %s lies outside the %dx%d frame (or is empty): not tracking it. "
                "Set a box inside the frame.", box_to_string (t.box).c_str (),
                st.size.width, st.size.height), (NULL));
        it = st.tracks.erase (it);
        continue;
      }
      if (clipped != t.box)
        GST_INFO_OBJECT (self, "target box %s clipped to the frame",
            box_to_string (t.box).c_str ());
      t.box = clipped;
    }
    ++it;
  }
  if (st.tracks.empty ())
    return GST_FLOW_OK;

  GstVideoFrame frame;
  const bool drawing = draw != 0;
  if (!gst_video_frame_map (&frame, &filter->in_info, buf,
          GstMapFlags ((drawing ? GST_MAP_READWRITE : GST_MAP_READ) |
              GST_VIDEO_FRAME_MAP_FLAG_NO_REF))) {
    GST_ELEMENT_WARNING (self, STREAM, FAILED,
        ("Could not map a video frame: it was passed on without tracking."), (NULL));
    return GST_FLOW_OK;
  }

  // One conversion for every track: the union of what they will read.
  cv::Rect region;
  for (const Track & t:st.tracks)
    region |= t.tracker->readRegion (st.size);
  swarmtrack::frameRegionToBgr (&frame, region, st.bgr, st.scratch);

  // The tracks are independent (each only reads the shared picture): in parallel when there
  // are several. One runs on this thread, so that its own parallel work (the ragdoll's
  // matching) is not made serial as nested in OpenCV's parallel_for_.
  auto step =[&](Track & t) {
    t.failure.clear ();
    try {
      if (t.need_init) {
        t.tracker->init (st.bgr, t.box);
        t.need_init = false;
        t.estimate = swarmtrack::Estimate ();
        t.estimate.box = t.box;
        t.estimate.centre = (t.box.tl () + t.box.br ()) * 0.5;
        t.estimate.confidence = 1.0;
      } else {
        t.estimate = t.tracker->update (st.bgr);
      }
    } catch (const cv::Exception & ex) {
      t.failure = ex.what ();
    }
  };
  if (st.tracks.size () == 1)
    step (st.tracks[0]);
  else
    cv::parallel_for_ (cv::Range (0, int (st.tracks.size ())),[&](const cv::Range & range) {
      for (int i = range.start; i < range.end; ++i)
        step (st.tracks[size_t (i)]);
    });

  const gchar *name = element_name (self);
  st.overlay.clear ();
  for (auto it = st.tracks.begin (); it != st.tracks.end ();) {
    Track & t = *it;
    if (!t.failure.empty ()) {
      GST_ELEMENT_WARNING (self, LIBRARY, FAILED,
          ("Tracking failed on this frame; target %u is dropped and buffers keep flowing.",
              t.id), ("OpenCV: %s", t.failure.c_str ()));
      it = st.tracks.erase (it);
      continue;
    }
    const swarmtrack::Estimate & e = t.estimate;
    t.box = e.box;
    t.lost_changed = e.lost != t.lost;
    t.lost = e.lost;
    t.lost_for = e.lost ? t.lost_for + 1 : 0;
    t.tracker->particles (t.particles);
    t.tracker->links (t.links);
    t.trail.emplace_back (float (e.centre.x), float (e.centre.y));
    if (t.trail.size () > kTrailLength)
      t.trail.pop_front ();
    attach_meta (buf, name, t, st.size);
    if (drawing)
      add_to_overlay (st.overlay, t, draw);
    ++it;
  }
  if (drawing)
    st.overlay.render (&frame);
  gst_video_frame_unmap (&frame);

  // Messages go out with no lock held.
  for (const Track & t:st.tracks) {
    if (post_messages)
      post_track (self, trans, buf, t, NULL);
    if (t.lost_changed) {
      GST_INFO_OBJECT (self, "track %u %s", t.id, t.estimate.lost ? "lost" : "found again");
      post_track (self, trans, buf, t, t.estimate.lost ? "lost" : "found");
    }
  }
  // Tracks lost too long end (and leave the user's targets, so they do not come back).
  if (lost_timeout > 0) {
    std::vector < guint > ended;
    for (auto it = st.tracks.begin (); it != st.tracks.end ();) {
      if (it->lost_for < lost_timeout) {
        ++it;
        continue;
      }
      GST_INFO_OBJECT (self, "track %u ended: lost for %u frames", it->id, it->lost_for);
      post_track (self, trans, buf, *it, "ended");
      ended.push_back (it->id);
      it = st.tracks.erase (it);
    }
    if (!ended.empty ()) {
      TRACKER_OBJECT_LOCK (self);
      auto & targets = s.targets;
      const size_t before = targets.size ();
      targets.erase (std::remove_if (targets.begin (), targets.end (),[&](const Target & t) {
            return std::find (ended.begin (), ended.end (), t.id) != ended.end ();}),
          targets.end ());
      if (targets.size () != before)
        targets_changed (s);    // following them again keeps every remaining track
      TRACKER_OBJECT_UNLOCK (self);
    }
  }
  return GST_FLOW_OK;
}

static void
gst_tracker_base_init (GstTrackerBase * self)
{
  new (priv (self)) Private ();
  gst_base_transform_set_in_place (GST_BASE_TRANSFORM (self), TRUE);
}

static void
gst_tracker_base_finalize (GObject * object)
{
  priv (GST_TRACKER_BASE (object))->~Private ();
  G_OBJECT_CLASS (gst_tracker_base_parent_class)->finalize (object);
}

static void
gst_tracker_base_class_init (GstTrackerBaseClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);
  GstVideoFilterClass *filter_class = GST_VIDEO_FILTER_CLASS (klass);

  gobject_class->set_property = gst_tracker_base_set_property;
  gobject_class->get_property = gst_tracker_base_get_property;
  gobject_class->finalize = gst_tracker_base_finalize;

  const GParamFlags rw = GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
      GST_PARAM_MUTABLE_PLAYING);
  g_object_class_install_property (gobject_class, PROP_ROI,
      g_param_spec_string ("roi", "Region of interest",
          "The targets as \"x,y,w,h\" in pixels of the incoming frames, several separated by "
          "\";\". Setting it (also while playing) starts new tracks on the next frame; an "
          "empty string stops tracking. A box partly outside the frame is clipped.", "", rw));
  g_object_class_install_property (gobject_class, PROP_DRAW,
      g_param_spec_flags ("draw", "Draw",
          "What to draw on the frames. With nothing to draw, frames are only read.",
          GST_TYPE_TRACKER_DRAW_FLAGS, kDefaultDraw, rw));
  g_object_class_install_property (gobject_class, PROP_POST_MESSAGES,
      g_param_spec_boolean ("post-messages", "Post messages",
          "Post an element message (named after the element) with the track on every frame. "
          "Lost and found messages are always posted.", FALSE, rw));
  g_object_class_install_property (gobject_class, PROP_LOST_THRESHOLD,
      g_param_spec_double ("lost-threshold", "Lost threshold",
          "The target counts as lost after 3 frames with confidence below this", 0.0, 1.0,
          kDefaultLostThreshold, rw));
  g_object_class_install_property (gobject_class, PROP_FOUND_THRESHOLD,
      g_param_spec_double ("found-threshold", "Found threshold",
          "A lost target counts as found again when confidence reaches this", 0.0, 1.0,
          kDefaultFoundThreshold, rw));

  g_object_class_install_property (gobject_class, PROP_MAX_TARGETS,
      g_param_spec_uint ("max-targets", "Maximum targets",
          "How many targets are tracked at most (roi boxes beyond are ignored, add-target "
          "refuses more)", 1, kMaxTargets, kDefaultMaxTargets, rw));

  g_object_class_install_property (gobject_class, PROP_ROI_FROM,
      g_param_spec_string ("roi-from", "ROI from",
          "roi_type of upstream GstVideoRegionOfInterestMeta (e.g. \"face\" from facedetect) "
          "whose detections start a track where none is; empty: none", "", rw));
  g_object_class_install_property (gobject_class, PROP_CORRECTION,
      g_param_spec_enum ("correction", "Correction",
          "What a roi-from detection does to a track it overlaps",
          GST_TYPE_TRACKER_CORRECTION, GST_TRACKER_CORRECT_WHEN_LOST, rw));
  g_object_class_install_property (gobject_class, PROP_LOST_TIMEOUT,
      g_param_spec_uint ("lost-timeout", "Lost timeout",
          "A track lost for this many frames in a row ends, with an <element>-ended message "
          "(0: tracks never end by themselves)", 0, G_MAXUINT, 0, rw));

  g_object_class_install_property (gobject_class, PROP_MOUSE_SELECT,
      g_param_spec_boolean ("mouse-select", "Mouse select",
          "Pressing, dragging and releasing the first mouse button in the video window sets "
          "the target (GstNavigation events from the display sink)", TRUE, rw));

  klass->set_target = gst_tracker_base_set_target;
  klass->reset = gst_tracker_base_reset;
  klass->add_target = gst_tracker_base_add_target;
  klass->remove_target = gst_tracker_base_remove_target;
  /**
   * GstTrackerBase::add-target:
   * Tracks the box (x, y, width, height in pixels) as well, from the next frame on.
   * Returns: its track id (the ROI meta's id), or 0 when max-targets are tracked already.
   */
  signals[SIGNAL_ADD_TARGET] = g_signal_new ("add-target", G_TYPE_FROM_CLASS (klass),
      GSignalFlags (G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
      G_STRUCT_OFFSET (GstTrackerBaseClass, add_target), NULL, NULL, NULL, G_TYPE_UINT, 4,
      G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /**
   * GstTrackerBase::remove-target:
   * Stops tracking the target with this track id. Returns: whether there was one.
   */
  signals[SIGNAL_REMOVE_TARGET] = g_signal_new ("remove-target", G_TYPE_FROM_CLASS (klass),
      GSignalFlags (G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
      G_STRUCT_OFFSET (GstTrackerBaseClass, remove_target), NULL, NULL, NULL, G_TYPE_BOOLEAN,
      1, G_TYPE_UINT);
  /**
   * GstTrackerBase::set-target:
   * Tracks the box (x, y, width, height in pixels) from the next frame on, instead of every
   * current target.
   */
  signals[SIGNAL_SET_TARGET] = g_signal_new ("set-target", G_TYPE_FROM_CLASS (klass),
      GSignalFlags (G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
      G_STRUCT_OFFSET (GstTrackerBaseClass, set_target), NULL, NULL, NULL, G_TYPE_NONE, 4,
      G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /**
   * GstTrackerBase::reset:
   * Forgets every target: buffers pass untouched until a new one is set.
   */
  signals[SIGNAL_RESET] = g_signal_new ("reset", G_TYPE_FROM_CLASS (klass),
      GSignalFlags (G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
      G_STRUCT_OFFSET (GstTrackerBaseClass, reset), NULL, NULL, NULL, G_TYPE_NONE, 0);

  GstCaps *caps = gst_caps_from_string (GST_VIDEO_CAPS_MAKE (VIDEO_FORMATS));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
  gst_caps_unref (caps);

  trans_class->start = gst_tracker_base_start;
  trans_class->stop = gst_tracker_base_stop;
  trans_class->sink_event = gst_tracker_base_sink_event;
  trans_class->src_event = gst_tracker_base_src_event;
  trans_class->transform_ip = gst_tracker_base_transform_ip;
  trans_class->passthrough_on_same_caps = FALSE;
  trans_class->transform_ip_on_passthrough = FALSE;
  filter_class->set_info = gst_tracker_base_set_info;

  gst_type_mark_as_plugin_api (GST_TYPE_TRACKER_BASE, GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (GST_TYPE_TRACKER_DRAW_FLAGS, GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (GST_TYPE_TRACKER_CORRECTION, GstPluginAPIFlags (0));
}
