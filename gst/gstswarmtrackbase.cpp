/* GstSwarmtrackBase as a GObject: its properties, action signals, events and state changes.
 * The per-frame step is in base_streaming.cpp. */
#include "gstswarmtrackbase.h"

#include <new>

#include "base_private.h"
#include "base_types.h"
#include "element_template.h"
#include "entry_guard.h"
#include "roi_parse.h"

#define GST_CAT_DEFAULT (GST_SWARMTRACK_BASE_GET_CLASS (self)->debug_category)

using namespace swarmtrack;
using namespace swarmtrack::base;

// GObject's private-data name for the base's instance data.
struct GstSwarmtrackBasePrivate : Private {};

#define VIDEO_FORMATS \
  "{ RGB, BGR, RGBx, BGRx, xRGB, xBGR, RGBA, BGRA, ARGB, ABGR, I420, NV12, YUY2, UYVY, GRAY8 }"

G_DEFINE_ABSTRACT_TYPE_WITH_PRIVATE (GstSwarmtrackBase, gst_swarmtrack_base,
    GST_TYPE_VIDEO_FILTER);

namespace swarmtrack::base {
Private *
priv (GstSwarmtrackBase * self)
{
  return static_cast < Private * >(gst_swarmtrack_base_get_instance_private (self));
}
}  // namespace swarmtrack::base

/* A refused or adjusted setting is a RESOURCE SETTINGS warning; settings used as given but
 * expected to be slow are a CORE FAILED one (an application can tell them apart). */
static void
post_setting_warning (GstSwarmtrackBase * self, const PendingWarning & w)
{
  if (w.refused)
    GST_ELEMENT_WARNING (self, RESOURCE, SETTINGS, ("%s", w.text.c_str ()), (NULL));
  else
    GST_ELEMENT_WARNING (self, CORE, FAILED, ("%s", w.text.c_str ()), (NULL));
}

static void
warn_setting (GstSwarmtrackBase * self, const gchar * text, bool refused)
{
  bool in_pipeline;
  {
    ObjectLock lock (self);
    in_pipeline = GST_ELEMENT_BUS (self) != NULL;
    if (!in_pipeline)
      priv (self)->settings.pending_warnings.push_back ({text, refused});
  }
  GST_WARNING_OBJECT (self, "%s", text);
  if (in_pipeline)
    post_setting_warning (self, {text, refused});
}

void
gst_swarmtrack_base_warn (GstSwarmtrackBase * self, const gchar * text)
{
  warn_setting (self, text, true);
}

void
gst_swarmtrack_base_warn_cost (GstSwarmtrackBase * self, const gchar * text)
{
  warn_setting (self, text, false);
}

namespace swarmtrack {
std::string
slowSettingsWarning (const char *element, double before_ms, double after_ms)
{
  // Once when the settings pass a frame's time, and again each time they more than double.
  if (after_ms <= kSlowFrameMs || (before_ms > kSlowFrameMs && after_ms <= 2.0 * before_ms))
    return "";
  gchar *text = g_strdup_printf ("These %s settings are expected to cost about %.0f ms a "
      "frame for a 64-pixel target on a 2-core machine, more than a frame lasts at 30 fps: "
      "frames will queue. They are within range and used; see docs/PERFORMANCE.md, "
      "\"Settings at their extremes\".", element, after_ms);
  const std::string out = text;
  g_free (text);
  return out;
}
}  // namespace swarmtrack

namespace swarmtrack::base {
std::string
refuseCrossedThresholds (GstSwarmtrackBase * self)
{
  Settings & s = priv (self)->settings;
  if (!s.valid_thresholds_known) {      // the defaults: each element's found-threshold
    GParamSpec *found = g_object_class_find_property (G_OBJECT_GET_CLASS (self),
        "found-threshold");
    s.valid_lost = kDefaultLostThreshold;
    s.valid_found = found ? G_PARAM_SPEC_DOUBLE (found)->default_value : 1.0;
    s.valid_thresholds_known = true;
  }
  if (s.found_threshold >= s.stream.lost_threshold) {
    s.valid_lost = s.stream.lost_threshold;
    s.valid_found = s.found_threshold;
    return "";
  }
  gchar *text = g_strdup_printf ("found-threshold %g is below lost-threshold %g: a lost "
      "track would count as found while its confidence is still below the lost level. "
      "Refused: they stay %g and %g.", s.found_threshold, s.stream.lost_threshold, s.valid_found,
      s.valid_lost);
  const std::string out = text;
  g_free (text);
  s.stream.lost_threshold = s.valid_lost;
  s.found_threshold = s.valid_found;
  return out;
}
}  // namespace swarmtrack::base

void
gst_swarmtrack_base_settings_changed (GstSwarmtrackBase * self)
{
  priv (self)->settings.params_dirty = true;
}

void
gst_swarmtrack_base_set_draw (GstSwarmtrackBase * self, guint draw)
{
  priv (self)->settings.draw = draw;
}

guint
gst_swarmtrack_base_get_draw (GstSwarmtrackBase * self)
{
  return priv (self)->settings.draw;
}

void
gst_swarmtrack_base_class_install_draw (GObjectClass * klass, guint prop_id, GType flags_type)
{
  g_object_class_install_property (klass, prop_id,
      g_param_spec_flags ("draw", "Draw",
          "What to draw on the frames. With nothing to draw, frames are only read.",
          flags_type, kDefaultDraw, GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
              GST_PARAM_MUTABLE_PLAYING)));
}

void
gst_swarmtrack_base_set_found_threshold (GstSwarmtrackBase * self, gdouble threshold)
{
  priv (self)->settings.found_threshold = threshold;
}

gdouble
gst_swarmtrack_base_get_found_threshold (GstSwarmtrackBase * self)
{
  return priv (self)->settings.found_threshold;
}

void
gst_swarmtrack_base_class_install_found_threshold (GObjectClass * klass, guint prop_id,
    gdouble default_value)
{
  g_object_class_install_property (klass, prop_id,
      g_param_spec_double ("found-threshold", "Found threshold",
          "A lost target counts as found again when confidence reaches this (each element's "
          "default is measured on its own confidence)", 0.0, 1.0, default_value,
          GParamFlags (G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
              GST_PARAM_MUTABLE_PLAYING)));
}

/* roi and tracks changed other than by g_object_set. */
static void
notify_targets (GstSwarmtrackBase * self)
{
  notify (self, PROP_ROI);
  notify (self, PROP_TRACKS);
}

static void
warn_refused (GstSwarmtrackBase * self, const gchar * what, gdouble x, gdouble y, gdouble w,
    gdouble h, const std::string & why)
{
  gchar *text = g_strdup_printf ("Ignored %s %g,%g,%g,%g: %s. The targets are unchanged.",
      what, x, y, w, h, why.c_str ());
  gst_swarmtrack_base_warn (self, text);
  g_free (text);
}

static void
gst_swarmtrack_base_set_target (GstSwarmtrackBase * self, gdouble x, gdouble y, gdouble w,
    gdouble h)
{
  guarded (self, Entry::Signal,[&] {
        const std::string why = boxProblem (x, y, w, h);
        if (!why.empty ())
          return warn_refused (self, "set-target", x, y, w, h, why);
        {
          ObjectLock lock (self);
          Settings & s = priv (self)->settings;
          s.requests.set ({cv::Rect2d (x, y, w, h)}, s.stream.max_targets);
        }
        notify_targets (self);
      });
}

static guint
gst_swarmtrack_base_add_target (GstSwarmtrackBase * self, gdouble x, gdouble y, gdouble w,
    gdouble h)
{
  guint id = 0;
  guarded (self, Entry::Signal,[&] {
        const std::string why = boxProblem (x, y, w, h);
        if (!why.empty ())
          return warn_refused (self, "add-target", x, y, w, h, why);
        guint max;
        {
          ObjectLock lock (self);
          Settings & s = priv (self)->settings;
          max = s.stream.max_targets;
          id = s.requests.add (cv::Rect2d (x, y, w, h), max);
        }
        if (!id)
          warn_refused (self, "add-target", x, y, w, h,
              "already " + std::to_string (max) + " tracks (max-targets)");
        else
          notify_targets (self);
      });
  return id;
}

static gboolean
gst_swarmtrack_base_remove_target (GstSwarmtrackBase * self, guint id)
{
  bool removed = false;
  guarded (self, Entry::Signal,[&] {
        {
          ObjectLock lock (self);
          removed = priv (self)->settings.requests.remove (id);
        }
        if (removed)
          notify_targets (self);
      });
  return removed;
}

static void
gst_swarmtrack_base_reset (GstSwarmtrackBase * self)
{
  guarded (self, Entry::Signal,[&] {
        {
          ObjectLock lock (self);
          priv (self)->settings.requests.clear ();
        }
        notify_targets (self);
      });
}

static void
set_roi (GstSwarmtrackBase * self, const gchar * text)
{
  std::vector < cv::Rect2d > boxes;
  std::string why;
  if (text && *text && !parseRois (text, &boxes, &why)) {
    gchar *msg = g_strdup_printf ("Ignored roi \"%s\": %s. Expected \"x,y,w,h\" in pixels with "
        "a positive width and height, several separated by \";\". The targets are unchanged.",
        text, why.c_str ());
    gst_swarmtrack_base_warn (self, msg);
    g_free (msg);
    return;
  }
  guint max;
  {
    ObjectLock lock (self);
    Settings & s = priv (self)->settings;
    max = s.stream.max_targets;
    if (boxes.empty ())
      s.requests.clear ();
    else
      s.requests.set (boxes, max);
  }
  notify (self, PROP_TRACKS);   /* roi itself: GObject notifies it after set_property */
  if (boxes.size () > max) {
    gchar *msg = g_strdup_printf ("roi has %zu boxes: only the first %u are tracked "
        "(max-targets).", boxes.size (), max);
    gst_swarmtrack_base_warn (self, msg);
    g_free (msg);
  }
}

static void set_base_property (GstSwarmtrackBase * self, guint prop_id, const GValue * value,
    GParamSpec * pspec);
static void get_base_property (GstSwarmtrackBase * self, guint prop_id, GValue * value,
    GParamSpec * pspec);

/* GObject's entries: the work is done inside the exception boundary. */
static void
gst_swarmtrack_base_set_property (GObject * object, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (object);
  guarded (self, Entry::Property,[&] {
        set_base_property (self, prop_id, value, pspec);
      });
}

static void
set_base_property (GstSwarmtrackBase * self, guint prop_id, const GValue * value,
    GParamSpec * pspec)
{
  GObject *object = G_OBJECT (self);
  Settings & s = priv (self)->settings;
  if (prop_id == PROP_ROI)      /* may warn: not under the lock */
    return set_roi (self, g_value_get_string (value));

  ObjectLock lock (self);
  if (set_table_property (s, prop_id, value))
    return;
  switch (prop_id) {
    case PROP_ROI_FROM: {
      const gchar *type = g_value_get_string (value);
      s.roi_from = type && *type ? g_quark_from_string (type) : 0;
      break;
    }
    case PROP_MOUSE_SELECT:
      s.mouse_select = g_value_get_boolean (value);
      s.mouse.cancel ();
      break;
    default: G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec); break;
  }
}

static void
gst_swarmtrack_base_get_property (GObject * object, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (object);
  guarded (self, Entry::Property,[&] {
        get_base_property (self, prop_id, value, pspec);
      });
}

static void
get_base_property (GstSwarmtrackBase * self, guint prop_id, GValue * value,
    GParamSpec * pspec)
{
  GObject *object = G_OBJECT (self);
  const Settings & s = priv (self)->settings;
  ObjectLock lock (self);
  if (get_table_property (s, prop_id, value))
    return;
  switch (prop_id) {
    case PROP_ROI: g_value_set_string (value, s.requests.roi ().c_str ()); break;
    case PROP_TRACKS: g_value_set_string (value, s.requests.tracks ().c_str ()); break;
    case PROP_ROI_FROM:
      g_value_set_string (value, s.roi_from ? g_quark_to_string (s.roi_from) : "");
      break;
    case PROP_MOUSE_SELECT: g_value_set_boolean (value, s.mouse_select); break;
    default: G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec); break;
  }
}

static gboolean
gst_swarmtrack_base_set_info (GstVideoFilter * filter, GstCaps *, GstVideoInfo *, GstCaps *,
    GstVideoInfo * out_info)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (filter);
  State & st = priv (self)->state;
  const cv::Size size (GST_VIDEO_INFO_WIDTH (out_info), GST_VIDEO_INFO_HEIGHT (out_info));
  return guarded (self, Entry::Caps,[&] {
        if (st.size == size)
          return;
        if (st.size.area () > 0) {
          st.tracks.rescale (st.size, size);    // the same place in the picture
          GST_INFO_OBJECT (self, "resolution %dx%d -> %dx%d: tracking again from the scaled "
              "boxes", st.size.width, st.size.height, size.width, size.height);
        } else {
          st.tracks.rearm (false);
        }
        st.size = size;
        st.bgr.release ();      // made at this size for the first track at full resolution
        for (cv::Mat & picture:st.working)
          picture.release ();
      });
}

static gboolean
gst_swarmtrack_base_start (GstBaseTransform * trans)
{
  priv (GST_SWARMTRACK_BASE (trans))->state.size = cv::Size ();
  return TRUE;
}

static gboolean
gst_swarmtrack_base_stop (GstBaseTransform * trans)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (trans);
  State & st = priv (self)->state;
  return guarded (self, Entry::StateChange,[&] {
        st.tracks.rearm (true); // back to READY: the next run starts from the first boxes
        st.tracks.resetRounds ();
        st.frame_index = 0;
        st.warned_max = false;
        st.bgr.release ();
        for (cv::Mat & picture:st.working)
          picture.release ();
        st.scratch = ConvertScratch ();
        st.size = cv::Size ();
      });
}

static GstStateChangeReturn
gst_swarmtrack_base_change_state (GstElement * element, GstStateChange transition)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (element);
  if (transition == GST_STATE_CHANGE_NULL_TO_READY) {
    // Warnings about settings given before the element had a bus (gst-launch-1.0 sets
    // properties first) go out now that it has one.
    const bool ok = guarded (self, Entry::StateChange,[&] {
          std::vector < PendingWarning > pending;
          {
            ObjectLock lock (self);
            const std::string crossed = refuseCrossedThresholds (self);
            pending.swap (priv (self)->settings.pending_warnings);
            if (!crossed.empty ())
              pending.push_back ({crossed, true});
          }
          for (const PendingWarning & w:pending)
            post_setting_warning (self, w);
        });
    if (!ok)
      return GST_STATE_CHANGE_FAILURE;
  }
  return GST_ELEMENT_CLASS (gst_swarmtrack_base_parent_class)->change_state (element,
      transition);
}

/* Navigation from a display sink: a drag with the first button draws the new target (the
 * sink and videoscale translate pointer positions to stream pixels). The event goes on
 * upstream either way. */
static gboolean
gst_swarmtrack_base_src_event (GstBaseTransform * trans, GstEvent * event)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (trans);
  guarded (self, Entry::Event,[&] {
        gint button = 0;
        gdouble x = 0, y = 0;
        if (GST_EVENT_TYPE (event) != GST_EVENT_NAVIGATION ||
            !gst_navigation_event_parse_mouse_button_event (event, &button, &x, &y) ||
            button != 1)
          return;
        const bool press =
            gst_navigation_event_get_type (event) == GST_NAVIGATION_EVENT_MOUSE_BUTTON_PRESS;
        bool selected = false;
        {
          ObjectLock lock (self);
          Settings & s = priv (self)->settings;
          if (s.mouse_select && press) {
            s.mouse.press (cv::Point2d (x, y));
          } else if (s.mouse_select) {
            if (auto box = s.mouse.release (cv::Point2d (x, y))) {
              GST_INFO_OBJECT (self, "target selected with the mouse: %s",
                  boxToString (*box).c_str ());
              s.requests.set ({*box}, s.stream.max_targets);
              selected = true;
            }
          }
        }
        if (selected)
          notify_targets (self);
      });
  return GST_BASE_TRANSFORM_CLASS (gst_swarmtrack_base_parent_class)->src_event (trans, event);
}

static gboolean
gst_swarmtrack_base_sink_event (GstBaseTransform * trans, GstEvent * event)
{
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (trans);
  State & st = priv (self)->state;
  guarded (self, Entry::Event,[&] {
        if (GST_EVENT_TYPE (event) == GST_EVENT_FLUSH_STOP) {
          GST_DEBUG_OBJECT (self, "flush: every started track is lost until its look "
              "confirms the target");
          st.tracks.flush ();
          st.tracks.resetRounds ();
          st.frame_index = 0;
        } else if (GST_EVENT_TYPE (event) == GST_EVENT_STREAM_START) {
          GST_DEBUG_OBJECT (self, "new stream: the user's targets start again");
          st.new_stream = true;
        }
      });
  return GST_BASE_TRANSFORM_CLASS (gst_swarmtrack_base_parent_class)->sink_event (trans, event);
}

/* QoS would drop frames, and the trackers' motion models step once a frame: a dropped frame
 * would be a jump they do not expect. qos=true is refused, with a warning. */
static void
refuse_qos (GObject * object, GParamSpec *, gpointer)
{
  GstBaseTransform *trans = GST_BASE_TRANSFORM (object);
  if (!gst_base_transform_is_qos_enabled (trans))
    return;
  gst_base_transform_set_qos_enabled (trans, FALSE);
  GstSwarmtrackBase *self = GST_SWARMTRACK_BASE (object);
  guarded (self, Entry::Property,[&] {
        gst_swarmtrack_base_warn (self, "qos=true refused: the trackers' motion models step "
            "once a frame, so every frame is tracked and none is dropped for QoS. qos stays "
            "false.");
      });
}

static void
gst_swarmtrack_base_init (GstSwarmtrackBase * self)
{
  new (gst_swarmtrack_base_get_instance_private (self)) GstSwarmtrackBasePrivate ();
  gst_base_transform_set_in_place (GST_BASE_TRANSFORM (self), TRUE);
  gst_base_transform_set_qos_enabled (GST_BASE_TRANSFORM (self), FALSE);
  g_signal_connect (self, "notify::qos", G_CALLBACK (refuse_qos), NULL);
}

static void
gst_swarmtrack_base_finalize (GObject * object)
{
  static_cast < GstSwarmtrackBasePrivate * >
      (gst_swarmtrack_base_get_instance_private (GST_SWARMTRACK_BASE (object)))->
      ~GstSwarmtrackBasePrivate ();
  G_OBJECT_CLASS (gst_swarmtrack_base_parent_class)->finalize (object);
}

static void
gst_swarmtrack_base_class_init (GstSwarmtrackBaseClass * klass)
{
  GObjectClass *gobject_class = G_OBJECT_CLASS (klass);
  GstElementClass *element_class = GST_ELEMENT_CLASS (klass);
  GstBaseTransformClass *trans_class = GST_BASE_TRANSFORM_CLASS (klass);

  gobject_class->set_property = gst_swarmtrack_base_set_property;
  gobject_class->get_property = gst_swarmtrack_base_get_property;
  gobject_class->finalize = gst_swarmtrack_base_finalize;
  install_properties (gobject_class);

  klass->set_target = gst_swarmtrack_base_set_target;
  klass->reset = gst_swarmtrack_base_reset;
  klass->add_target = gst_swarmtrack_base_add_target;
  klass->remove_target = gst_swarmtrack_base_remove_target;
  install_signals (klass);

  GstCaps *caps = gst_caps_from_string (GST_VIDEO_CAPS_MAKE (VIDEO_FORMATS));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
  gst_caps_unref (caps);

  element_class->change_state = gst_swarmtrack_base_change_state;
  trans_class->start = gst_swarmtrack_base_start;
  trans_class->stop = gst_swarmtrack_base_stop;
  trans_class->sink_event = gst_swarmtrack_base_sink_event;
  trans_class->src_event = gst_swarmtrack_base_src_event;
  trans_class->before_transform = beforeTransform;
  trans_class->transform_ip = transformIp;
  trans_class->passthrough_on_same_caps = FALSE;
  trans_class->transform_ip_on_passthrough = FALSE;
  GST_VIDEO_FILTER_CLASS (klass)->set_info = gst_swarmtrack_base_set_info;

  gst_type_mark_as_plugin_api (GST_TYPE_SWARMTRACK_BASE, GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (gst_swarmtrack_correction_get_type (), GstPluginAPIFlags (0));
}
