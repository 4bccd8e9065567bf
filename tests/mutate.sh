#!/usr/bin/env bash
# Mutation testing: plant one-line bugs in a scratch copy of the tree, one at
# a time, build incrementally and run the tests that should catch each.
#
#   bash tests/mutate.sh [--check] [ID-REGEX]
#
# --check only verifies that every mutant's original text occurs exactly once
# (no build). ID-REGEX selects mutants by id (e.g. 'model|mesh'). Environment:
# HGV_MUTATE_DIR scratch directory (default: a new one under /tmp, removed at
# the end; a given one is kept, and its build reused), HGV_MUTATE_JOBS (2).
#
# A mutant is: "@ ID | FILE | TESTS" (TESTS a list of ctest names separated by
# blanks), then "- ORIGINAL" (an exact text, unique in FILE) and
# "+ REPLACEMENT". Each mutant is reported killed (a test failed), survived
# (all passed), stale (its original text is not found once in FILE) or
# unbuilt (it does not compile). Exit status 0 only when every mutant was
# killed. Results: results/mutation.md.
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
check_only=0
[ "${1:-}" = "--check" ] && check_only=1 && shift
select=${1:-.}
jobs=${HGV_MUTATE_JOBS:-2}

mutants() {
    cat <<'EOF'
@ model-psi-lift-sign | src/model/model_eqs.h | test_hand_values test_sim
- DIV(SUB(DIV(MUL(lm, ss), cg), MUL(MUL(v2r, cg), MUL(cp, tphi)))
+ DIV(SUB(DIV(MUL(lm, NEG(ss)), cg), MUL(MUL(v2r, cg), MUL(cp, tphi)))
@ model-psi-tanphi-sign | src/model/model_eqs.h | test_hand_values test_sim
- DIV(SUB(DIV(MUL(lm, ss), cg), MUL(MUL(v2r, cg), MUL(cp, tphi)))
+ DIV(ADD(DIV(MUL(lm, ss), cg), MUL(MUL(v2r, cg), MUL(cp, tphi)))
@ model-gamma-centrifugal-sign | src/model/model_eqs.h | test_hand_values test_sim
- SUB(MUL(lm, cs), MUL(SUB(g, v2r), cg))
+ SUB(MUL(lm, cs), MUL(ADD(g, v2r), cg))
@ model-vdot-gravity-sign | src/model/model_eqs.h | test_hand_values test_sim
- NEG(ADD(dm, MUL(g, sg)))
+ NEG(SUB(dm, MUL(g, sg)))
@ model-theta-no-cosphi | src/model/model_eqs.h | test_hand_values test_sim
- DIV(MUL(vcg, cp), MUL(r, cphi))
+ DIV(MUL(vcg, cp), r)
@ model-radius-without-altitude | src/model/model_eqs.h | test_hand_values test_sim
- J r = ADDC(x[HGV_X_H], m->planet.radius); /* r = R + h */
+ J r = ADDC(SCALE(x[HGV_X_H], 0.0), m->planet.radius);
@ model-qbar-factor | src/model/model_eqs.h | test_hand_values test_model
- SCALE(MUL(rho, SQ(v)), 0.5)
+ SCALE(MUL(rho, SQ(v)), 0.25)
@ model-load-without-drag | src/model/model_eqs.h | test_hand_values test_model
- SCALE(SQRT(ADD(SQ(lm), SQ(dm))), 1.0 / HGV_G0)
+ SCALE(SQRT(SQ(lm)), 1.0 / HGV_G0)
@ model-sutton-graves-power | src/model/model_eqs.h | test_hand_values test_model
- return SCALE(MUL(s, POWC(v, h->velocity_exponent)), h->k);
+ return SCALE(MUL(s, POWC(v, 0.97 * h->velocity_exponent)), h->k);
@ model-polar-linear | src/model/model_eqs.h | test_hand_values test_model
- ADDC(SCALE(SQ(u), a->k), a->cd0)
+ ADDC(SCALE(u, a->k), a->cd0)
@ core-trapezoid-weight | src/core/collocation.c | test_collocation test_mesh
- double a = -o->t_scale * h / (2.0 * o->x_scale[i]);
+ double a = -o->t_scale * h / (2.2 * o->x_scale[i]);
@ core-hs-interpolation-defect | src/core/collocation.c | test_collocation test_mesh
- add_use(c, fjet(c, pa, i), rm, -s / 8.0, 1);
+ add_use(c, fjet(c, pa, i), rm, -s / 6.0, 1);
@ core-hs-simpson-midpoint | src/core/collocation.c | test_collocation test_mesh
- add_use(c, fjet(c, pm, i), rs, -4.0 * s / 6.0, 1);
+ add_use(c, fjet(c, pm, i), rs, -3.9 * s / 6.0, 1);
@ core-quadrature-midpoint | src/core/collocation.c | test_collocation test_mesh
- if (hs && p % 2) return 4.0 * (c->mesh[k + 1] - c->mesh[k]) / 6.0;
+ if (hs && p % 2) return 3.0 * (c->mesh[k + 1] - c->mesh[k]) / 6.0;
@ core-hs-mean-control | src/core/collocation.c | test_collocation test_mesh
- hgv_cvar m = {2, {a, b}, {0.5, 0.5}, o->u_scale[j]};
+ hgv_cvar m = {2, {a, b}, {0.75, 0.25}, o->u_scale[j]};
@ core-path-multiplier-sign | src/core/nlp.c | test_collocation test_mesh
- r->path_mult[p * o->npath + j] = -r->lambda[row] * o->obj_scale / o->path_scale[j];
+ r->path_mult[p * o->npath + j] = r->lambda[row] * o->obj_scale / o->path_scale[j];
@ mesh-simpson-weight | src/core/mesh.c | test_hand_values test_mesh
- wq = (j % 2 ? 4.0 : 2.0) * h / (3.0 * M);
+ wq = (j % 2 ? 4.0 : 2.0) * h / (6.0 * M);
@ mesh-simpson-pattern | src/core/mesh.c | test_hand_values test_mesh
- wq = (j % 2 ? 4.0 : 2.0) * h / (3.0 * M);
+ wq = (j % 2 ? 2.0 : 4.0) * h / (3.0 * M);
@ mesh-state-size | src/core/mesh.c | test_hand_values test_mesh
- *eta = fmax(*eta, sum[i] / (1.0 + w[i]));
+ *eta = fmax(*eta, sum[i]);
@ mesh-hermite-derivative | src/core/mesh.c | test_hand_values test_mesh
- d10 = 3 * s2 - 4 * sg + 1, d01 = -d00, d11 = 3 * s2 - 2 * sg;
+ d10 = 3 * s2 - 4 * sg + 1, d01 = -d00, d11 = 3 * s2 - 2.5 * sg;
@ mesh-pieces-kappa | src/core/mesh.c | test_mesh
- double n = ceil(pow(e / (KAPPA * tol), 1.0 / order));
+ double n = ceil(pow(e / tol, 1.0 / order));
@ recheck-tolerance-swap | src/entry/recheck.c | test_recheck
- out->relative_error <= p->recheck_tolerance && out->max_path_violation <= p->recheck_path_tolerance;
+ out->relative_error <= p->recheck_path_tolerance && out->max_path_violation <= p->recheck_path_tolerance;
@ recheck-range-no-crossrange | src/entry/recheck.c | test_recheck
- double range = fmax(hypot(dc, cc), 1e3);
+ double range = fmax(fabs(dc), 1e3);
@ recheck-speed-reference | src/entry/recheck.c | test_recheck
- double vref = fmax(fmax(fabs(x0[HGV_X_V]), fabs(xc[HGV_X_V])), 1.0);
+ double vref = fmax(fabs(xc[HGV_X_V]), 1.0);
@ recheck-path-excess | src/entry/recheck.c | test_recheck
- fmax(res->peak[q] / lim - 1.0, 0.0)
+ fmax(res->peak[q] / lim - 1.002, 0.0)
@ recheck-worst-final | src/entry/recheck.c | test_recheck
- return rc->altitude_rel >= rc->velocity_rel ? "altitude" : "speed";
+ return rc->altitude_rel >= rc->velocity_rel ? "speed" : "altitude";
@ diagnose-recheck-tolerance | src/entry/entry_diagnose.c | test_recheck test_diagnose
- } else if (rc->relative_error <= p->recheck_tolerance) {
+ } else if (rc->relative_error <= p->recheck_path_tolerance) {
@ diagnose-entry-limit-slack | src/entry/entry_diagnose.c | test_diagnose
- if (v <= lim * (1.0 + REL_SLACK)) continue;
+ if (v <= lim * (1.5 + REL_SLACK)) continue;
@ diagnose-energy-slack | src/entry/entry_diagnose.c | test_diagnose
- if (!(ef > e0 + REL_SLACK * fabs(e0))) return HGV_OK;
+ if (!(ef > e0 + 0.5 * fabs(e0))) return HGV_OK;
@ kkt-gradient-difference | src/core/kkt.c | test_sensitivity
- k->dgl[i] = (k->pg[0][i] - k->pg[1][i]) / step;
+ k->dgl[i] = (k->pg[0][i] - k->pg[1][i]) / (2.0 * step);
@ kkt-envelope-sign | src/core/kkt.c | test_sensitivity
- d += k->lambda[r] * k->dres[r];
+ d -= k->lambda[r] * k->dres[r];
@ kkt-rhs-sign | src/core/kkt.c | test_sensitivity
- if (k->fidx[i] >= 0) k->b[k->fidx[i]] = -k->dgl[i];
+ if (k->fidx[i] >= 0) k->b[k->fidx[i]] = k->dgl[i];
@ kkt-assembly-no-transpose | src/core/kkt.c | test_kkt_values test_sensitivity
- add_triplet(k, col, k->nfree + r, k->nnz_hess + e);
+ (void)0;
@ sens-json-chain | src/entry/sensitivity_report.c | test_kkt_values
- json_object_set_new(o, "dV_dp_chain", num(sp->dV_chain));
+ json_object_set_new(o, "dV_dp_chain", num(sp->dV));
@ sens-table-fd-half | src/entry/sensitivity_report.c | test_kkt_values
- cell(f, sp->has_fd, sp->fd_dV_half);
+ cell(f, sp->has_fd, sp->fd_dV);
@ sens-trajectory-gamma-deg | src/entry/sensitivity_report.c | test_kkt_values
- {1.0, DEG, DEG, 1.0, DEG, DEG}
+ {1.0, DEG, DEG, 1.0, 1.0, DEG}
@ units-foot | src/problem/units.c | test_problem
- #define FT 0.3048          /* m */
+ #define FT 0.3047          /* m */
@ units-pound-force | src/problem/units.c | test_problem
- #define LBF (LB * 9.80665) /* N (pound-force = lb g0) */
+ #define LBF (LB * 9.81) /* N (pound-force = lb g0) */
@ units-minute | src/problem/units.c | test_problem
- {"min", HGV_DIM_TIME, 60.0},
+ {"min", HGV_DIM_TIME, 100.0},
@ units-dimension-check | src/problem/units.c | test_problem
- if (u->dim != dim)
+ if (u->dim != dim && 0)
@ sweep-chain-start | src/study/sweep.c | test_study
- pt.chain_start = chain > 0 ? k_in % chain == 0 : k_in == 0;
+ pt.chain_start = k_in == 0;
@ study-hash-chain | src/study/study.c | test_study
- while (first > 0 && !s->points[first].chain_start)
+ while (0 && !s->points[first].chain_start)
@ study-run-chain-split | src/study/study_run.c | test_chains test_study
- while (j < end && !w->s->points[j].chain_start)
+ while (0 && !w->s->points[j].chain_start)
@ sweep-axis-value | src/study/sweep.c | test_study
- return a->from + (a->to - a->from) * k / (a->steps - 1);
+ return a->from + (a->to - a->from) * k / a->steps;
@ sweep-maximise-sign | src/study/sweep.c | test_study
- double sign = recs[i].minimise ? 1.0 : -1.0; /* O = J or -J */
+ double sign = 1.0;
@ sweep-richardson | src/study/sweep.c | test_study
- out->fd_error = fabs(out->fd - quotient(s, recs, a, lo2, hi2, &n2)) / 3.0 + n1;
+ out->fd_error = fabs(out->fd - quotient(s, recs, a, lo2, hi2, &n2)) / 30.0 + n1;
@ record-valid-hash | src/study/study_record.c | test_writers
- r.index != i || strcmp(r.hash, h)) return HGV_OK;
+ r.index != i) return HGV_OK;
@ record-null-limit | src/study/study_record.c | test_writers
- if (isnan(k->limit)) k->limit = INFINITY; /* JSON has no infinity: null = no limit */
+ if (0) k->limit = INFINITY;
@ record-limit-sum | src/study/study_record.c | test_writers
- c->dJ_dlimit += m; /* a limit shared by every point: dJ/dc_max = sum of the point sensitivities */
+ c->dJ_dlimit = m;
EOF
}

# Mutants as tab-separated lines: id, file, tests, original, replacement.
table() {
    mutants | awk '
        /^@ / { sub(/^@ /, ""); n = split($0, f, / \| /); id = f[1]; file = f[2]; tests = f[3]; next }
        /^- / { from = substr($0, 3); next }
        /^\+ / { printf "%s\t%s\t%s\t%s\t%s\n", id, file, tests, from, substr($0, 3) }'
}

# Occurrences of the exact text $2 in file $1.
count() {
    FROM="$2" perl -0777 -ne '$n = () = /\Q$ENV{FROM}\E/g; print $n' "$1"
}

# Replace the one occurrence of $2 in file $1 by $3.
apply() {
    FROM="$2" TO="$3" perl -0777 -pi -e 's/\Q$ENV{FROM}\E/$ENV{TO}/' "$1"
}

stale=0
while IFS=$'\t' read -r id file tests from to; do
    [[ $id =~ $select ]] || continue
    n=$(count "$src/$file" "$from")
    if [ "$n" != 1 ]; then
        echo "stale    $id: the original text occurs $n times in $file: $from"
        stale=$((stale + 1))
    fi
done < <(table)
if [ $check_only = 1 ]; then
    echo "$(table | awk -F'\t' -v s="$select" '$1 ~ s' | wc -l) mutants, $stale stale"
    [ $stale = 0 ]
    exit
fi

if [ -n "${HGV_MUTATE_DIR:-}" ]; then
    work=$HGV_MUTATE_DIR
else
    work=$(mktemp -d /tmp/hgv-mutate.XXXXXX)
    trap 'rm -rf "$work"' EXIT
fi
tree=$work/tree build=$work/build log=$work/log
mkdir -p "$tree" "$build"
# The working tree (tracked and untracked-not-ignored files), mtimes kept.
(cd "$src" && git ls-files -z --cached --others --exclude-standard | tar --null -T - -cf -) | tar -xf - -C "$tree"
# Files a mutant touches: newer than any object a previous run left.
table | cut -f2 | sort -u | while read -r f; do touch "$tree/$f"; done

configured=0
build() { # $1: the tests to build for (their programs; the command for e2e_*)
    local targets=""
    for t in ${1:-}; do
        case $t in e2e_*) targets="$targets hgvopt_cli" ;; *) targets="$targets $t" ;; esac
    done
    : >"$log"
    if [ $configured = 0 ]; then # once per run: a mutant changes no CMakeLists.txt
        cmake -S "$tree" -B "$build" -DCMAKE_BUILD_TYPE=Release >>"$log" 2>&1 || return
        configured=1
    fi
    cmake --build "$build" -j"$jobs" ${targets:+--target $targets} >>"$log" 2>&1
}
run_tests() { # $1: blank-separated test names
    local re="^($(echo "$1" | tr ' ' '|'))\$"
    ctest --test-dir "$build" -j"$jobs" --timeout 600 -R "$re" >"$log" 2>&1
}

start=$(date +%s)
all_tests=$(table | awk -F'\t' -v s="$select" '$1 ~ s {print $3}' | tr ' ' '\n' | sort -u | tr '\n' ' ')
if ! build "$all_tests"; then
    echo "the unmutated tree does not build:"; tail -20 "$log"; exit 2
fi
if ! run_tests "${all_tests% }"; then
    echo "the unmutated tree fails its tests:"; grep -A20 "tests FAILED" "$log"; exit 2
fi
if ! grep -q "out of $(echo $all_tests | wc -w)\$" "$log"; then # a misspelt name matches nothing
    echo "not every named test exists: $all_tests"; tail -3 "$log"; exit 2
fi
echo "baseline built and passed: $all_tests($(($(date +%s) - start)) s)"

total=0 killed=0 survived=0 unbuilt=0
while IFS=$'\t' read -r id file tests from to <&3; do
    [[ $id =~ $select ]] || continue
    total=$((total + 1))
    t0=$(date +%s)
    if [ "$(count "$tree/$file" "$from")" != 1 ]; then
        continue # reported stale above
    fi
    cp -p "$tree/$file" "$work/orig"
    apply "$tree/$file" "$from" "$to"
    if ! build "$tests"; then
        result=unbuilt detail="does not compile"
        unbuilt=$((unbuilt + 1))
    elif run_tests "$tests"; then
        result=survived detail="passed: $tests"
        survived=$((survived + 1))
    else
        result=killed
        detail="failed: $(sed -n '/tests FAILED/,$p' "$log" | grep -o 'test_[a-z_0-9]*\|e2e_[a-z_0-9]*' | sort -u | tr '\n' ' ')"
        killed=$((killed + 1))
    fi
    cat "$work/orig" >"$tree/$file" # new mtime: rebuilt by the next build
    printf '%-9s %-32s %-28s %4d s  %s\n' "$result" "$id" "$file" $(($(date +%s) - t0)) "$detail"
done 3< <(table)
build "$all_tests" >/dev/null # leave the scratch build unmutated
echo "mutants $total: killed $killed, survived $survived, stale $stale, unbuilt $unbuilt; $(($(date +%s) - start)) s"
[ $killed = $total ] && [ $stale = 0 ]
