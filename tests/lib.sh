# Helpers shared by the tests/e2e_*.sh scripts. Source it near the top:
#   . "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# It sets HGV_NAME (the script's name, for messages), HGV_TMP (a fresh
# directory, removed when the script exits) and failures=0.
#   fail MSG...          print "NAME: FAIL: MSG" on stderr and exit 1; with
#                        HGV_KEEP_GOING=1 set, count it in
#                        $failures and go on (the script reports at its end)
#   json_get FILE PATH   print the value at PATH of a JSON file: keys and list
#                        indices joined by dots (final.latitude_deg,
#                        cases.0.steps); numbers as Python's repr, strings raw,
#                        null as null; exit 1 when PATH is not there
#   near GOT WANT RTOL [ATOL]   true when |GOT - WANT| <= RTOL max(|GOT|, |WANT|) + ATOL
#   check_near LABEL GOT WANT RTOL [ATOL]   fail naming LABEL unless near
HGV_NAME=$(basename "$0" .sh)
HGV_TMP=$(mktemp -d)
trap 'rm -rf "$HGV_TMP"' EXIT
failures=0

fail() {
    echo "$HGV_NAME: FAIL: $*" >&2
    if [ "${HGV_KEEP_GOING:-0}" = 1 ]; then
        failures=$((failures + 1))
        return 0
    fi
    exit 1
}

json_get() {
    python3 - "$1" "$2" <<'PY'
import json, sys
v = json.load(open(sys.argv[1]))
for part in sys.argv[2].split("."):
    v = v[int(part)] if isinstance(v, list) else v[part]
print("null" if v is None else v if isinstance(v, str) else json.dumps(v) if isinstance(v, (bool, dict, list)) else repr(v))
PY
}

near() {
    awk -v g="$1" -v w="$2" -v r="$3" -v a="${4:-0}" 'function abs(x) { return x < 0 ? -x : x }
        BEGIN { m = abs(g) > abs(w) ? abs(g) : abs(w); exit !(g == g + 0 && w == w + 0 && abs(g - w) <= r * m + a) }'
}

check_near() {
    near "$2" "$3" "$4" "${5:-0}" || fail "$1 = $2, want $3 (rtol $4, atol ${5:-0})"
}
