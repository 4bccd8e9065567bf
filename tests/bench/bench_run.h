/* One whole-process run for the benchmarks: fork, exec argv (argv[0] a
 * path) with stdout and stderr to /dev/null, reap with wait4. */
#ifndef HGV_BENCH_RUN_H
#define HGV_BENCH_RUN_H

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    double wall_s; /* fork to reap [s] */
    double cpu_s;  /* user + system time the kernel charged to the child [s] */
    double rss_mb; /* the child's peak resident set [MB] */
    int exit_code; /* its exit status, or -1 when it did not run or exit */
} bench_run_result;

static inline double bench_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline bench_run_result bench_run(char *const argv[])
{
    bench_run_result r = {NAN, NAN, NAN, -1};
    fflush(stdout); /* the child must not inherit (and print again) buffered output */
    double t0 = bench_now_s();
    pid_t pid = fork();
    if (pid < 0) return r;
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
        execv(argv[0], argv);
        _exit(127);
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid) return r;
    r.wall_s = bench_now_s() - t0;
    r.cpu_s = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
              1e-6 * (double)ru.ru_stime.tv_usec;
    r.rss_mb = (double)ru.ru_maxrss / 1024.0; /* Linux: kB */
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

#endif
