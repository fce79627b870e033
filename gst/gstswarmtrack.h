/* swarmtrack: tracks objects with a swarm of predator particles (thesis chapter 4). */
#pragma once

#include <gst/gst.h>

G_BEGIN_DECLS

GType gst_swarmtrack_get_type (void);
#define GST_TYPE_SWARMTRACK (gst_swarmtrack_get_type ())

GST_ELEMENT_REGISTER_DECLARE (swarmtrack);

G_END_DECLS
