/* gearrotor template: the small mustache-style engine the report writes its HTML with.
 *
 * Debian packages no C mustache library, so this is the subset a report needs, compiled once and rendered
 * many times against jansson values (the same values the report writes to summary.json).
 *
 * Tags. NAME below is a name as defined under "Names".
 *   {{NAME}}            the value, HTML-escaped: & < > " ' become &amp; &lt; &gt; &quot; &#39;
 *   {{{NAME}}} {{&NAME}} the value unescaped; only for markup the report built itself
 *   {{#NAME}}...{{/NAME}} section, see "Sections"
 *   {{^NAME}}...{{/NAME}} inverted section: the body renders once when the section would be skipped
 *   {{>PARTIAL}}        another template, rendered in the current context (see "Partials")
 *   {{! text }}         comment, dropped; may span lines and hold anything but "}}"
 * Whitespace around NAME inside the braces is ignored ({{ name }}, {{# name }}). Set-delimiter tags
 * ({{=<% %>=}}) are not supported and are an error. Text outside tags is copied byte for byte.
 *
 * Names. "." is the current item. Otherwise one or more segments joined by '.', each segment one or more
 * of A-Z a-z 0-9 _ - or any byte >= 0x80 (UTF-8 keys). Partial names may also hold '/' and '.'. The
 * first segment is looked up in the innermost context that is an object holding that key, walking
 * outwards to the data root; further segments must be keys of the value found so far ("a.b.c" renders
 * nothing when a has no b, even if an outer context has one: mustache's rule).
 *
 * Values. A string renders as itself. An integer renders exactly (%lld); a real with %.6g, so anything
 * that needs a particular precision or unit should arrive as a pre-formatted string. true and false
 * render as "true" and "false", null as nothing. An object or array in a {{NAME}} tag is an error.
 *
 * Sections. For {{#NAME}}: an array renders the body once per item, the item pushed as the current
 * context (outer names still resolve by walking up); an empty array, false, null and "" skip the body;
 * any other value (object, non-empty string, number -- 0 included --, true) renders the body once with
 * that value pushed, so {{.}} inside shows it and an object's keys resolve first.
 *
 * Missing names. A name that resolves to nothing renders as empty / a skipped section / an inverted
 * body, unless options.strict is set: then every tag whose name resolves to nothing (variables,
 * sections and inverted sections alike; a key holding null is not missing) is an error naming the name
 * and its position. The report's tests render in strict mode so a typo in a template fails loudly.
 *
 * Standalone lines. A line holding only spaces/tabs and one section, inverted, close, comment or
 * partial tag is removed whole (its indentation, the tag and its line break, "\n" or "\r\n"), as
 * mustache does, so block tags on their own lines leave no blank lines in the HTML. A standalone
 * partial's indentation is prefixed to every line the partial's own text starts (text from values is
 * not re-indented). Variable tags never make a line standalone.
 *
 * Partials. options.load is asked for a partial's text by name, at most once per name per render (the
 * compiled partial is kept for the rest of that render, so a partial inside a loop costs one load).
 * gr_template_load_dir reads DIR/NAME.html. Partials may include partials, recursively, up to
 * options.max_partial_depth levels.
 *
 * Errors are GR_E_INPUT (I/O failures of the loader are GR_E_IO), one line "SOURCE:LINE:COL: message"
 * each, SOURCE the name given at compile time; lines count from 1 at "\n", columns count UTF-8
 * characters from 1. An error inside a partial is followed by one "  included from SOURCE:LINE:COL"
 * line per level. Compile errors: unclosed tag, empty or invalid tag name, unsupported tag, unclosed
 * section (named, at the position it opened), a close that does not match ("{{/b}} closes {{#a}} opened
 * at 3:5") or closes nothing, sections nested deeper than GR_TEMPLATE_MAX_NESTING. Render errors:
 * unknown partial, partial depth exceeded, missing name in strict mode, object/array as a value, output
 * larger than options.max_output, more than options.max_output tags and texts visited (nested sections
 * over arrays can loop exponentially often while writing nothing).
 *
 * Safety. The engine reads only the len bytes it is given (the text need not be NUL-terminated and may
 * hold NUL bytes), recurses at most GR_TEMPLATE_MAX_NESTING sections per partial level and at most
 * GR_TEMPLATE_MAX_PARTIAL_DEPTH partial levels, and keeps no global state: a compiled template is
 * read-only while rendering, so threads may render the same template at once. */
#ifndef GEARROTOR_TEMPLATE_H
#define GEARROTOR_TEMPLATE_H

#include <stddef.h>

#include <jansson.h>

#include "gearrotor/core.h"

#ifdef __cplusplus
extern "C" {
#endif

#define GR_TEMPLATE_MAX_NESTING           64
#define GR_TEMPLATE_DEFAULT_PARTIAL_DEPTH 16
#define GR_TEMPLATE_MAX_PARTIAL_DEPTH     64
#define GR_TEMPLATE_DEFAULT_MAX_OUTPUT    ((size_t)256 << 20)

typedef struct gr_template gr_template_t;

/* What a loader hands back for one partial. Both strings are malloc'd and become the engine's (freed
 * with free()). text == NULL with GR_OK means "no such partial" and gives an unknown-partial error at
 * the tag; source is the name errors inside the partial carry (e.g. its file path), NULL for NAME. */
typedef struct {
  char *text;
  size_t len;
  char *source;
} gr_template_source_t;

/* Fills *src (zeroed on entry). Returns GR_OK (found or not found) or the error that stopped it. */
typedef gr_status (*gr_template_loader_fn)(void *user, const char *name, gr_template_source_t *src,
                                           gr_error_t *err);

typedef struct {
  int strict;                 /* nonzero: a name that resolves to nothing is an error */
  gr_template_loader_fn load; /* NULL: every partial is unknown */
  void *load_user;            /* passed to load; for gr_template_load_dir, the directory (char *) */
  int max_partial_depth;      /* 0: GR_TEMPLATE_DEFAULT_PARTIAL_DEPTH; 1..GR_TEMPLATE_MAX_PARTIAL_DEPTH */
  size_t max_output;          /* bytes, and tags visited; 0: GR_TEMPLATE_DEFAULT_MAX_OUTPUT (bounds loops) */
} gr_template_options_t;

/* Compiles len bytes of text. source names the template in errors (NULL: "<template>"). On error *out
 * is NULL. */
gr_status gr_template_compile(const char *text, size_t len, const char *source, gr_template_t **out,
                              gr_error_t *err);

/* Reads and compiles a file; errors carry path as the source. */
gr_status gr_template_compile_file(const char *path, gr_template_t **out, gr_error_t *err);

/* Renders against data (any json value; NULL: no names resolve). options NULL: the defaults (not
 * strict, no partials). *out is malloc'd and NUL-terminated, *out_len its length without the NUL
 * (out_len may be NULL); on error *out is NULL. */
gr_status gr_template_render(const gr_template_t *tpl, const json_t *data,
                             const gr_template_options_t *options, char **out, size_t *out_len,
                             gr_error_t *err);

void gr_template_free(gr_template_t *tpl);

/* Loader for options.load that reads DIR/NAME.html, DIR being load_user (a const char * path). Names
 * with an empty, "." or ".." path segment or a leading '/' are refused (they would leave DIR); a file
 * that does not exist is "no such partial". */
gr_status gr_template_load_dir(void *dir, const char *name, gr_template_source_t *src, gr_error_t *err);

#ifdef __cplusplus
}
#endif
#endif
