/* cli.h - the command-line conventions the example programs share, so that
 * render, demo, bench and error_vs_time behave alike:
 *   --help (or -h)   usage line, what the program does and every option, on
 *                    stdout; exit 0
 *   unknown option   "PROG: unknown option '--x'" and the usage, on stderr; exit 2
 *   bad value        "PROG: bad value for --opt: 'abc' (what is expected)"; exit 2
 * A header of static functions (for the examples, not part of phong.h). */
#ifndef PHONG_EXAMPLE_CLI_H
#define PHONG_EXAMPLE_CLI_H

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Quiet when a program uses only some of these; CLI_EXIT marks the
 * functions that never return (they exit), so compilers see it. */
#if defined(__GNUC__) || defined(__clang__)
#define CLI_FN   static __attribute__((unused))
#define CLI_EXIT static __attribute__((unused, noreturn))
#else
#define CLI_FN   static
#define CLI_EXIT static
#endif

typedef struct cli {
    const char *prog;  /* the program's name in messages */
    const char *usage; /* "usage: PROG ..." lines, each ending in '\n' */
    const char *help;  /* what it does, then the options, each line ending in '\n' */
} cli;

CLI_FN int cli_is_help(const char *arg) {
    return strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0;
}

CLI_EXIT void cli_help(const cli *c) {
    fputs(c->usage, stdout);
    fputs("\n", stdout);
    fputs(c->help, stdout);
    exit(0);
}

/* A usage error: the message (if any), then the usage, on stderr; exit 2. */
CLI_EXIT void cli_fail(const cli *c, const char *message) {
    if (message)
        fprintf(stderr, "%s: %s\n", c->prog, message);
    fputs(c->usage, stderr);
    fprintf(stderr, "Try '%s --help' for more.\n", c->prog);
    exit(2);
}

CLI_EXIT void cli_unknown(const cli *c, const char *arg) {
    char msg[256];
    snprintf(msg, sizeof msg, "unknown option '%.200s'", arg);
    cli_fail(c, msg);
}

/* The value of the option argv[*i]; exits when it is the last argument. */
CLI_FN const char *cli_value(const cli *c, int argc, char **argv, int *i) {
    char msg[256];
    if (*i + 1 < argc)
        return argv[++*i];
    snprintf(msg, sizeof msg, "option '%.200s' needs a value", argv[*i]);
    cli_fail(c, msg);
    return NULL;
}

CLI_EXIT void cli_bad_value(const cli *c, const char *opt, const char *value,
                            const char *expected) {
    char msg[512];
    snprintf(msg, sizeof msg, "bad value for %.100s: '%.200s' (%.150s)", opt, value, expected);
    cli_fail(c, msg);
}

/* A whole decimal integer in [lo, hi], or a usage error naming opt and value. */
CLI_FN int cli_int(const cli *c, const char *opt, const char *value, int lo, int hi) {
    char *end, expected[96];
    long v;
    errno = 0;
    v = strtol(value, &end, 10);
    if (end == value || *end != '\0' || errno == ERANGE || v < lo || v > hi) {
        snprintf(expected, sizeof expected, "an integer from %d to %d", lo, hi);
        cli_bad_value(c, opt, value, expected);
    }
    return (int)v;
}

/* A finite number in [lo, hi], or a usage error naming opt and value. */
CLI_FN double cli_double(const cli *c, const char *opt, const char *value, double lo, double hi) {
    char *end, expected[96];
    double v;
    errno = 0;
    v = strtod(value, &end);
    if (end == value || *end != '\0' || errno == ERANGE || !(v >= lo && v <= hi)) {
        snprintf(expected, sizeof expected, "a number from %g to %g", lo, hi);
        cli_bad_value(c, opt, value, expected);
    }
    return v;
}

#endif
