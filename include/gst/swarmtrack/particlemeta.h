/* GstSwarmtrackParticleMeta: the particles behind one track, attached by the swarmtrack
 * elements to every buffer they track on. Link with gstswarmtrackmeta-1.0. */
#ifndef GST_SWARMTRACK_PARTICLE_META_H
#define GST_SWARMTRACK_PARTICLE_META_H

#include <gst/gst.h>

G_BEGIN_DECLS

typedef struct {
  gfloat x;       /* position in frame pixels */
  gfloat y;
  gfloat weight;  /* the particle's own tracking quality, 0..1 */
} GstSwarmtrackParticle;

typedef struct {
  GstMeta meta;
  guint track_id;                    /* the id of the track's GstVideoRegionOfInterestMeta */
  guint n_particles;
  GstSwarmtrackParticle *particles;  /* n_particles entries, owned by the meta */
} GstSwarmtrackParticleMeta;

GType gst_swarmtrack_particle_meta_api_get_type (void);
#define GST_SWARMTRACK_PARTICLE_META_API_TYPE (gst_swarmtrack_particle_meta_api_get_type ())

const GstMetaInfo *gst_swarmtrack_particle_meta_get_info (void);
#define GST_SWARMTRACK_PARTICLE_META_INFO (gst_swarmtrack_particle_meta_get_info ())

/* Adds a meta with room for n_particles (contents zeroed). */
GstSwarmtrackParticleMeta *gst_buffer_add_swarmtrack_particle_meta (GstBuffer *buffer,
    guint track_id, guint n_particles);

/* The first particle meta of the buffer, or NULL. Iterate with
 * gst_buffer_iterate_meta_filtered() and GST_SWARMTRACK_PARTICLE_META_API_TYPE for several. */
#define gst_buffer_get_swarmtrack_particle_meta(b) \
  ((GstSwarmtrackParticleMeta *) gst_buffer_get_meta ((b), GST_SWARMTRACK_PARTICLE_META_API_TYPE))

G_END_DECLS

#endif
