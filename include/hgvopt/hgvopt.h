/* hgvopt — optimal trajectories for hypersonic glide and entry vehicles.
 * One include for the whole public API. */
#ifndef HGVOPT_HGVOPT_H
#define HGVOPT_HGVOPT_H

#include "hgvopt/status.h"
#include "hgvopt/jet.h"
#include "hgvopt/model.h"
#include "hgvopt/gas.h"
#include "hgvopt/dynamics.h"
#include "hgvopt/problem.h"
#include "hgvopt/trajectory.h"
#include "hgvopt/sim.h"
#include "hgvopt/laws.h"
#include "hgvopt/report.h"
#include "hgvopt/csvread.h"
#include "hgvopt/plot.h"
#include "hgvopt/ocp.h"
#include "hgvopt/nlp.h"
#include "hgvopt/colloc.h"
#include "hgvopt/mesh.h"
#include "hgvopt/recheck.h"
#include "hgvopt/entry.h"
#include "hgvopt/kkt.h"
#include "hgvopt/sensitivity.h"
#include "hgvopt/study.h"
#include "hgvopt/sweep.h"
#include "hgvopt/footprint.h"
#include "hgvopt/compare.h"
#include "hgvopt/api.h"

#endif
