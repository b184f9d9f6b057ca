/* Helpers of the report module shared with its tests; not public API. */
#ifndef GEARROTOR_REPORT_INTERNAL_H
#define GEARROTOR_REPORT_INTERNAL_H

#include <stddef.h>

#include <jansson.h>

/* Writes the reader's text of a JSON number into buf (NUL-terminated, truncated to n), by the rules in
 * report.h: plus nonzero puts '+' before a positive value, percent nonzero prints a real below 1e5 with
 * one decimal. Anything but a number gives an em dash. */
void gr__report_format_number(const json_t *number, int plus, int percent, char *buf, size_t n);

/* The report's key findings, sentences written from a summary.json object (its sweeps, comparisons,
 * critical speeds and criteria); a new array. */
json_t *gr__report_findings(const json_t *summary);

#endif
