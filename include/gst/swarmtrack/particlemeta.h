/* GstSwarmtrackParticleMeta: the particles behind one track, attached by the swarmtrack
 * elements to every buffer they track on. Link with gstswarmtrackmeta-1.0. */
#ifndef GST_SWARMTRACK_PARTICLE_META_H
#define GST_SWARMTRACK_PARTICLE_META_H

#include <gst/gst.h>

G_BEGIN_DECLS

/* What the metadata library exports (its other symbols are hidden), as GStreamer's own
 * libraries do it: the library's build defines BUILDING_GST_SWARMTRACK_META. */
#ifndef GST_SWARMTRACK_META_API
# ifdef BUILDING_GST_SWARMTRACK_META
#  define GST_SWARMTRACK_META_API GST_API_EXPORT
# else
#  define GST_SWARMTRACK_META_API GST_API_IMPORT
# endif
#endif

typedef struct {
  gfloat x;       /* position in frame pixels */
  gfloat y;
  gfloat weight;  /* the particle's own tracking quality, 0..1 */
  gfloat mass;    /* its mass in a ragdoll (relative); 0 for particles without mass */
} GstSwarmtrackParticle;

typedef struct {
  guint a, b;     /* indices of the linked particles */
  gfloat rest;    /* rest length, pixels */
  gfloat strain;  /* (length - rest) / rest: > 0 stretched, < 0 compressed */
} GstSwarmtrackLink;

/* The track's estimate: the values of the ROI meta's "tracking" structure, kept here as well
 * because GStreamer 1.22's own ROI meta transforms (videoconvert, videoscale) drop parameter
 * structures; these are rescaled with the picture. */
typedef struct {
  gdouble confidence;              /* 0..1 */
  gboolean lost;
  gdouble centre_x, centre_y;      /* frame pixels */
  gdouble velocity_x, velocity_y;  /* pixels per frame */
  gdouble dispersion;              /* the particles' RMS distance to the centre, pixels */
} GstSwarmtrackEstimate;

typedef struct {
  GstMeta meta;
  guint track_id;                    /* the id of the track's GstVideoRegionOfInterestMeta */
  GstSwarmtrackEstimate estimate;
  guint n_particles;
  GstSwarmtrackParticle *particles;  /* n_particles entries, owned by the meta */
  guint n_links;
  GstSwarmtrackLink *links;          /* n_links entries (ragdolltrack), owned by the meta */
  gdouble x, y, width, height;       /* the track's box, frame pixels (as its ROI meta's) */
} GstSwarmtrackParticleMeta;

GST_SWARMTRACK_META_API
GType gst_swarmtrack_particle_meta_api_get_type (void);
#define GST_SWARMTRACK_PARTICLE_META_API_TYPE (gst_swarmtrack_particle_meta_api_get_type ())

GST_SWARMTRACK_META_API
const GstMetaInfo *gst_swarmtrack_particle_meta_get_info (void);
#define GST_SWARMTRACK_PARTICLE_META_INFO (gst_swarmtrack_particle_meta_get_info ())

/**
 * gst_buffer_add_swarmtrack_particle_meta: (skip)
 *
 * Adds a meta with room for n_particles and n_links (contents zeroed).
 */
GST_SWARMTRACK_META_API
GstSwarmtrackParticleMeta *gst_buffer_add_swarmtrack_particle_meta (GstBuffer *buffer,
    guint track_id, guint n_particles, guint n_links);

/**
 * gst_buffer_get_swarmtrack_particle_meta_id:
 * @buffer: a #GstBuffer
 * @track_id: the track, as the `id` of its GstVideoRegionOfInterestMeta
 *
 * Returns: (transfer none) (nullable): the particle meta of that track, or %NULL.
 */
GST_SWARMTRACK_META_API
GstSwarmtrackParticleMeta *gst_buffer_get_swarmtrack_particle_meta_id (GstBuffer *buffer,
    guint track_id);

/**
 * gst_swarmtrack_particle_meta_get_particle:
 * @meta: a #GstSwarmtrackParticleMeta
 * @index: 0 .. n_particles - 1
 *
 * Returns: (transfer none) (nullable): particle @index, or %NULL past the end.
 */
GST_SWARMTRACK_META_API
GstSwarmtrackParticle *gst_swarmtrack_particle_meta_get_particle (GstSwarmtrackParticleMeta *meta,
    guint index);

/**
 * gst_swarmtrack_particle_meta_get_link:
 * @meta: a #GstSwarmtrackParticleMeta
 * @index: 0 .. n_links - 1
 *
 * Returns: (transfer none) (nullable): link @index, or %NULL past the end.
 */
GST_SWARMTRACK_META_API
GstSwarmtrackLink *gst_swarmtrack_particle_meta_get_link (GstSwarmtrackParticleMeta *meta,
    guint index);

/**
 * gst_buffer_get_swarmtrack_tracks:
 * @buffer: a #GstBuffer
 *
 * Every track on the buffer, in the order the element added them: each particle meta holds
 * the track's id (the id of its ROI meta), its box (x, y, width, height), its estimate
 * (confidence, lost, centre, velocity) and its particles and links. For applications that cannot iterate a buffer's
 * metas (PyGObject on GStreamer 1.22) or do not know the ids, which grow as targets are set
 * and detections start tracks.
 *
 * Returns: (transfer container) (element-type GstSwarmtrackParticleMeta): the tracks; free
 *   the list with g_list_free(), the metas belong to the buffer.
 */
GST_SWARMTRACK_META_API
GList *gst_buffer_get_swarmtrack_tracks (GstBuffer *buffer);

/* The first particle meta of the buffer, or NULL. Iterate with
 * gst_buffer_iterate_meta_filtered() and GST_SWARMTRACK_PARTICLE_META_API_TYPE for several. */
#define gst_buffer_get_swarmtrack_particle_meta(b) \
  ((GstSwarmtrackParticleMeta *) gst_buffer_get_meta ((b), GST_SWARMTRACK_PARTICLE_META_API_TYPE))

G_END_DECLS

#endif
