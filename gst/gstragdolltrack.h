/* ragdolltrack: tracks objects with a sentient ragdoll (thesis chapter 5). */
#pragma once

#include <gst/gst.h>

G_BEGIN_DECLS

GType gst_ragdolltrack_get_type (void);
#define GST_TYPE_RAGDOLLTRACK (gst_ragdolltrack_get_type ())

GST_ELEMENT_REGISTER_DECLARE (ragdolltrack);

G_END_DECLS
