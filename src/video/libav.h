/* The libav entry points the MP4 writer uses, in a table filled at the first video of the process.
 *
 * libavcodec, libavformat, libavutil and libswscale are not linked: together they cost every gearrotor
 * process about 47 ms of dynamic loading, and only videos need them (docs/architecture.md). They are
 * opened by the SONAMEs of the headers compiled against (libavcodec.so.<LIBAVCODEC_VERSION_MAJOR>, ...),
 * and each entry point is typed from those headers, so the prototypes stay checked. */
#ifndef GR_VIDEO_LIBAV_H
#define GR_VIDEO_LIBAV_H

#include "gearrotor/core.h"

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libswscale/swscale.h>

/* The libraries, in the order they are opened (each one's own dependencies first). */
enum { GR__LIBAVUTIL, GR__LIBAVCODEC, GR__LIBAVFORMAT, GR__LIBSWSCALE, GR__LIBAV_COUNT };

/* X(library, function): every libav function video.c calls, and the library that exports it. */
#define GR__LIBAV_FUNCTIONS(X)                                                                               \
  X(GR__LIBAVUTIL, av_strerror)                                                                              \
  X(GR__LIBAVUTIL, av_dict_set)                                                                              \
  X(GR__LIBAVUTIL, av_dict_get)                                                                              \
  X(GR__LIBAVUTIL, av_dict_free)                                                                             \
  X(GR__LIBAVUTIL, av_frame_alloc)                                                                           \
  X(GR__LIBAVUTIL, av_frame_get_buffer)                                                                      \
  X(GR__LIBAVUTIL, av_frame_make_writable)                                                                   \
  X(GR__LIBAVUTIL, av_frame_free)                                                                            \
  X(GR__LIBAVUTIL, av_log_get_level)                                                                         \
  X(GR__LIBAVUTIL, av_log_set_level)                                                                         \
  X(GR__LIBAVCODEC, avcodec_find_encoder_by_name)                                                            \
  X(GR__LIBAVCODEC, avcodec_alloc_context3)                                                                  \
  X(GR__LIBAVCODEC, avcodec_open2)                                                                           \
  X(GR__LIBAVCODEC, avcodec_parameters_from_context)                                                         \
  X(GR__LIBAVCODEC, avcodec_send_frame)                                                                      \
  X(GR__LIBAVCODEC, avcodec_receive_packet)                                                                  \
  X(GR__LIBAVCODEC, avcodec_free_context)                                                                    \
  X(GR__LIBAVCODEC, av_packet_alloc)                                                                         \
  X(GR__LIBAVCODEC, av_packet_rescale_ts)                                                                    \
  X(GR__LIBAVCODEC, av_packet_free)                                                                          \
  X(GR__LIBAVFORMAT, avformat_alloc_output_context2)                                                         \
  X(GR__LIBAVFORMAT, avformat_new_stream)                                                                    \
  X(GR__LIBAVFORMAT, avformat_write_header)                                                                  \
  X(GR__LIBAVFORMAT, avformat_free_context)                                                                  \
  X(GR__LIBAVFORMAT, avio_open)                                                                              \
  X(GR__LIBAVFORMAT, avio_closep)                                                                            \
  X(GR__LIBAVFORMAT, av_interleaved_write_frame)                                                             \
  X(GR__LIBAVFORMAT, av_write_trailer)                                                                       \
  X(GR__LIBSWSCALE, sws_getContext)                                                                          \
  X(GR__LIBSWSCALE, sws_getCoefficients)                                                                     \
  X(GR__LIBSWSCALE, sws_setColorspaceDetails)                                                                \
  X(GR__LIBSWSCALE, sws_scale)                                                                               \
  X(GR__LIBSWSCALE, sws_freeContext)

typedef struct {
#define GR__LIBAV_MEMBER(lib_, fn_) __typeof__(&fn_) fn_;
  GR__LIBAV_FUNCTIONS(GR__LIBAV_MEMBER)
#undef GR__LIBAV_MEMBER
} gr__libav_t;

/* The table, loaded at the first call of the process whichever thread makes it, the same one after.
 * A library that cannot be opened, or lacks an entry point, is GR_E_IO with *why naming it, dlerror's
 * reason and the Debian package to install (for the caller to put after its own context); every later
 * call gives the same. */
gr_status gr__libav(const gr__libav_t **api, const char **why);

/* The same load from the given SONAMEs (indexed by GR__LIBAVUTIL...) into a table that is dropped, the
 * reason of a failure into why[size]: for the tests, which give it names that do not exist or lack the
 * entry points. */
gr_status gr__libav_load(const char *const sonames[GR__LIBAV_COUNT], char *why, size_t size);

#endif
