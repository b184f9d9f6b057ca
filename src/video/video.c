/* MP4 (H.264 through libx264, yuv420p, fast start) from top-down RGBA8 frames.
 *
 * The encode goes to a temporary beside the target (core.h's output rules) and is renamed into place only
 * after the trailer is written, so PATH is either absent, the previous file, or a complete video.
 * libav is reached through the table of libav.h, loaded by the first gr_video_open of the process. */
#include "gearrotor/video.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "libav.h" /* libav, opened at the first video */

#define GR_VIDEO_DEFAULT_CRF 20
#define GR_VIDEO_ENCODER     "libx264"
/* medium on one thread: 48 frames of smooth 1280x720 in 0.7-1.3 s, of per-pixel noise (the worst
 * case) in 7.2 s (bench/bench_video.c); faster presets cost quality for little gain on real frames. */
#define GR_VIDEO_PRESET "medium"

struct gr_video {
  const gr__libav_t *av; /* the loaded libav */
  char *path;            /* target, renamed into at close */
  gr_out_t out;          /* the core's rules for the target: a temporary beside it, or the device itself */
  char *tmp_path;        /* what libav writes (out.write_path) */
  int width, height;
  int64_t next_pts;     /* in the codec time base 1/fps: 0, 1, 2, ... */
  int failed;           /* a write failed: the encoder state is unknown, only close/abort remain */
  AVFormatContext *fmt; /* the mp4 muxer */
  AVStream *stream;
  AVCodecContext *codec;
  struct SwsContext *sws; /* RGBA -> yuv420p, BT.709 limited range */
  AVFrame *frame;         /* reused yuv420p picture */
  AVPacket *packet;       /* reused output packet */
};

static const char *av_message(const gr__libav_t *av, int code, char *buf, size_t size) {
  if (av->av_strerror(code, buf, size) < 0)
    snprintf(buf, size, "libav error %d", code);
  return buf;
}

static gr_status av_failure(const gr_video_t *v, gr_error_t *err, gr_status status, const char *what,
                            int code) {
  char msg[AV_ERROR_MAX_STRING_SIZE + 64];
  return gr_error_add(err, status, "video '%s': %s: %s", v->path, what,
                      av_message(v->av, code, msg, sizeof msg));
}

static gr_status check_options(const char *path, const gr_video_options_t *o, gr_error_t *err) {
  if (o->width <= 0 || o->height <= 0 || o->width % 2 != 0 || o->height % 2 != 0)
    return gr_error_add(err, GR_E_INPUT,
                        "video '%s': frame size %d x %d is not allowed: width and height must be positive "
                        "and even (yuv420p halves the chroma planes)",
                        path, o->width, o->height);
  if (o->width > 16384 || o->height > 16384)
    return gr_error_add(err, GR_E_INPUT,
                        "video '%s': frame size %d x %d is too large (at most 16384 x 16384)", path, o->width,
                        o->height);
  if (o->fps <= 0 || o->fps > 1000)
    return gr_error_add(err, GR_E_INPUT, "video '%s': fps = %d is not allowed (1..1000)", path, o->fps);
  if (o->crf < 0 || o->crf > 51)
    return gr_error_add(err, GR_E_INPUT, "video '%s': crf = %d is not allowed (0..51, 0 = default %d)", path,
                        o->crf, GR_VIDEO_DEFAULT_CRF);
  return GR_OK;
}

static char *copy_string(const char *s, gr_error_t *err) {
  size_t n = strlen(s) + 1;
  char *copy = gr_calloc(n, 1, err);
  if (copy)
    memcpy(copy, s, n);
  return copy;
}

/* The file libav writes, by the core's rules (core.h): a fresh temporary beside the target, renamed
 * into place at close, or the device itself when the target is one. */
static gr_status reserve_temp(gr_video_t *v, gr_error_t *err) {
  gr_status st = gr_out_open_path(v->path, &v->out, err);
  if (st != GR_OK)
    return gr_error_add(err, st, "video '%s': cannot create the file to encode into", v->path);
  v->tmp_path = v->out.write_path;
  return GR_OK;
}

static gr_status open_encoder(gr_video_t *v, const gr_video_options_t *o, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  const AVCodec *x264 = av->avcodec_find_encoder_by_name(GR_VIDEO_ENCODER);
  if (!x264)
    return gr_error_add(err, GR_E_IO,
                        "video '%s': libavcodec has no H.264 encoder '%s': install the Debian package "
                        "'libx264-164' (a dependency of Debian's libavcodec59) or a libavcodec built with "
                        "--enable-libx264",
                        v->path, GR_VIDEO_ENCODER);
  v->codec = av->avcodec_alloc_context3(x264);
  if (!v->codec)
    return gr_error_add(err, GR_E_NOMEM, "video '%s': out of memory allocating the encoder", v->path);
  AVCodecContext *c = v->codec;
  c->width = o->width;
  c->height = o->height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = (AVRational){1, o->fps};
  c->framerate = (AVRational){o->fps, 1};
  c->sample_aspect_ratio = (AVRational){1, 1};
  /* Rendered frames are sRGB, whose primaries are BT.709's; tagging them lets browsers convert back
   * with the same matrix the encoder used instead of guessing from the frame size. */
  c->color_range = AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_BT709;
  c->color_primaries = AVCOL_PRI_BT709;
  c->color_trc = AVCOL_TRC_BT709;
  /* x264's bitstream depends on its thread count (2 threads give a different file), and its default
   * is one per core; a fixed single thread gives the same bytes whatever the machine's core count. */
  c->thread_count = 1;
  c->flags |= AV_CODEC_FLAG_BITEXACT;
  if (v->fmt->oformat->flags & AVFMT_GLOBALHEADER)
    c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

  char crf[16];
  snprintf(crf, sizeof crf, "%d", o->crf > 0 ? o->crf : GR_VIDEO_DEFAULT_CRF);
  AVDictionary *opts = NULL;
  av->av_dict_set(&opts, "preset", GR_VIDEO_PRESET, 0);
  av->av_dict_set(&opts, "crf", crf, 0);
  int rc = av->avcodec_open2(c, x264, &opts);
  /* A key left over is an option libx264 did not take: the settings above would silently not apply. */
  const AVDictionaryEntry *left = av->av_dict_get(opts, "", NULL, AV_DICT_IGNORE_SUFFIX);
  gr_status st = GR_OK;
  if (rc < 0)
    st = av_failure(v, err, GR_E_IO, "cannot open the " GR_VIDEO_ENCODER " encoder", rc);
  else if (left)
    st = gr_error_add(err, GR_E_INTERNAL, "video '%s': " GR_VIDEO_ENCODER " did not accept option '%s'",
                      v->path, left->key);
  av->av_dict_free(&opts);
  return st;
}

static gr_status open_stream(gr_video_t *v, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  v->stream = av->avformat_new_stream(v->fmt, NULL);
  if (!v->stream)
    return gr_error_add(err, GR_E_NOMEM, "video '%s': out of memory allocating the stream", v->path);
  /* A hint only: the mp4 muxer picks its own timescale at write_header, packets are rescaled. */
  v->stream->time_base = v->codec->time_base;
  v->stream->avg_frame_rate = v->codec->framerate;
  int rc = av->avcodec_parameters_from_context(v->stream->codecpar, v->codec);
  if (rc < 0)
    return av_failure(v, err, GR_E_INTERNAL, "cannot copy the encoder parameters", rc);
  return GR_OK;
}

static gr_status open_picture(gr_video_t *v, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  v->frame = av->av_frame_alloc();
  v->packet = av->av_packet_alloc();
  if (!v->frame || !v->packet)
    return gr_error_add(err, GR_E_NOMEM, "video '%s': out of memory allocating frame buffers", v->path);
  v->frame->format = AV_PIX_FMT_YUV420P;
  v->frame->width = v->width;
  v->frame->height = v->height;
  v->frame->color_range = AVCOL_RANGE_MPEG;
  v->frame->colorspace = AVCOL_SPC_BT709;
  int rc = av->av_frame_get_buffer(v->frame, 0);
  if (rc < 0)
    return av_failure(v, err, GR_E_NOMEM, "cannot allocate the yuv420p picture", rc);
  /* BITEXACT + ACCURATE_RND: the same RGBA gives the same YUV on every CPU, whatever SIMD it has. */
  v->sws = av->sws_getContext(v->width, v->height, AV_PIX_FMT_RGBA, v->width, v->height, AV_PIX_FMT_YUV420P,
                              SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT, NULL, NULL, NULL);
  if (!v->sws)
    return gr_error_add(err, GR_E_INTERNAL,
                        "video '%s': libswscale cannot convert RGBA to yuv420p at %d x %d", v->path, v->width,
                        v->height);
  const int *bt709 = av->sws_getCoefficients(SWS_CS_ITU709);
  if (av->sws_setColorspaceDetails(v->sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16) < 0)
    return gr_error_add(err, GR_E_INTERNAL, "video '%s': libswscale refused the BT.709 conversion", v->path);
  return GR_OK;
}

static gr_status open_muxer(gr_video_t *v, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  int rc = av->avio_open(&v->fmt->pb, v->tmp_path, AVIO_FLAG_WRITE);
  if (rc < 0)
    return av_failure(v, err, GR_E_IO, "cannot open the temporary file for writing", rc);
  /* faststart: the muxer rewrites the file at the trailer with moov before mdat, so a browser can
   * start playing before the whole file has arrived. bitexact: no "Lavf<version>" encoder tag. */
  v->fmt->flags |= AVFMT_FLAG_BITEXACT;
  AVDictionary *opts = NULL;
  av->av_dict_set(&opts, "movflags", "+faststart", 0);
  rc = av->avformat_write_header(v->fmt, &opts);
  av->av_dict_free(&opts);
  if (rc < 0)
    return av_failure(v, err, GR_E_IO, "cannot write the MP4 header", rc);
  return GR_OK;
}

static void free_video(gr_video_t *v) {
  const gr__libav_t *av = v->av;
  if (v->fmt) {
    av->avio_closep(&v->fmt->pb);
    av->avformat_free_context(v->fmt);
  }
  av->avcodec_free_context(&v->codec);
  av->sws_freeContext(v->sws);
  av->av_frame_free(&v->frame);
  av->av_packet_free(&v->packet);
  gr_out_abort(&v->out); /* nothing left after a commit; the temporary after a failure */
  free(v->path);
  free(v);
}

static void discard(gr_video_t *v) {
  const gr__libav_t *av = v->av;
  if (v->fmt)
    av->avio_closep(&v->fmt->pb);
  free_video(v);
}

/* libav's verbosity is process-global; there is no per-context level. Lowering it is acceptable
 * because it changes only what libav prints (x264's banner and statistics at INFO), never what it
 * does, and every libav error we care about comes back as a return code that goes into gr_error_t.
 * Only the default level is lowered, so a host program that chose its own level keeps it. */
static void quiet_libav(const gr__libav_t *av) {
  if (av->av_log_get_level() == AV_LOG_INFO)
    av->av_log_set_level(AV_LOG_ERROR);
}

gr_status gr_video_open(const char *path, const gr_video_options_t *options, gr_video_t **out,
                        gr_error_t *err) {
  if (!out)
    return gr_error_add(err, GR_E_INTERNAL, "gr_video_open: out is NULL");
  *out = NULL;
  if (!path || !*path || !options)
    return gr_error_add(err, GR_E_INPUT, "gr_video_open: %s is missing", !options ? "options" : "path");
  gr_status st = check_options(path, options, err);
  if (st != GR_OK)
    return st;
  const gr__libav_t *av;
  const char *why;
  st = gr__libav(&av, &why);
  if (st != GR_OK)
    return gr_error_add(err, st, "video '%s': %s", path, why);
  quiet_libav(av);

  gr_video_t *v = gr_calloc(1, sizeof *v, err);
  if (!v)
    return GR_E_NOMEM;
  v->av = av;
  v->width = options->width;
  v->height = options->height;
  v->path = copy_string(path, err);
  if (!v->path) {
    free_video(v);
    return GR_E_NOMEM;
  }
  st = reserve_temp(v, err);
  if (st == GR_OK) {
    /* "mp4" by name: the temporary file's suffix says nothing about the format. */
    int rc = av->avformat_alloc_output_context2(&v->fmt, NULL, "mp4", v->tmp_path);
    if (rc < 0)
      st = av_failure(v, err, GR_E_INTERNAL, "libavformat has no mp4 muxer", rc);
  }
  if (st == GR_OK)
    st = open_encoder(v, options, err);
  if (st == GR_OK)
    st = open_stream(v, err);
  if (st == GR_OK)
    st = open_picture(v, err);
  if (st == GR_OK)
    st = open_muxer(v, err);
  if (st != GR_OK) {
    discard(v);
    return st;
  }
  *out = v;
  return GR_OK;
}

/* Moves every packet the encoder has ready into the muxer; at the end of the stream (after the
 * NULL frame) that is all the delayed B-frame packets. */
static gr_status drain(gr_video_t *v, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  for (;;) {
    int rc = av->avcodec_receive_packet(v->codec, v->packet);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF)
      return GR_OK;
    if (rc < 0)
      return av_failure(v, err, GR_E_INTERNAL, "H.264 encoding failed", rc);
    av->av_packet_rescale_ts(v->packet, v->codec->time_base, v->stream->time_base);
    v->packet->stream_index = v->stream->index;
    rc = av->av_interleaved_write_frame(v->fmt, v->packet); /* takes the packet's data, leaves it blank */
    if (rc < 0)
      return av_failure(v, err, GR_E_IO, "cannot write to the temporary file", rc);
  }
}

static gr_status encode(gr_video_t *v, const AVFrame *frame, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  int rc = av->avcodec_send_frame(v->codec, frame);
  if (rc < 0)
    return av_failure(v, err, GR_E_INTERNAL, "the H.264 encoder refused a frame", rc);
  return drain(v, err);
}

gr_status gr_video_write_rgba(gr_video_t *video, const unsigned char *rgba, size_t stride, gr_error_t *err) {
  if (!video || !rgba)
    return gr_error_add(err, GR_E_INTERNAL, "gr_video_write_rgba: %s is NULL", !video ? "video" : "rgba");
  if (video->failed)
    return gr_error_add(err, GR_E_INTERNAL, "video '%s': an earlier frame failed; close or abort the video",
                        video->path);
  if (stride < (size_t)video->width * 4 || stride > INT_MAX)
    return gr_error_add(err, GR_E_INPUT,
                        "video '%s': row stride %zu bytes is not allowed for %d RGBA pixels (%d..%d)",
                        video->path, stride, video->width, video->width * 4, INT_MAX);
  /* The encoder may still hold a reference to the previous picture. */
  const gr__libav_t *av = video->av;
  int rc = av->av_frame_make_writable(video->frame);
  if (rc < 0) {
    video->failed = 1;
    return av_failure(video, err, GR_E_NOMEM, "cannot get a writable picture", rc);
  }
  const uint8_t *src[1] = {rgba};
  const int src_stride[1] = {(int)stride};
  av->sws_scale(video->sws, src, src_stride, 0, video->height, video->frame->data, video->frame->linesize);
  video->frame->pts = video->next_pts++;
  gr_status st = encode(video, video->frame, err);
  if (st != GR_OK)
    video->failed = 1;
  return st;
}

static gr_status finish(gr_video_t *v, gr_error_t *err) {
  const gr__libav_t *av = v->av;
  if (v->failed)
    return gr_error_add(err, GR_E_INTERNAL, "video '%s': not written because an earlier frame failed",
                        v->path);
  if (v->next_pts == 0)
    return gr_error_add(err, GR_E_INPUT, "video '%s': no frames were written; an empty MP4 is not made",
                        v->path);
  gr_status st = encode(v, NULL, err);
  if (st != GR_OK)
    return st;
  int rc = av->av_write_trailer(v->fmt);
  if (rc < 0)
    return av_failure(v, err, GR_E_IO, "cannot write the MP4 trailer", rc);
  rc = av->avio_closep(&v->fmt->pb);
  if (rc < 0)
    return av_failure(v, err, GR_E_IO, "cannot close the temporary file", rc);
  v->tmp_path = NULL;
  return gr_out_commit(&v->out, err);
}

gr_status gr_video_close(gr_video_t *video, gr_error_t *err) {
  if (!video)
    return GR_OK;
  gr_status st = finish(video, err);
  discard(video);
  return st;
}

void gr_video_abort(gr_video_t *video) {
  if (video)
    discard(video);
}
