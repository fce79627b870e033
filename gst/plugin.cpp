#include "config.h"

#include <gst/gst.h>

#include "gstragdolltrack.h"
#include "gstswarmtrack.h"

static gboolean
plugin_init (GstPlugin * plugin)
{
  gboolean ok = GST_ELEMENT_REGISTER (swarmtrack, plugin);
  ok &= GST_ELEMENT_REGISTER (ragdolltrack, plugin);
  return ok;
}

GST_PLUGIN_DEFINE (GST_VERSION_MAJOR, GST_VERSION_MINOR, swarmtrack,
    "Object trackers built on swarm intelligence", plugin_init, PACKAGE_VERSION, "LGPL",
    PACKAGE, PACKAGE_ORIGIN)
