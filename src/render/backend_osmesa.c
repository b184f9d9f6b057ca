/* OSMesa backend: a GL 4.5 core profile context on Mesa's llvmpipe rasteriser, no display needed.
 * Only libOSMesa is used (it carries the gl* entry points itself); the renderer reaches GL through
 * OSMesaGetProcAddress, as an EGL backend would through eglGetProcAddress.
 *
 * libOSMesa is not linked: it is opened at the first context (dlopen of the SONAME the headers came
 * with, GR_OSMESA_SONAME from cmake/GrDependencies.cmake), because it drags in libLLVM and costs every
 * gearrotor process about 28 ms of dynamic loading, renders or not (docs/architecture.md). */
#include "backend.h"

#include <GL/osmesa.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GR_OSMESA_SONAME
#error                                                                                                       \
    "GR_OSMESA_SONAME (the SONAME of the libOSMesa these headers belong to) comes from cmake/GrDependencies.cmake"
#endif
/* Debian 12's package of libOSMesa.so.8 (the runtime library behind libosmesa6-dev). */
#define GR_OSMESA_PACKAGE "libosmesa6"

/* The entry points used, typed from osmesa.h itself so that the prototypes stay checked. */
#define GR__OSMESA_FUNCTIONS(X)                                                                              \
  X(OSMesaCreateContextAttribs)                                                                              \
  X(OSMesaMakeCurrent)                                                                                       \
  X(OSMesaGetProcAddress)                                                                                    \
  X(OSMesaDestroyContext)

typedef struct {
#define GR__OSMESA_MEMBER(fn_) __typeof__(&fn_) fn_;
  GR__OSMESA_FUNCTIONS(GR__OSMESA_MEMBER)
#undef GR__OSMESA_MEMBER
} osmesa_api_t;

/* dlsym's object pointer goes into a function pointer by its bytes (POSIX guarantees they have one
 * representation; ISO C has no conversion between the two). */
_Static_assert(sizeof(void *) == sizeof(void (*)(void)), "function pointers are not object-pointer sized");

static gr_status load_library(const char *soname, osmesa_api_t *api, char *msg, size_t size) {
  /* Never dlclosed: Mesa keeps state for the process's life, and LeakSanitizer needs the library's name
   * to match its suppressions (scripts/test.sh). */
  void *lib = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char *why = dlerror();
    snprintf(msg, size,
             "render: cannot load %s (%s): the 3D renderer needs it; install the Debian package '%s'", soname,
             why ? why : "no reason given", GR_OSMESA_PACKAGE);
    return GR_E_IO;
  }
  void *sym;
#define GR__OSMESA_LOAD(fn_)                                                                                 \
  dlerror();                                                                                                 \
  if (!(sym = dlsym(lib, #fn_))) {                                                                           \
    const char *why = dlerror();                                                                             \
    snprintf(msg, size, "render: %s has no %s (%s): install the Debian package '%s'", soname, #fn_,          \
             why ? why : "no reason given", GR_OSMESA_PACKAGE);                                              \
    return GR_E_IO;                                                                                          \
  }                                                                                                          \
  memcpy(&api->fn_, &sym, sizeof sym);
  GR__OSMESA_FUNCTIONS(GR__OSMESA_LOAD)
#undef GR__OSMESA_LOAD
  return GR_OK;
}

/* Filled once for the process, whichever thread creates the first context. */
static struct {
  pthread_once_t once;
  gr_status status;
  char message[1024];
  osmesa_api_t api;
} osmesa = {.once = PTHREAD_ONCE_INIT};

static void load_once(void) {
  osmesa.status = load_library(GR_OSMESA_SONAME, &osmesa.api, osmesa.message, sizeof osmesa.message);
}

static gr_status osmesa_api(const osmesa_api_t **api, gr_error_t *err) {
  pthread_once(&osmesa.once, load_once);
  *api = &osmesa.api;
  return osmesa.status == GR_OK ? GR_OK : gr_error_add(err, osmesa.status, "%s", osmesa.message);
}

gr_status gr__osmesa_load(const char *soname, gr_error_t *err) {
  osmesa_api_t api;
  char msg[1024];
  gr_status st = load_library(soname, &api, msg, sizeof msg);
  return st == GR_OK ? GR_OK : gr_error_add(err, st, "%s", msg);
}

typedef struct {
  gr__backend_t base;
  const osmesa_api_t *api;
  OSMesaContext ctx;
  /* The default framebuffer OSMesa insists on; the frames themselves live in FBOs. */
  unsigned char buffer[4 * 4 * 4];
} osmesa_backend_t;

enum { DEFAULT_SIZE = 4 };

static gr_status osmesa_make_current(gr__backend_t *backend, gr_error_t *err) {
  osmesa_backend_t *b = (osmesa_backend_t *)backend;
  if (!b->api->OSMesaMakeCurrent(b->ctx, b->buffer, GL_UNSIGNED_BYTE, DEFAULT_SIZE, DEFAULT_SIZE))
    return gr_error_add(err, GR_E_INTERNAL, "render: OSMesaMakeCurrent failed");
  return GR_OK;
}

/* Called only through a backend that exists, so after the library was loaded. */
static gr__gl_proc_t osmesa_get_proc(const char *name) {
  return (gr__gl_proc_t)osmesa.api.OSMesaGetProcAddress(name);
}

typedef void (*read_pixels_fn)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void *);
typedef void (*pixel_store_fn)(GLenum, GLint);

static void osmesa_read_pixels(gr__backend_t *backend, int width, int height, unsigned char *rgba) {
  const osmesa_backend_t *b = (const osmesa_backend_t *)backend;
  const pixel_store_fn store = (pixel_store_fn)b->api->OSMesaGetProcAddress("glPixelStorei");
  const read_pixels_fn read = (read_pixels_fn)b->api->OSMesaGetProcAddress("glReadPixels");
  store(GL_PACK_ALIGNMENT, 1);
  read(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
}

static void osmesa_destroy(gr__backend_t *backend) {
  osmesa_backend_t *b = (osmesa_backend_t *)backend;
  if (!b)
    return;
  if (b->ctx)
    b->api->OSMesaDestroyContext(b->ctx);
  free(b);
}

static const gr__backend_ops_t osmesa_ops = {
    .name = "osmesa",
    .make_current = osmesa_make_current,
    .get_proc = osmesa_get_proc,
    .read_pixels = osmesa_read_pixels,
    .destroy = osmesa_destroy,
};

gr_status gr__backend_osmesa_create(int width, int height, gr__backend_t **out, gr_error_t *err) {
  (void)width;
  (void)height;
  *out = NULL;
  const osmesa_api_t *api;
  gr_status st = osmesa_api(&api, err);
  if (st != GR_OK)
    return st;
  osmesa_backend_t *b = gr_calloc(1, sizeof *b, err);
  if (!b)
    return GR_E_NOMEM;
  b->base.ops = &osmesa_ops;
  b->api = api;
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  b->ctx = api->OSMesaCreateContextAttribs(attribs, NULL);
  if (!b->ctx) {
    free(b);
    return gr_error_add(err, GR_E_INTERNAL,
                        "render: OSMesa could not create a GL 4.5 core context (Mesa with llvmpipe needed)");
  }
  st = osmesa_make_current(&b->base, err);
  if (st != GR_OK) {
    osmesa_destroy(&b->base);
    return st;
  }
  *out = &b->base;
  return GR_OK;
}
