/* ragdolltrack: tracks an object with a sentient ragdoll (thesis chapter 5). */
#pragma once

#include "gsttrackerbase.h"

G_BEGIN_DECLS

#define GST_TYPE_RAGDOLLTRACK (gst_ragdolltrack_get_type ())
G_DECLARE_FINAL_TYPE (GstRagdolltrack, gst_ragdolltrack, GST, RAGDOLLTRACK, GstTrackerBase)

GST_ELEMENT_REGISTER_DECLARE (ragdolltrack);

G_END_DECLS
