/* GstTrackerBase: what every swarmtrack element shares. Subclasses only say how to build and
 * configure their core tracker; the base handles caps, the target, metadata, messages,
 * drawing, resets and bad input. */
#pragma once

#include <gst/video/gstvideofilter.h>
#include <gst/video/video.h>

namespace swarmtrack {
class Tracker;
class Overlay;
}

G_BEGIN_DECLS

#define GST_TYPE_TRACKER_BASE (gst_tracker_base_get_type ())
G_DECLARE_DERIVABLE_TYPE (GstTrackerBase, gst_tracker_base, GST, TRACKER_BASE, GstVideoFilter)

typedef enum {
  GST_TRACKER_DRAW_BOX = (1 << 0),
  GST_TRACKER_DRAW_CENTROID = (1 << 1),
  GST_TRACKER_DRAW_PARTICLES = (1 << 2),
  GST_TRACKER_DRAW_TRAILS = (1 << 3),
  GST_TRACKER_DRAW_LINKS = (1 << 4),
  GST_TRACKER_DRAW_MASSES = (1 << 5),
} GstTrackerDrawFlags;

/* What a detection from upstream (roi-from) does to a track it overlaps. */
typedef enum {
  GST_TRACKER_CORRECT_NEVER,    /* detections only start tracks where there is none */
  GST_TRACKER_CORRECT_WHEN_LOST,/* and restart a lost track from the detection's box */
  GST_TRACKER_CORRECT_ALWAYS,   /* and restart every overlapped track from it */
} GstTrackerCorrection;

GType gst_tracker_correction_get_type (void);
#define GST_TYPE_TRACKER_CORRECTION (gst_tracker_correction_get_type ())

GType gst_tracker_draw_flags_get_type (void);
#define GST_TYPE_TRACKER_DRAW_FLAGS (gst_tracker_draw_flags_get_type ())

struct _GstTrackerBaseClass {
  GstVideoFilterClass parent_class;

  /* Builds a core tracker from the subclass' settings. Called with the object lock held. */
  swarmtrack::Tracker *(*create_tracker) (GstTrackerBase * base);
  /* Passes changed settings to a running tracker. Called with the object lock held, from the
   * streaming thread. Returns FALSE when the change needs the tracker rebuilt. */
  gboolean (*configure_tracker) (GstTrackerBase * base, swarmtrack::Tracker * tracker);

  /* Action signals. */
  void (*set_target) (GstTrackerBase * base, gdouble x, gdouble y, gdouble w, gdouble h);
  void (*reset) (GstTrackerBase * base);
  guint (*add_target) (GstTrackerBase * base, gdouble x, gdouble y, gdouble w, gdouble h);
  gboolean (*remove_target) (GstTrackerBase * base, guint id);

  gpointer padding[6];
};

/* For subclasses' set_property, with the object lock held: settings changed, apply them on
 * the next frame. */
void gst_tracker_base_settings_changed (GstTrackerBase * base);

G_END_DECLS
