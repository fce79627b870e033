#include "base_types.h"

#include "property_table.h"
#include "track_drawing.h"

using namespace swarmtrack;

SWARMTRACK_DEFINE_GTYPE (gst_swarmtrack_correction_get_type, enum, Enum, "GstSwarmtrackCorrection",
    {GST_SWARMTRACK_CORRECT_NEVER, "Detections only start tracks where there is none", "never"},
    {GST_SWARMTRACK_CORRECT_WHEN_LOST, "A lost track restarts from an overlapping detection",
        "when-lost"},
    {GST_SWARMTRACK_CORRECT_ALWAYS, "Every matched track restarts from the detection",
        "always"})

#define COMMON_DRAW_FLAGS \
  {kDrawBox, "The estimated bounding box (red while lost)", "box"}, \
  {kDrawIds, "Each track's id beside its box", "ids"}, \
  {kDrawCentroid, "The weighted centroid", "centroid"}, \
  {kDrawParticles, "Every particle, coloured by its weight", "particles"}, \
  {kDrawTrails, "The centroid's recent path", "trails"}

SWARMTRACK_DEFINE_GTYPE (gst_swarmtrack_draw_flags_get_type, flags, Flags, "GstSwarmtrackDrawFlags",
    COMMON_DRAW_FLAGS)
SWARMTRACK_DEFINE_GTYPE (gst_ragdolltrack_draw_flags_get_type, flags, Flags,
    "GstRagdolltrackDrawFlags", COMMON_DRAW_FLAGS,
    {kDrawLinks, "Links between particles, coloured by strain", "links"},
    {kDrawMasses, "Particles coloured by their mass", "masses"})
