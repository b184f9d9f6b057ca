/* Opens libav at the first video (libav.h): dlopen by SONAME, dlsym of each entry point, once. */
#include "libav.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include <libavcodec/version.h>
#include <libavformat/version.h>
#include <libavutil/macros.h>
#include <libavutil/version.h>
#include <libswscale/version.h>

/* The SONAMEs of the headers compiled against, and Debian's runtime packages of them (named after the
 * SONAME: libavcodec.so.59 is in libavcodec59). */
#define GR__SONAME(name_, major_)  name_ ".so." AV_STRINGIFY(major_)
#define GR__PACKAGE(name_, major_) name_ AV_STRINGIFY(major_)
static const char *const default_sonames[GR__LIBAV_COUNT] = {
    [GR__LIBAVUTIL] = GR__SONAME("libavutil", LIBAVUTIL_VERSION_MAJOR),
    [GR__LIBAVCODEC] = GR__SONAME("libavcodec", LIBAVCODEC_VERSION_MAJOR),
    [GR__LIBAVFORMAT] = GR__SONAME("libavformat", LIBAVFORMAT_VERSION_MAJOR),
    [GR__LIBSWSCALE] = GR__SONAME("libswscale", LIBSWSCALE_VERSION_MAJOR),
};
static const char *const packages[GR__LIBAV_COUNT] = {
    [GR__LIBAVUTIL] = GR__PACKAGE("libavutil", LIBAVUTIL_VERSION_MAJOR),
    [GR__LIBAVCODEC] = GR__PACKAGE("libavcodec", LIBAVCODEC_VERSION_MAJOR),
    [GR__LIBAVFORMAT] = GR__PACKAGE("libavformat", LIBAVFORMAT_VERSION_MAJOR),
    [GR__LIBSWSCALE] = GR__PACKAGE("libswscale", LIBSWSCALE_VERSION_MAJOR),
};

/* dlsym's object pointer goes into a function pointer by its bytes (POSIX guarantees they have one
 * representation; ISO C has no conversion between the two). */
_Static_assert(sizeof(void *) == sizeof(void (*)(void)), "function pointers are not object-pointer sized");

static gr_status load(const char *const sonames[GR__LIBAV_COUNT], gr__libav_t *api, char *msg, size_t size) {
  void *lib[GR__LIBAV_COUNT];
  for (int i = 0; i < GR__LIBAV_COUNT; ++i) {
    /* Never dlclosed: LeakSanitizer needs the libraries' names to match its suppressions when it looks
     * at exit (scripts/test.sh), and a process that made one video may make another. */
    lib[i] = dlopen(sonames[i], RTLD_NOW | RTLD_LOCAL);
    if (!lib[i]) {
      const char *why = dlerror();
      snprintf(msg, size, "cannot load %s (%s): MP4 videos need it; install the Debian package '%s'",
               sonames[i], why ? why : "no reason given", packages[i]);
      return GR_E_IO;
    }
  }
  void *sym;
#define GR__LIBAV_LOAD(lib_, fn_)                                                                            \
  dlerror();                                                                                                 \
  if (!(sym = dlsym(lib[lib_], #fn_))) {                                                                     \
    const char *why = dlerror();                                                                             \
    snprintf(msg, size, "%s has no %s (%s): install the Debian package '%s'", sonames[lib_], #fn_,           \
             why ? why : "no reason given", packages[lib_]);                                                 \
    return GR_E_IO;                                                                                          \
  }                                                                                                          \
  memcpy(&api->fn_, &sym, sizeof sym);
  GR__LIBAV_FUNCTIONS(GR__LIBAV_LOAD)
#undef GR__LIBAV_LOAD
  return GR_OK;
}

/* Written once, by whichever thread opens the process's first video; read-only after. */
static struct {
  pthread_once_t once;
  gr_status status;
  char message[1024];
  gr__libav_t api;
} libav = {.once = PTHREAD_ONCE_INIT};

static void load_once(void) {
  libav.status = load(default_sonames, &libav.api, libav.message, sizeof libav.message);
}

gr_status gr__libav(const gr__libav_t **api, const char **why) {
  pthread_once(&libav.once, load_once);
  *api = &libav.api;
  *why = libav.status == GR_OK ? NULL : libav.message;
  return libav.status;
}

gr_status gr__libav_load(const char *const sonames[GR__LIBAV_COUNT], char *why, size_t size) {
  gr__libav_t api;
  return load(sonames, &api, why, size);
}
