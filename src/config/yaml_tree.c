/* libyaml events -> a small node tree with positions.
 *
 * libyaml's own document API drops nothing we need, but walking it means juggling node ids;
 * a tree of our own keeps the schema code short. Aliases are resolved by copying the anchored
 * node, with a budget on the total node count so that "billion laughs" documents fail cleanly. */
#include "config_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#define NODE_BUDGET 1000000
#define MAX_DEPTH   64

typedef struct {
  char *name;
  gr__ynode *node;
} anchor_t;

typedef struct {
  const char *name;
  const char *text;
  size_t len;
  gr_error_t *err;
  size_t n_nodes;
  gr__ynode *stack[MAX_DEPTH];
  char *stack_anchor[MAX_DEPTH];
  size_t depth;
  anchor_t *anchors;
  size_t n_anchors, cap_anchors;
  gr__ynode *root;
  int documents;
} builder_t;

void gr__ynode_free(gr__ynode *node) {
  if (!node)
    return;
  for (size_t i = 0; i < node->n_kids; i++)
    gr__ynode_free(node->kids[i]);
  free(node->kids);
  free(node->text);
  free(node);
}

bool gr__ynode_is_null(const gr__ynode *node) {
  if (!node)
    return true;
  if (node->kind != GR__Y_SCALAR || !node->plain)
    return false;
  const char *t = node->text;
  return t[0] == '\0' || strcmp(t, "~") == 0 || strcmp(t, "null") == 0 || strcmp(t, "Null") == 0 ||
         strcmp(t, "NULL") == 0;
}

static gr__ynode *new_node(builder_t *b, gr__ykind kind, yaml_mark_t mark) {
  if (b->n_nodes >= NODE_BUDGET)
    return NULL;
  gr__ynode *n = calloc(1, sizeof *n);
  if (!n)
    return NULL;
  b->n_nodes++;
  n->kind = kind;
  n->line = (int)mark.line + 1;
  n->column = (int)mark.column + 1;
  return n;
}

static bool add_kid(gr__ynode *parent, gr__ynode *kid) {
  if (parent->n_kids == parent->cap_kids) {
    size_t cap = parent->cap_kids ? 2 * parent->cap_kids : 8;
    gr__ynode **k = realloc(parent->kids, cap * sizeof *k);
    if (!k)
      return false;
    parent->kids = k;
    parent->cap_kids = cap;
  }
  parent->kids[parent->n_kids++] = kid;
  return true;
}

static gr__ynode *copy_node(builder_t *b, const gr__ynode *src) {
  if (b->n_nodes >= NODE_BUDGET)
    return NULL;
  gr__ynode *n = calloc(1, sizeof *n);
  if (!n)
    return NULL;
  b->n_nodes++;
  n->kind = src->kind;
  n->line = src->line;
  n->column = src->column;
  n->plain = src->plain;
  if (src->text && !(n->text = strdup(src->text))) {
    gr__ynode_free(n);
    return NULL;
  }
  for (size_t i = 0; i < src->n_kids; i++) {
    gr__ynode *k = copy_node(b, src->kids[i]);
    if (!k || !add_kid(n, k)) {
      gr__ynode_free(k);
      gr__ynode_free(n);
      return NULL;
    }
  }
  return n;
}

static bool remember_anchor(builder_t *b, const char *anchor, gr__ynode *node) {
  if (!anchor)
    return true;
  if (b->n_anchors == b->cap_anchors) {
    size_t cap = b->cap_anchors ? 2 * b->cap_anchors : 8;
    anchor_t *a = realloc(b->anchors, cap * sizeof *a);
    if (!a)
      return false;
    b->anchors = a;
    b->cap_anchors = cap;
  }
  char *name = strdup(anchor);
  if (!name)
    return false;
  b->anchors[b->n_anchors].name = name;
  b->anchors[b->n_anchors].node = node;
  b->n_anchors++;
  return true;
}

static const gr__ynode *find_anchor(const builder_t *b, const char *name) {
  for (size_t i = b->n_anchors; i-- > 0;)
    if (strcmp(b->anchors[i].name, name) == 0)
      return b->anchors[i].node;
  return NULL;
}

static void fail_at(builder_t *b, yaml_mark_t mark, const char *what) {
  gr_error_add(b->err, GR_E_INPUT, "%s:%d:%d: error: %s", b->name, (int)mark.line + 1, (int)mark.column + 1,
               what);
}

/* Attaches a finished node to the open collection (or makes it the root). */
static bool attach(builder_t *b, gr__ynode *node) {
  if (b->depth == 0) {
    b->root = node;
    return true;
  }
  return add_kid(b->stack[b->depth - 1], node);
}

static gr_status handle(builder_t *b, yaml_event_t *ev) {
  char msg[512];
  switch (ev->type) {
  case YAML_DOCUMENT_START_EVENT:
    if (++b->documents > 1) {
      fail_at(b, ev->start_mark, "a study file holds one YAML document; found a second '---'");
      return GR_E_INPUT;
    }
    return GR_OK;
  case YAML_SCALAR_EVENT: {
    gr__ynode *n = new_node(b, GR__Y_SCALAR, ev->start_mark);
    if (!n)
      goto nomem;
    n->text = malloc(ev->data.scalar.length + 1);
    if (!n->text) {
      gr__ynode_free(n);
      goto nomem;
    }
    memcpy(n->text, ev->data.scalar.value, ev->data.scalar.length);
    n->text[ev->data.scalar.length] = '\0';
    if (strlen(n->text) != ev->data.scalar.length) {
      gr__ynode_free(n);
      fail_at(b, ev->start_mark, "a value contains a NUL character");
      return GR_E_INPUT;
    }
    n->plain = ev->data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
    if (!attach(b, n)) {
      gr__ynode_free(n);
      goto nomem;
    }
    if (!remember_anchor(b, (const char *)ev->data.scalar.anchor, n))
      goto nomem;
    return GR_OK;
  }
  case YAML_SEQUENCE_START_EVENT:
  case YAML_MAPPING_START_EVENT: {
    if (b->depth >= MAX_DEPTH) {
      fail_at(b, ev->start_mark, "nesting too deep");
      return GR_E_INPUT;
    }
    gr__ynode *n = new_node(b, ev->type == YAML_MAPPING_START_EVENT ? GR__Y_MAP : GR__Y_SEQ, ev->start_mark);
    if (!n)
      goto nomem;
    if (!attach(b, n)) {
      gr__ynode_free(n);
      goto nomem;
    }
    const yaml_char_t *anchor =
        ev->type == YAML_MAPPING_START_EVENT ? ev->data.mapping_start.anchor : ev->data.sequence_start.anchor;
    char *a = NULL;
    if (anchor && !(a = strdup((const char *)anchor)))
      goto nomem;
    b->stack_anchor[b->depth] = a;
    b->stack[b->depth++] = n;
    return GR_OK;
  }
  case YAML_SEQUENCE_END_EVENT:
  case YAML_MAPPING_END_EVENT: {
    if (b->depth == 0)
      return GR_E_INTERNAL;
    b->depth--;
    char *a = b->stack_anchor[b->depth];
    b->stack_anchor[b->depth] = NULL;
    /* Registered only when complete, so an alias inside its own anchor (a cycle) finds nothing. */
    bool ok = remember_anchor(b, a, b->stack[b->depth]);
    free(a);
    if (!ok)
      goto nomem;
    return GR_OK;
  }
  case YAML_ALIAS_EVENT: {
    const gr__ynode *src = find_anchor(b, (const char *)ev->data.alias.anchor);
    if (!src) {
      snprintf(msg, sizeof msg, "unknown alias '*%s' (no complete anchor '&%s' before it)",
               (const char *)ev->data.alias.anchor, (const char *)ev->data.alias.anchor);
      fail_at(b, ev->start_mark, msg);
      return GR_E_INPUT;
    }
    gr__ynode *n = copy_node(b, src);
    if (!n) {
      if (b->n_nodes >= NODE_BUDGET) {
        fail_at(b, ev->start_mark, "the document expands to too many nodes (aliases nested too deeply?)");
        return GR_E_INPUT;
      }
      goto nomem;
    }
    n->line = (int)ev->start_mark.line + 1;
    n->column = (int)ev->start_mark.column + 1;
    if (!attach(b, n)) {
      gr__ynode_free(n);
      goto nomem;
    }
    return GR_OK;
  }
  default:
    return GR_OK;
  }
nomem:
  if (b->n_nodes >= NODE_BUDGET) {
    fail_at(b, ev->start_mark, "the document has too many nodes");
    return GR_E_INPUT;
  }
  gr_error_add(b->err, GR_E_NOMEM, "%s: out of memory while reading the YAML", b->name);
  return GR_E_NOMEM;
}

/* libyaml's message, plus a hint for the mistake people make most (tabs). */
static void syntax_error(builder_t *b, const yaml_parser_t *p) {
  char msg[512];
  yaml_mark_t mark = p->problem_mark;
  const char *problem = p->problem ? p->problem : "malformed YAML";
  const char *hint = "";
  if (mark.index < b->len && b->text[mark.index] == '\t')
    hint = " (a tab: YAML indentation must use spaces)";
  if (p->context)
    snprintf(msg, sizeof msg, "invalid YAML: %s (%s at line %d, column %d)%s", problem, p->context,
             (int)p->context_mark.line + 1, (int)p->context_mark.column + 1, hint);
  else
    snprintf(msg, sizeof msg, "invalid YAML: %s%s", problem, hint);
  fail_at(b, mark, msg);
}

gr_status gr__yaml_parse(const char *text, size_t len, const char *name, gr__ynode **root, gr_error_t *err) {
  *root = NULL;
  builder_t b;
  memset(&b, 0, sizeof b);
  b.name = name;
  b.text = text;
  b.len = len;
  b.err = err;

  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser))
    return gr_error_add(err, GR_E_NOMEM, "%s: cannot initialise the YAML parser", name);
  yaml_parser_set_input_string(&parser, (const unsigned char *)text, len);
  yaml_parser_set_encoding(&parser, YAML_UTF8_ENCODING);

  gr_status st = GR_OK;
  for (;;) {
    yaml_event_t ev;
    if (!yaml_parser_parse(&parser, &ev)) {
      syntax_error(&b, &parser);
      st = GR_E_INPUT;
      break;
    }
    st = handle(&b, &ev);
    bool done = ev.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&ev);
    if (st != GR_OK || done)
      break;
  }
  yaml_parser_delete(&parser);

  for (size_t i = 0; i < b.n_anchors; i++)
    free(b.anchors[i].name);
  free(b.anchors);
  for (size_t i = 0; i < b.depth; i++)
    free(b.stack_anchor[i]);
  if (st != GR_OK) {
    gr__ynode_free(b.root);
    return st;
  }
  *root = b.root;
  return GR_OK;
}
