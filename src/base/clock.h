/* Wall-clock time for the timings the outputs report. */
#ifndef HGV_CLOCK_H
#define HGV_CLOCK_H

/* Seconds on the monotonic clock (differences only). */
double hgv_clock_s(void);

#endif
