/* GstSwarmtrackBase: what both swarmtrack elements share. Subclasses say only how to build
 * and configure their core tracker (see element_template.h); the base handles caps, the
 * targets, metadata, messages, drawing, resets and bad input. */
#pragma once

#include <gst/video/gstvideofilter.h>
#include <gst/video/video.h>

namespace swarmtrack {
class TargetTracker;
}

G_BEGIN_DECLS

#define GST_TYPE_SWARMTRACK_BASE (gst_swarmtrack_base_get_type ())
G_DECLARE_DERIVABLE_TYPE (GstSwarmtrackBase, gst_swarmtrack_base, GST, SWARMTRACK_BASE,
    GstVideoFilter)

struct _GstSwarmtrackBaseClass {
  GstVideoFilterClass parent_class;

  /* Builds a target's core tracker from the subclass' settings, with the policy the core
   * judges it by (swarmtrack::targetPolicy). Called with the object lock held. */
  void (*create_tracker) (GstSwarmtrackBase * base, swarmtrack::TargetTracker * target);
  /* Passes changed settings to a target's running tracker. Called with the object lock held,
   * from the streaming thread. Returns FALSE when the change needs the tracker rebuilt. */
  gboolean (*configure_tracker) (GstSwarmtrackBase * base, swarmtrack::TargetTracker * target);

  /* Action signals. */
  void (*set_target) (GstSwarmtrackBase * base, gdouble x, gdouble y, gdouble w, gdouble h);
  void (*reset) (GstSwarmtrackBase * base);
  guint (*add_target) (GstSwarmtrackBase * base, gdouble x, gdouble y, gdouble w, gdouble h);
  gboolean (*remove_target) (GstSwarmtrackBase * base, guint id);

  /* The element's own debug category (named after it), where the base logs too. */
  GstDebugCategory *debug_category;

  gpointer padding[5];
};

/* For subclasses' set_property, with the object lock held: settings changed, apply them on
 * the next frame. */
void gst_swarmtrack_base_settings_changed (GstSwarmtrackBase * base);

/* The `draw` property, installed by each subclass with the flags its tracker can draw and
 * handled by the base (set/get with the object lock held). */
void gst_swarmtrack_base_class_install_draw (GObjectClass * klass, guint prop_id,
    GType flags_type);
void gst_swarmtrack_base_set_draw (GstSwarmtrackBase * base, guint draw);
guint gst_swarmtrack_base_get_draw (GstSwarmtrackBase * base);

/* The `found-threshold` property, installed by each subclass with a default measured on its
 * tracker's confidence, and handled by the base (set/get with the object lock held; the
 * subclass sets its default when an instance is made). */
void gst_swarmtrack_base_class_install_found_threshold (GObjectClass * klass, guint prop_id,
    gdouble default_value);
void gst_swarmtrack_base_set_found_threshold (GstSwarmtrackBase * base, gdouble threshold);
gdouble gst_swarmtrack_base_get_found_threshold (GstSwarmtrackBase * base);

/* Tells the user about a refused or adjusted setting with a GST_ELEMENT_WARNING: at once
 * when the element is in a pipeline, or when it joins one (properties given to
 * gst-launch-1.0 are set before). Without the object lock held. */
void gst_swarmtrack_base_warn (GstSwarmtrackBase * base, const gchar * text);
/* The same for settings used as given but expected to cost more than real time allows (a
 * GST_CORE_ERROR_FAILED warning rather than GST_RESOURCE_ERROR_SETTINGS). */
void gst_swarmtrack_base_warn_cost (GstSwarmtrackBase * base, const gchar * text);

G_END_DECLS
