/* The off-screen GL context behind a small interface, so that an EGL (surfaceless, GPU) backend can
 * sit beside OSMesa later without touching the renderer. */
#ifndef GR_RENDER_BACKEND_H
#define GR_RENDER_BACKEND_H

#include "gearrotor/core.h"

typedef void (*gr__gl_proc_t)(void);

typedef struct gr__backend gr__backend_t;

typedef struct {
  const char *name;
  gr_status (*make_current)(gr__backend_t *backend, gr_error_t *err);
  /* GL entry point by name, or NULL (the context must be current for some backends). */
  gr__gl_proc_t (*get_proc)(const char *name);
  /* Reads width x height RGBA8 pixels of the bound read framebuffer, rows bottom-up as GL stores them. */
  void (*read_pixels)(gr__backend_t *backend, int width, int height, unsigned char *rgba);
  void (*destroy)(gr__backend_t *backend);
} gr__backend_ops_t;

struct gr__backend {
  const gr__backend_ops_t *ops;
};

/* A GL 4.5 core context for frames of width x height. The renderer draws into its own framebuffer
 * objects of that size, so OSMesa's default framebuffer only has to exist (it is 4x4); a backend that
 * needs a real surface of the frame's size (a pbuffer) has the size at hand. */
gr_status gr__backend_osmesa_create(int width, int height, gr__backend_t **out, gr_error_t *err);

/* What the first OSMesa context does once for the process (libOSMesa is opened then, not linked): opens
 * soname and looks up every OSMesa entry point the backend uses, into a table that is then dropped.
 * GR_E_IO naming the library, dlerror's reason and the Debian package when either fails. For the
 * tests, which give it names that do not exist or lack the entry points. */
gr_status gr__osmesa_load(const char *soname, gr_error_t *err);

#endif
