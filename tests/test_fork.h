/* test_fork.h - running a case in a child process, for the suites whose
 * cases may crash (the failure they guard against) or need a second
 * process. Include it first, before test_util.h: it asks for POSIX. Where
 * there is no fork, HAVE_FORK stays undefined and those cases skip. */
#ifndef PHONG_TEST_FORK_H
#define PHONG_TEST_FORK_H

#if defined(__unix__) || defined(__APPLE__)
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* fork, waitpid, mkdtemp, symlink, mkfifo */
#endif
#endif
#include "test_util.h"

#if defined(__unix__) || defined(__APPLE__)
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#define HAVE_FORK 1
#endif

#ifdef HAVE_FORK
/* Skips the calling test where the environment sets PHONG_TEST_NO_FORK: an
 * emulator that cannot start a process (CI's qemu-user). */
static inline void need_fork(void) {
    if (getenv("PHONG_TEST_NO_FORK")) {
        print_message("no fork here (PHONG_TEST_NO_FORK): skipped\n");
        skip();
    }
}

/* Runs fn in a child process: 1 when it exits with status 0, 0 when it
 * fails, crashes or a sanitizer stops it. */
static inline int run_isolated(int (*fn)(void)) {
    int status = 0;
    pid_t pid;
    need_fork();
    fflush(NULL);
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0)
        _exit(fn() ? 0 : 1);
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}
#endif

#endif
