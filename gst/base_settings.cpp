/* GstSwarmtrackBase's settings as the application sets them: the base's property values, the
 * roi, the action signals that change the targets, and the lost and found thresholds' check. */
#include "base_private.h"
#include "entry_guard.h"
#include "roi_parse.h"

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


/* roi and tracks (and the read-only rows, which a removed track changes) changed other than by
 * g_object_set. */
void
notify_targets (GstSwarmtrackBase * self)
{
  std::vector < guint > changed;        // a removed track leaves live-tracks at once
  {
    ObjectLock lock (self);
    read_only_changes (priv (self)->settings, changed);
  }
  notify (self, PROP_ROI);
  notify (self, PROP_TRACKS);
  for (guint id:changed)
    notify (self, id);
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

void
set_target (GstSwarmtrackBase * self, gdouble x, gdouble y, gdouble w,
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

guint
add_target (GstSwarmtrackBase * self, gdouble x, gdouble y, gdouble w,
    gdouble h)
{
  guint id = 0;
  guarded (self, Entry::Signal,[&] {
        const std::string why = boxProblem (x, y, w, h);
        if (!why.empty ())
          return warn_refused (self, "add-target", x, y, w, h, why);
        guint max;
        size_t running;
        {
          ObjectLock lock (self);
          Settings & s = priv (self)->settings;
          max = s.stream.max_targets;
          id = s.requests.add (cv::Rect2d (x, y, w, h), max);
          running = s.requests.running ();
        }
        if (!id)
          warn_refused (self, "add-target", x, y, w, h,
              "already " + std::to_string (running) + (running == 1 ? " track" : " tracks") +
              " (max-targets is " + std::to_string (max) + ")");
        else
          notify_targets (self);
      });
  return id;
}

gboolean
remove_target (GstSwarmtrackBase * self, guint id)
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

void
reset (GstSwarmtrackBase * self)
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
  /* roi notifies explicitly: a refused value leaves it as it was, and says nothing */
  notify (self, PROP_ROI);
  notify (self, PROP_TRACKS);
  if (boxes.size () > max) {
    gchar *msg = max == 1
        ? g_strdup_printf ("roi has %zu boxes: only the first is tracked (max-targets).",
            boxes.size ())
        : g_strdup_printf ("roi has %zu boxes: only the first %u are tracked (max-targets).",
            boxes.size (), max);
    gst_swarmtrack_base_warn (self, msg);
    g_free (msg);
  }
}

static void set_base_property (GstSwarmtrackBase * self, guint prop_id, const GValue * value,
    GParamSpec * pspec);
static void get_base_property (GstSwarmtrackBase * self, guint prop_id, GValue * value,
    GParamSpec * pspec);

/* GObject's entries: the work is done inside the exception boundary. */
void
set_property (GObject * object, guint prop_id, const GValue * value,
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

void
get_property (GObject * object, guint prop_id, GValue * value,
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

}  // namespace swarmtrack::base
