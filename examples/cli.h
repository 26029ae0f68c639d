/* cli.h - the command-line conventions the example programs share, so that
 * render, demo, bench and error_vs_time behave alike:
 *   --help (or -h)   usage line, what the program does and every option, on
 *                    stdout; exit 0
 *   unknown option   "PROG: unknown option '--x'" and the usage, on stderr; exit 2
 *   bad value        "PROG: bad value for --opt: 'abc' (what is expected)"; exit 2
 *   --opt=VALUE      the same as --opt VALUE, for every option that takes a
 *                    value (cli_args); "--flag=x" of one that takes none is a
 *                    usage error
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
    const char *prog;          /* the program's name in messages */
    const char *usage;         /* "usage: PROG ..." lines, each ending in '\n' */
    const char *help;          /* what it does, then the options, each line ending in '\n' */
    const char *const *valued; /* the options that take a value, NULL-terminated */
    const char *const *flags;  /* the options that take none, NULL-terminated */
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

/* Whether the first n bytes of arg are one of names (a NULL-terminated list). */
CLI_FN int cli__listed(const char *const *names, const char *arg, size_t n) {
    for (; names && *names; names++)
        if (strlen(*names) == n && strncmp(*names, arg, n) == 0)
            return 1;
    return 0;
}

static char **cli__kept;

/* argv with every "--opt=VALUE" of an option that takes a value split into
 * "--opt" and "VALUE", so that the parsers see one form only; *argc is
 * updated. Called first thing in main; the array lives until exit. */
CLI_FN char **cli_args(const cli *c, int *argc, char **argv) {
    char **out = (char **)malloc((2 * (size_t)*argc + 1) * sizeof *out);
    int i, n = 0;
    if (!out) {
        fprintf(stderr, "%s: out of memory\n", c->prog);
        exit(1);
    }
    for (i = 0; i < *argc; i++) {
        const char *a = argv[i], *eq = strchr(a, '=');
        size_t len = eq ? (size_t)(eq - a) : 0;
        if (i > 0 && eq && a[0] == '-' && a[1] == '-' && cli__listed(c->valued, a, len)) {
            char *name = (char *)malloc(len + 1);
            if (!name) {
                fprintf(stderr, "%s: out of memory\n", c->prog);
                exit(1);
            }
            memcpy(name, a, len);
            name[len] = '\0';
            out[n++] = name;
            out[n++] = argv[i] + len + 1;
            continue;
        }
        if (i > 0 && eq && a[0] == '-' && a[1] == '-' && cli__listed(c->flags, a, len)) {
            char msg[256];
            snprintf(msg, sizeof msg, "option '%.*s' takes no value", (int)(len < 200 ? len : 200),
                     a);
            cli_fail(c, msg);
        }
        out[n++] = argv[i];
    }
    out[n] = NULL;
    *argc = n;
    cli__kept = out; /* reachable to the end: not a leak */
    return out;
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
