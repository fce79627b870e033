/* swarmtrack: tracks an object with a swarm of predator particles (thesis chapter 4). */
#pragma once

#include "gsttrackerbase.h"

G_BEGIN_DECLS

#define GST_TYPE_SWARMTRACK (gst_swarmtrack_get_type ())
G_DECLARE_FINAL_TYPE (GstSwarmtrack, gst_swarmtrack, GST, SWARMTRACK, GstTrackerBase)

GST_ELEMENT_REGISTER_DECLARE (swarmtrack);

G_END_DECLS
