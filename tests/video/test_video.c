/* The MP4 writer: what libavformat/libavcodec read back (codec, pixel format, size, frame count,
 * timestamps, duration, pixels), fast start, byte-identical repeats, and that no failure or abort
 * leaves anything at the target or beside it, and the first-use load of libav when it fails. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/macros.h>
#include <libswscale/swscale.h>

#include "gearrotor/video.h"
#include "libav.h"

enum { W = 320, H = 240, FPS = 24, N = 48, PAD = 36 };
static const size_t STRIDE = W * 4 + PAD; /* padded rows: the writer must honour the stride */

/* A frame that is different upside down and mirrored (two gradients) with a yellow square moving
 * right and down, so orientation, stride and frame order all show in the pixels. */
static void fill(unsigned char *rgba, int w, int h, size_t stride, int index) {
  const int side = h / 5, sx = w / 20 + 4 * index, sy = h / 6 + 2 * index;
  for (int y = 0; y < h; ++y) {
    unsigned char *row = rgba + (size_t)y * stride;
    for (int x = 0; x < w; ++x) {
      unsigned char *p = row + 4 * x;
      const int in_square = x >= sx && x < sx + side && y >= sy && y < sy + side;
      p[0] = in_square ? 240 : (unsigned char)(40 + 160 * x / w);
      p[1] = in_square ? 220 : (unsigned char)(40 + 120 * y / h);
      p[2] = in_square ? 30 : 110;
      p[3] = 255;
    }
  }
}

static gr_status encode_file(const char *path, int w, int h, int fps, int frames, int crf, gr_error_t *err) {
  gr_video_options_t o = {.width = w, .height = h, .fps = fps, .crf = crf};
  gr_video_t *v = NULL;
  gr_status st = gr_video_open(path, &o, &v, err);
  if (st != GR_OK)
    return st;
  const size_t stride = (size_t)w * 4 + PAD;
  unsigned char *rgba = calloc(stride * (size_t)h, 1);
  assert_non_null(rgba);
  for (int i = 0; i < frames && st == GR_OK; ++i) {
    fill(rgba, w, h, stride, i);
    st = gr_video_write_rgba(v, rgba, stride, err);
  }
  free(rgba);
  if (st != GR_OK) {
    gr_video_abort(v);
    return st;
  }
  return gr_video_close(v, err);
}

static void encode_ok(const char *path) {
  gr_error_t err;
  gr_error_init(&err);
  gr_status st = encode_file(path, W, H, FPS, N, 0, &err);
  if (st != GR_OK)
    print_error("%s\n", err.text);
  assert_int_equal(st, GR_OK);
}

/* A fresh empty folder per test, so "nothing left behind" can be checked by listing it. */
static void make_dir(char *dir, size_t size, const char *name) {
  snprintf(dir, size, "%s/%s", GR_TEST_OUT, name);
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  assert_int_equal(mkdir(dir, 0777), 0);
}

static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  for (struct dirent *e; (e = readdir(d));)
    if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
      ++n;
  closedir(d);
  return n;
}

static unsigned char *slurp(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fseek(f, 0, SEEK_END), 0);
  long n = ftell(f);
  assert_true(n > 0);
  rewind(f);
  unsigned char *data = malloc((size_t)n);
  assert_non_null(data);
  assert_int_equal(fread(data, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  *size = (size_t)n;
  return data;
}

static uint64_t be(const unsigned char *p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v = v << 8 | p[i];
  return v;
}

/* ISO/IEC 14496-12 box header: 32-bit size (1: a 64-bit size follows the type, 0: to the end),
 * then the four-character type. Returns the box length, 0 when malformed. */
static size_t box_at(const unsigned char *data, size_t size, size_t at, char type[5]) {
  if (size - at < 8)
    return 0;
  uint64_t len = be(data + at, 4);
  memcpy(type, data + at + 4, 4);
  type[4] = '\0';
  if (len == 1 && size - at >= 16)
    len = be(data + at + 8, 8);
  else if (len == 0)
    len = size - at;
  return len >= 8 && len <= size - at ? (size_t)len : 0;
}

typedef struct {
  int codec_id, pix_fmt, width, height, colorspace;
  int frames;       /* decoded, all of them */
  int pts_in_order; /* frame i has presentation time i / fps */
  double duration;  /* s, from the stream */
  double mae_first; /* mean |RGB error| of the first frame, 0..255 */
  double mae_worst; /* the largest over all frames */
} readback_t;

static double frame_error(struct SwsContext **sws, const AVFrame *f, int index) {
  const int *table = sws_getCoefficients(f->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT);
  *sws = sws_getCachedContext(*sws, f->width, f->height, f->format, f->width, f->height, AV_PIX_FMT_RGBA,
                              SWS_BILINEAR | SWS_ACCURATE_RND, NULL, NULL, NULL);
  assert_non_null(*sws);
  assert_true(sws_setColorspaceDetails(*sws, table, f->color_range == AVCOL_RANGE_JPEG, table, 1, 0, 1 << 16,
                                       1 << 16) >= 0);
  const size_t stride = (size_t)f->width * 4;
  unsigned char *got = malloc(stride * (size_t)f->height), *want = malloc(stride * (size_t)f->height);
  assert_true(got && want);
  uint8_t *dst[1] = {got};
  int dst_stride[1] = {(int)stride};
  sws_scale(*sws, (const uint8_t *const *)f->data, f->linesize, 0, f->height, dst, dst_stride);
  fill(want, f->width, f->height, stride, index);
  double sum = 0;
  for (size_t i = 0; i < stride * (size_t)f->height; ++i)
    if (i % 4 != 3)
      sum += abs(got[i] - want[i]);
  free(got);
  free(want);
  return sum / (3.0 * f->width * f->height);
}

static void take_frames(AVCodecContext *dec, AVFrame *f, const AVStream *st, struct SwsContext **sws,
                        readback_t *r) {
  while (avcodec_receive_frame(dec, f) == 0) {
    int64_t t = av_rescale_q(f->best_effort_timestamp, st->time_base, (AVRational){1, FPS});
    if (t != r->frames)
      r->pts_in_order = 0;
    double e = frame_error(sws, f, r->frames);
    if (r->frames == 0)
      r->mae_first = e;
    if (e > r->mae_worst)
      r->mae_worst = e;
    r->frames++;
    av_frame_unref(f);
  }
}

static readback_t read_back(const char *path) {
  readback_t r = {.pts_in_order = 1};
  AVFormatContext *in = NULL;
  assert_int_equal(avformat_open_input(&in, path, NULL, NULL), 0);
  assert_true(avformat_find_stream_info(in, NULL) >= 0);
  const AVCodec *codec = NULL;
  int index = av_find_best_stream(in, AVMEDIA_TYPE_VIDEO, -1, -1, &codec, 0);
  assert_true(index >= 0);
  const AVStream *st = in->streams[index];
  AVCodecContext *dec = avcodec_alloc_context3(codec);
  assert_non_null(dec);
  assert_true(avcodec_parameters_to_context(dec, st->codecpar) >= 0);
  dec->thread_count = 1;
  assert_int_equal(avcodec_open2(dec, codec, NULL), 0);
  r.codec_id = st->codecpar->codec_id;
  r.pix_fmt = st->codecpar->format;
  r.width = st->codecpar->width;
  r.height = st->codecpar->height;
  r.colorspace = st->codecpar->color_space;
  r.duration = st->duration != AV_NOPTS_VALUE ? st->duration * av_q2d(st->time_base)
                                              : (double)in->duration / AV_TIME_BASE;
  AVPacket *pkt = av_packet_alloc();
  AVFrame *f = av_frame_alloc();
  struct SwsContext *sws = NULL;
  while (av_read_frame(in, pkt) >= 0) {
    if (pkt->stream_index == index) {
      assert_int_equal(avcodec_send_packet(dec, pkt), 0);
      take_frames(dec, f, st, &sws, &r);
    }
    av_packet_unref(pkt);
  }
  assert_int_equal(avcodec_send_packet(dec, NULL), 0);
  take_frames(dec, f, st, &sws, &r);
  sws_freeContext(sws);
  av_frame_free(&f);
  av_packet_free(&pkt);
  avcodec_free_context(&dec);
  avformat_close_input(&in);
  return r;
}

static void test_read_back(void **state) {
  (void)state;
  /* Kept in the build folder for a look by eye (ffmpeg -i ... -frames:v 1 frame.png). */
  const char *path = GR_TEST_OUT "/test_video_read_back.mp4";
  encode_ok(path);
  readback_t r = read_back(path);
  assert_int_equal(r.codec_id, AV_CODEC_ID_H264);
  assert_int_equal(r.pix_fmt, AV_PIX_FMT_YUV420P);
  assert_int_equal(r.width, W);
  assert_int_equal(r.height, H);
  assert_int_equal(r.colorspace, AVCOL_SPC_BT709);
  assert_int_equal(r.frames, N);
  assert_true(r.pts_in_order);
  assert_true(fabs(r.duration - (double)N / FPS) <= 1.0 / FPS);
  /* A flip, a mirror or a wrong stride costs tens of levels; H.264 at crf 20 a few. */
  print_message("duration %.4f s, mean abs RGB error first frame %.2f, worst frame %.2f\n", r.duration,
                r.mae_first, r.mae_worst);
  assert_true(r.mae_first < 4.0);
  assert_true(r.mae_worst < 4.0);
}

static void test_fast_start_and_no_varying_metadata(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "faststart");
  snprintf(path, sizeof path, "%s/v.mp4", dir);
  encode_ok(path);
  size_t size;
  unsigned char *data = slurp(path, &size);
  int ftyp = -1, moov = -1, mdat = -1, n = 0;
  size_t mvhd = 0;
  char type[5];
  for (size_t at = 0, len; at < size; at += len, ++n) {
    len = box_at(data, size, at, type);
    assert_true(len > 0);
    if (!strcmp(type, "ftyp"))
      ftyp = n;
    if (!strcmp(type, "moov")) {
      moov = n;
      char child[5];
      for (size_t c = at + 8, clen; c < at + len; c += clen) {
        clen = box_at(data, at + len, c, child);
        assert_true(clen > 0);
        if (!strcmp(child, "mvhd"))
          mvhd = c;
      }
    }
    if (!strcmp(type, "mdat"))
      mdat = n;
  }
  assert_int_equal(ftyp, 0);
  assert_true(moov > 0 && mdat > 0);
  assert_true(moov < mdat);
  /* mvhd: version, flags, then creation and modification time (32 or 64 bit): both left at 0,
   * so the file does not change with the clock. */
  assert_true(mvhd > 0);
  const int wide = data[mvhd + 8] == 1 ? 8 : 4;
  assert_int_equal(be(data + mvhd + 12, wide), 0);
  assert_int_equal(be(data + mvhd + 12 + wide, wide), 0);
  /* No "Lavf<version>" encoder tag (bitexact muxer). */
  for (size_t i = 0; i + 4 <= size; ++i)
    assert_false(memcmp(data + i, "Lavf", 4) == 0);
  free(data);
}

static void test_reproducible(void **state) {
  (void)state;
  char dir[1024], a[1100], b[1100];
  make_dir(dir, sizeof dir, "repro");
  snprintf(a, sizeof a, "%s/a.mp4", dir);
  snprintf(b, sizeof b, "%s/b.mp4", dir);
  encode_ok(a);
  encode_ok(b);
  size_t na, nb;
  unsigned char *da = slurp(a, &na), *db = slurp(b, &nb);
  assert_int_equal(na, nb);
  assert_memory_equal(da, db, na);
  free(da);
  free(db);
}

static void test_crf(void **state) {
  (void)state;
  char dir[1024], lo[1100], hi[1100];
  make_dir(dir, sizeof dir, "crf");
  snprintf(lo, sizeof lo, "%s/lo.mp4", dir);
  snprintf(hi, sizeof hi, "%s/hi.mp4", dir);
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(encode_file(lo, W, H, FPS, 12, 10, &err), GR_OK);
  assert_int_equal(encode_file(hi, W, H, FPS, 12, 45, &err), GR_OK);
  struct stat sl, sh;
  assert_int_equal(stat(lo, &sl), 0);
  assert_int_equal(stat(hi, &sh), 0);
  assert_true(sh.st_size < sl.st_size); /* coarser quantiser, fewer bytes */
  assert_int_equal(encode_file(hi, W, H, FPS, 12, 52, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "crf = 52"));
}

static void test_odd_size(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "odd");
  snprintf(path, sizeof path, "%s/v.mp4", dir);
  gr_video_options_t o = {.width = 321, .height = 240, .fps = FPS};
  gr_video_t *v = (gr_video_t *)&o; /* must be reset to NULL on failure */
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_E_INPUT);
  assert_null(v);
  assert_non_null(strstr(err.text, "321 x 240"));
  assert_non_null(strstr(err.text, path));
  o = (gr_video_options_t){.width = 320, .height = 239, .fps = FPS};
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_E_INPUT);
  o = (gr_video_options_t){.width = 320, .height = 240, .fps = 0};
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_E_INPUT);
  assert_int_equal(count_entries(dir), 0);
}

static void expect_io_error(const char *path, const char *reason) {
  gr_video_options_t o = {.width = W, .height = H, .fps = FPS};
  gr_video_t *v = NULL;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_E_IO);
  assert_null(v);
  print_message("%s\n", err.text);
  assert_non_null(strstr(err.text, path));
  assert_non_null(strstr(err.text, reason));
}

static void test_unwritable_folder(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "unwritable");
  snprintf(path, sizeof path, "%s/missing/v.mp4", dir);
  expect_io_error(path, strerror(ENOENT));
  /* A regular file where the folder should be: refused even for root, unlike a chmod'ed folder. */
  snprintf(path, sizeof path, "%s/file", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fclose(f);
  snprintf(path, sizeof path, "%s/file/v.mp4", dir);
  expect_io_error(path, strerror(ENOTDIR));
  assert_int_equal(count_entries(dir), 1);
}

static void test_abort_leaves_nothing(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "abort");
  snprintf(path, sizeof path, "%s/v.mp4", dir);
  gr_video_options_t o = {.width = W, .height = H, .fps = FPS};
  gr_video_t *v = NULL;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_OK);
  assert_int_equal(count_entries(dir), 1); /* the temporary file, beside the target */
  unsigned char *rgba = calloc(STRIDE * H, 1);
  assert_non_null(rgba);
  for (int i = 0; i < 10; ++i) {
    fill(rgba, W, H, STRIDE, i);
    assert_int_equal(gr_video_write_rgba(v, rgba, STRIDE, &err), GR_OK);
  }
  free(rgba);
  assert_true(access(path, F_OK) != 0);
  gr_video_abort(v);
  assert_int_equal(count_entries(dir), 0);
  gr_video_abort(NULL);
  assert_int_equal(gr_video_close(NULL, &err), GR_OK);
}

/* An existing video at PATH survives a failed or aborted encode and is replaced only by a whole one. */
static void test_replace_only_when_complete(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "replace");
  snprintf(path, sizeof path, "%s/v.mp4", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("old", f);
  fclose(f);
  gr_video_options_t o = {.width = W, .height = H, .fps = FPS};
  gr_video_t *v = NULL;
  gr_error_t err;
  gr_error_init(&err);
  /* Closing without a frame is an error and must not touch PATH. */
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_OK);
  assert_int_equal(gr_video_close(v, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "no frames"));
  assert_int_equal(count_entries(dir), 1);
  struct stat s;
  assert_int_equal(stat(path, &s), 0);
  assert_int_equal(s.st_size, 3);
  encode_ok(path);
  assert_int_equal(count_entries(dir), 1);
  assert_int_equal(read_back(path).frames, N);
}

static void test_bad_stride(void **state) {
  (void)state;
  char dir[1024], path[1100];
  make_dir(dir, sizeof dir, "stride");
  snprintf(path, sizeof path, "%s/v.mp4", dir);
  gr_video_options_t o = {.width = W, .height = H, .fps = FPS};
  gr_video_t *v = NULL;
  gr_error_t err;
  gr_error_init(&err);
  assert_int_equal(gr_video_open(path, &o, &v, &err), GR_OK);
  unsigned char *rgba = calloc(STRIDE * H, 1);
  assert_non_null(rgba);
  assert_int_equal(gr_video_write_rgba(v, rgba, W * 4 - 1, &err), GR_E_INPUT);
  assert_non_null(strstr(err.text, "stride"));
  /* Refused input leaves the encoder usable. */
  fill(rgba, W, H, W * 4, 0);
  assert_int_equal(gr_video_write_rgba(v, rgba, W * 4, &err), GR_OK);
  free(rgba);
  assert_int_equal(gr_video_close(v, &err), GR_OK);
  assert_int_equal(read_back(path).frames, 1);
}

/* libav is opened at the first video, not linked: a library that is missing, or one that lacks the entry
 * points, is GR_E_IO naming it, dlerror's reason and the Debian package, and nothing crashes. */
static void test_missing_library(void **state) {
  (void)state;
  const char *const avutil = "libavutil.so." AV_STRINGIFY(LIBAVUTIL_VERSION_MAJOR);
  const char *const avcodec = "libavcodec.so." AV_STRINGIFY(LIBAVCODEC_VERSION_MAJOR);
  const char *const avformat = "libavformat.so." AV_STRINGIFY(LIBAVFORMAT_VERSION_MAJOR);
  const char *const swscale = "libswscale.so." AV_STRINGIFY(LIBSWSCALE_VERSION_MAJOR);
  char why[1024];
  /* The last of the four missing, the first three opened. */
  const char *const missing[GR__LIBAV_COUNT] = {avutil, avcodec, avformat,
                                                "libswscale-gearrotor-missing.so.0"};
  assert_int_equal(gr__libav_load(missing, why, sizeof why), GR_E_IO);
  print_message("%s\n", why);
  assert_non_null(strstr(why, "cannot load libswscale-gearrotor-missing.so.0 ("));
  assert_non_null(strstr(why, "cannot open shared object file")); /* dlerror's */
  assert_non_null(strstr(why, "'libswscale" AV_STRINGIFY(LIBSWSCALE_VERSION_MAJOR) "'"));
  /* A library without the entry points. */
  const char *const wrong[GR__LIBAV_COUNT] = {"libc.so.6", "libc.so.6", "libc.so.6", "libc.so.6"};
  assert_int_equal(gr__libav_load(wrong, why, sizeof why), GR_E_IO);
  print_message("%s\n", why);
  assert_non_null(strstr(why, "libc.so.6 has no av_strerror"));
  assert_non_null(strstr(why, "'libavutil" AV_STRINGIFY(LIBAVUTIL_VERSION_MAJOR) "'"));
  /* The real ones load (the other tests encode through them). */
  const char *const real[GR__LIBAV_COUNT] = {avutil, avcodec, avformat, swscale};
  assert_int_equal(gr__libav_load(real, why, sizeof why), GR_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_read_back),
      cmocka_unit_test(test_fast_start_and_no_varying_metadata),
      cmocka_unit_test(test_reproducible),
      cmocka_unit_test(test_crf),
      cmocka_unit_test(test_odd_size),
      cmocka_unit_test(test_unwritable_folder),
      cmocka_unit_test(test_abort_leaves_nothing),
      cmocka_unit_test(test_replace_only_when_complete),
      cmocka_unit_test(test_bad_stride),
      cmocka_unit_test(test_missing_library),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
