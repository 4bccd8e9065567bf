/* hgvopt — the figure functions of plot.h and hgv_study_plot, as calls into
 * the plot module (plot_module.h), which is loaded with dlopen on the
 * first call. The library itself does not link PLplot, so a program that
 * draws nothing never loads it.
 *
 * The module is looked for at $HGVOPT_PLOT_MODULE when that is set (and
 * only there), else beside the object this file is linked into (the
 * program, or libhgvopt.so): in its directory (the build tree), in
 * hgvopt/ below it (installed, from LIBDIR) and in HGV_PLOT_FROM_BINDIR
 * (installed, from BINDIR), then in HGV_PLOT_INSTALL_DIR. */
#define _GNU_SOURCE /* dladdr1 */
#include "io/plot_module.h"

#include <dlfcn.h>
#include <limits.h>
#include <link.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef HGV_PLOT_FROM_BINDIR
#define HGV_PLOT_FROM_BINDIR "../lib/hgvopt"
#endif
#ifndef HGV_PLOT_INSTALL_DIR
#define HGV_PLOT_INSTALL_DIR "/usr/local/lib/hgvopt"
#endif

static const hgv_plot_module *module;
static char why[400]; /* why the module did not load, for every later call */
static pthread_once_t once = PTHREAD_ONCE_INIT;

/* Open the module at path into module; 1 when path exists (loaded or not,
 * `why` then says what failed), 0 when there is no file there. */
static int try_path(const char *path)
{
    if (access(path, F_OK)) return 0;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL); /* NOW: a missing symbol fails here, not mid-figure */
    const hgv_plot_module *t = h ? dlsym(h, HGV_PLOT_MODULE_SYMBOL) : NULL;
    if (!h || !t) {
        snprintf(why, sizeof why, "%s", dlerror());
    } else if (t->abi != HGV_PLOT_MODULE_ABI || t->size != sizeof *t) {
        snprintf(why, sizeof why, "%s is from another build of hgvopt (interface %d, this one %d)", path,
                 t->abi, HGV_PLOT_MODULE_ABI);
    } else {
        module = t;
        return 1;
    }
    if (h) dlclose(h);
    return 1;
}

/* The directory of the object holding this code, or "": the program's
 * (its link map has no name; /proc/self/exe) or the shared library's. */
static void own_dir(char *dir)
{
    static const char here = 0;
    Dl_info info;
    struct link_map *map = NULL;
    char file[PATH_MAX];
    dir[0] = 0;
    if (!dladdr1(&here, &info, (void **)&map, RTLD_DL_LINKMAP) || !map) return;
    if (map->l_name && map->l_name[0]) {
        if (!realpath(map->l_name, file)) return;
    } else {
        ssize_t n = readlink("/proc/self/exe", file, sizeof file - 1);
        if (n <= 0) return;
        file[n] = 0;
    }
    char *slash = strrchr(file, '/');
    if (!slash) return;
    *slash = 0;
    snprintf(dir, PATH_MAX, "%s", slash == file ? "/" : file);
}

static void load(void)
{
    const char *env = getenv("HGVOPT_PLOT_MODULE");
    if (env && *env) {
        if (!try_path(env)) snprintf(why, sizeof why, "HGVOPT_PLOT_MODULE=%s: no such file", env);
        return;
    }
    char dir[PATH_MAX], path[PATH_MAX + 64];
    own_dir(dir);
    const char *sub[] = {".", "hgvopt", HGV_PLOT_FROM_BINDIR};
    for (size_t i = 0; dir[0] && i < sizeof sub / sizeof *sub; i++) {
        snprintf(path, sizeof path, "%s/%s/%s", dir, sub[i], HGV_PLOT_MODULE_FILE);
        if (try_path(path)) return;
    }
    if (try_path(HGV_PLOT_INSTALL_DIR "/" HGV_PLOT_MODULE_FILE)) return;
    snprintf(why, sizeof why,
             "no %s in %s, %s/hgvopt, %s/%s or %s (install hgvopt whole, or set HGVOPT_PLOT_MODULE to "
             "the file)",
             HGV_PLOT_MODULE_FILE, dir[0] ? dir : "(the program's directory)", dir, dir, HGV_PLOT_FROM_BINDIR,
             HGV_PLOT_INSTALL_DIR);
}

/* The loaded table, or NULL with err set (HGV_ERR_IO). */
static const hgv_plot_module *plot_module(hgv_error *err)
{
    pthread_once(&once, load);
    if (!module) hgv_error_set(err, HGV_ERR_IO, "hgv_plot", "cannot load the plot module: %s", why);
    return module;
}

hgv_status hgv_plot_available(hgv_error *err)
{
    return plot_module(err) ? HGV_OK : HGV_ERR_IO;
}

/* ---- the functions of plot.h and hgv_study_plot, forwarded ------------------------------ */

void hgv_plot_options_default(hgv_plot_options *o)
{
    const hgv_plot_module *m = plot_module(NULL);
    if (m) m->options_default(o);
    else memset(o, 0, sizeof *o);
}

void hgv_plot_options_problem(hgv_plot_options *o, const hgv_problem *p)
{
    const hgv_plot_module *m = plot_module(NULL);
    if (m) m->options_problem(o, p);
}

int hgv_plot_boundaries(const hgv_problem *p, int nlegs, const double *leg_end, hgv_plot_boundary *b)
{
    const hgv_plot_module *m = plot_module(NULL);
    return m ? m->boundaries(p, nlegs, leg_end, b) : 0;
}

void hgv_plot_zone_circle(const hgv_zone *z, double R, int n, double *lon, double *lat)
{
    const hgv_plot_module *m = plot_module(NULL);
    if (m) m->zone_circle(z, R, n, lon, lat);
}

void hgv_plot_waypoint_circle(const hgv_waypoint *w, double R, int n, double *lon, double *lat)
{
    const hgv_plot_module *m = plot_module(NULL);
    if (m) m->waypoint_circle(w, R, n, lon, lat);
}

hgv_status hgv_plot_format_of(const char *path, hgv_plot_format *f, hgv_error *err)
{
    const hgv_plot_module *m = plot_module(err);
    return m ? m->format_of(path, f, err) : HGV_ERR_IO;
}

const char *hgv_plot_format_ext(hgv_plot_format f)
{
    const hgv_plot_module *m = plot_module(NULL);
    return m ? m->format_ext(f) : "";
}

#define FORWARD_FIGURE(name)                                                                                 \
    hgv_status hgv_plot_##name(const char *path, const hgv_plot_series *s, int n, const hgv_plot_options *o, \
                               hgv_error *err)                                                               \
    {                                                                                                        \
        const hgv_plot_module *m = plot_module(err);                                                         \
        return m ? m->name(path, s, n, o, err) : HGV_ERR_IO;                                                 \
    }
FORWARD_FIGURE(corridor)
FORWARD_FIGURE(states)
FORWARD_FIGURE(path)
FORWARD_FIGURE(ground_track)

const hgv_plot_figure *hgv_plot_figures(void)
{
    static const hgv_plot_figure none[] = {{NULL, NULL, NULL}};
    const hgv_plot_module *m = plot_module(NULL);
    return m ? m->figures() : none;
}

int hgv_plot_limit_altitude(const hgv_model *mo, int quantity, double value, double v, double lift, double h_lo,
                            double h_hi, double *h)
{
    const hgv_plot_module *m = plot_module(NULL);
    return m ? m->limit_altitude(mo, quantity, value, v, lift, h_lo, h_hi, h) : 0;
}

hgv_status hgv_study_plot(const hgv_study *s, const hgv_study_record *recs, const char *out, const char *ext,
                          hgv_error *err)
{
    const hgv_plot_module *m = plot_module(err);
    return m ? m->study_plot(s, recs, out, ext, err) : HGV_ERR_IO;
}
