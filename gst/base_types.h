/* The enum and flags types of the elements' shared properties. */
#pragma once

#include <glib-object.h>

G_BEGIN_DECLS

/* What a detection from upstream (roi-from) does to a track it overlaps. */
typedef enum {
  GST_SWARMTRACK_CORRECT_NEVER,     /* detections only start tracks where there is none */
  GST_SWARMTRACK_CORRECT_WHEN_LOST, /* and restart a lost track from the detection's box */
  GST_SWARMTRACK_CORRECT_ALWAYS,    /* and restart every overlapped track from it */
} GstSwarmtrackCorrection;

GType gst_swarmtrack_correction_get_type (void);

/* The draw flags of swarmtrack (box, ids, centroid, particles, trails) and of ragdolltrack
 * (those, and links and masses). Values are swarmtrack::DrawPart bits. */
GType gst_swarmtrack_draw_flags_get_type (void);
GType gst_ragdolltrack_draw_flags_get_type (void);

G_END_DECLS
