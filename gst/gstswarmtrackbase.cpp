/* GstSwarmtrackBase as a GObject: its type, instance data, class (pads, vfuncs, properties and
 * signals installed), the warnings it posts, and the C API the elements call. The settings are
 * in base_settings.cpp, events and state changes in base_events.cpp, the per-frame step in
 * base_streaming.cpp. */
#include "gstswarmtrackbase.h"

#include <new>

#include "base_private.h"
#include "base_types.h"
#include "element_template.h"
#include "entry_guard.h"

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
void
swarmtrack::base::post_setting_warning (GstSwarmtrackBase * self, const PendingWarning & w)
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

/* The vfuncs that chain up: the work is in base_events.cpp. */
static GstStateChangeReturn
gst_swarmtrack_base_change_state (GstElement * element, GstStateChange transition)
{
  // Warnings about settings given before the element had a bus (gst-launch-1.0 sets
  // properties first) go out now that it has one.
  if (transition == GST_STATE_CHANGE_NULL_TO_READY &&
      !post_pending_warnings (GST_SWARMTRACK_BASE (element)))
    return GST_STATE_CHANGE_FAILURE;
  return GST_ELEMENT_CLASS (gst_swarmtrack_base_parent_class)->change_state (element,
      transition);
}

/* The navigation event goes on upstream either way. */
static gboolean
gst_swarmtrack_base_src_event (GstBaseTransform * trans, GstEvent * event)
{
  select_with_mouse (GST_SWARMTRACK_BASE (trans), event);
  return GST_BASE_TRANSFORM_CLASS (gst_swarmtrack_base_parent_class)->src_event (trans, event);
}

static gboolean
gst_swarmtrack_base_sink_event (GstBaseTransform * trans, GstEvent * event)
{
  follow_stream (GST_SWARMTRACK_BASE (trans), event);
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

  gobject_class->set_property = set_property;
  gobject_class->get_property = get_property;
  gobject_class->finalize = gst_swarmtrack_base_finalize;
  install_properties (gobject_class);

  klass->set_target = set_target;
  klass->reset = reset;
  klass->add_target = add_target;
  klass->remove_target = remove_target;
  install_signals (klass);

  GstCaps *caps = gst_caps_from_string (GST_VIDEO_CAPS_MAKE (VIDEO_FORMATS));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("sink", GST_PAD_SINK, GST_PAD_ALWAYS, caps));
  gst_element_class_add_pad_template (element_class,
      gst_pad_template_new ("src", GST_PAD_SRC, GST_PAD_ALWAYS, caps));
  gst_caps_unref (caps);

  element_class->change_state = gst_swarmtrack_base_change_state;
  trans_class->start = start;
  trans_class->stop = stop;
  trans_class->sink_event = gst_swarmtrack_base_sink_event;
  trans_class->src_event = gst_swarmtrack_base_src_event;
  trans_class->before_transform = beforeTransform;
  trans_class->transform_ip = transformIp;
  trans_class->passthrough_on_same_caps = FALSE;
  trans_class->transform_ip_on_passthrough = FALSE;
  GST_VIDEO_FILTER_CLASS (klass)->set_info = set_info;

  gst_type_mark_as_plugin_api (GST_TYPE_SWARMTRACK_BASE, GstPluginAPIFlags (0));
  gst_type_mark_as_plugin_api (gst_swarmtrack_correction_get_type (), GstPluginAPIFlags (0));
}
